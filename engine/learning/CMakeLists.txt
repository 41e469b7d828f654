add_library(sticky_learning
  params.cpp
  prototype.cpp
  memory.cpp
  learner.cpp
  learner_io.cpp
  evaluate.cpp)
target_include_directories(sticky_learning PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sticky_learning PUBLIC Eigen3::Eigen PRIVATE sticky_io PkgConfig::TOMLPP sticky_warnings)
