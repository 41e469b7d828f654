# partner paths and scenario files: Eigen and toml++ only, no Bullet, no GL
add_library(sticky_scenarios paths.cpp scenario.cpp partner_script.cpp)
target_include_directories(sticky_scenarios PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sticky_scenarios PUBLIC sticky_core sticky_io Eigen3::Eigen
  PRIVATE PkgConfig::TOMLPP $<BUILD_INTERFACE:sticky_warnings>)
