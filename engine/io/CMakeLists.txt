add_library(sticky_io files.cpp outputs.cpp trajectory.cpp)
target_include_directories(sticky_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(Threads REQUIRED)
target_link_libraries(sticky_io PUBLIC sticky_core Eigen3::Eigen Threads::Threads PRIVATE $<BUILD_INTERFACE:sticky_warnings>)
