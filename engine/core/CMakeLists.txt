# The base every module may use: small maths, header-only; no dependency of its own.
add_library(sticky_core INTERFACE)
target_include_directories(sticky_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
