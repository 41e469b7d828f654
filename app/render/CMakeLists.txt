# The renderer: GL through libepoxy, an EGL surfaceless context for drawing with no display,
# PNG files written through libpng (read through stb), text from Dear ImGui's font atlas.
# Only this library sees GL.
# epoxy is public only so the GL tests can draw on their own; no public header includes GL.
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_library(STB_LIB stb REQUIRED)
find_package(PNG REQUIRED)

# the shaders' texts compiled in: regenerated when a shader (or the script) changes
set(shader_dir ${CMAKE_SOURCE_DIR}/shaders)
set(shader_files
  ${shader_dir}/mesh.vert ${shader_dir}/mesh.frag
  ${shader_dir}/line.vert ${shader_dir}/line.geom ${shader_dir}/flat.frag
  ${shader_dir}/cloud.vert ${shader_dir}/cloud.frag ${shader_dir}/tick.vert
  ${shader_dir}/overlay.vert ${shader_dir}/overlay.frag)
set(shader_header ${CMAKE_CURRENT_BINARY_DIR}/generated/sticky/render/shaders.h)
add_custom_command(
  OUTPUT ${shader_header}
  COMMAND ${CMAKE_COMMAND} -DOUT=${shader_header} "-DSHADERS=${shader_files}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  DEPENDS ${shader_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  COMMENT "Embedding the GLSL shaders"
  VERBATIM)

add_library(sticky_render renderer.cpp cloud_patch.cpp meshes.cpp text.cpp gl_util.cpp offscreen.cpp
  ${shader_header})
target_include_directories(sticky_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sticky_render PUBLIC sticky_scene PkgConfig::EPOXY
  PRIVATE OpenGL::EGL PkgConfig::IMGUI ${STB_LIB} PNG::PNG sticky_warnings)
