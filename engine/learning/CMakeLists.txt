add_library(sticky_learning
  params.cpp
  prototype.cpp
  metric.cpp
  memory.cpp
  chunk_pool.cpp
  voxel_grid.cpp
  voxel_search.cpp
  retention.cpp
  memory_io.cpp
  learner.cpp
  learner_io.cpp
  evaluate.cpp)
target_include_directories(sticky_learning PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sticky_learning PUBLIC sticky_core Eigen3::Eigen PRIVATE sticky_io PkgConfig::TOMLPP $<BUILD_INTERFACE:sticky_warnings>)
