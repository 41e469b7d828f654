add_library(sticky_io files.cpp trajectory.cpp)
target_include_directories(sticky_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sticky_io PUBLIC Eigen3::Eigen PRIVATE sticky_warnings)
