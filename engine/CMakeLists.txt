add_subdirectory(io)
add_subdirectory(learning)
add_subdirectory(scenarios)
add_subdirectory(sim)
