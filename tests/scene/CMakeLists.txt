# Tests of engine/scene (no GL).
sticky_add_test(camera_test SOURCES camera_test.cpp LIBS sticky_scene LABELS scene)
sticky_add_test(builder_test SOURCES builder_test.cpp LIBS sticky_scene LABELS scene)
