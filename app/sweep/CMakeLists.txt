# the sweep's plan, runs and reports (no game, no GL: the command and its charts add those)
add_library(sticky_sweep plan.cpp runner.cpp report.cpp slurm.cpp)
target_include_directories(sticky_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sticky_sweep PUBLIC sticky_core nlohmann_json::nlohmann_json
  PRIVATE sticky_io sticky_warnings)
