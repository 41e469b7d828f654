add_executable(sticky-hands main.cpp cli_common.cpp learn_command.cpp demo_command.cpp
  trajectory_command.cpp)
target_link_libraries(sticky-hands PRIVATE sticky_learning sticky_io sticky_scenarios
  CLI11::CLI11 nlohmann_json::nlohmann_json sticky_warnings)
