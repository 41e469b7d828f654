# GL tests of app/render: they draw on EGL's surfaceless platform with no display (each test
# unsets DISPLAY before EGL starts, see gl_test_util.h) and skip only where no EGL context
# can be made.
sticky_add_test(render_gltest
  SOURCES offscreen_gltest.cpp golden_gltest.cpp projection_gltest.cpp overlay_gltest.cpp
          timing_gltest.cpp game_gltest.cpp
  LIBS sticky_render sticky_scene sticky_scenarios
  LABELS gl)
# where a failing golden comparison leaves the actual picture and the difference
target_compile_definitions(render_gltest PRIVATE
  STICKY_RENDER_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/output")
