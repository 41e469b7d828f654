# The fuzz targets' bodies (targets.cpp), their libFuzzer programs (STICKY_FUZZ, clang) and
# the replay test of their corpora (the normal build). scripts/fuzz.sh runs the programs.
add_library(sticky_fuzz_targets STATIC targets.cpp)
target_link_libraries(sticky_fuzz_targets PUBLIC sticky_io sticky_learning sticky_scenarios
  sticky_sim PRIVATE sticky_warnings)
if(STICKY_FUZZ)
  foreach(target Csv Scenario Params Memory Urdf)
    string(TOLOWER ${target} name)
    add_executable(fuzz_${name} fuzz_main.cpp)
    target_compile_definitions(fuzz_${name} PRIVATE STICKY_FUZZ_TARGET=${target})
    target_link_libraries(fuzz_${name} PRIVATE sticky_fuzz_targets)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
if(STICKY_BUILD_TESTS)
  sticky_add_test(fuzz_replay_test SOURCES fuzz_replay_test.cpp LIBS sticky_fuzz_targets
    LABELS fuzz)
endif()
