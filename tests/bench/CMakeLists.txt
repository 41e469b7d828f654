# Google Benchmark programs (STICKY_BUILD_BENCH). Results and how to run them: RESULTS.md.
#   bench_learner  cost per sample (observe + one-step predict) at 1k, 5k, 20k prototypes,
#                  bytes per prototype
#   bench_search   voxel search vs brute force vs a nanoflann k-d tree, agreement, budget
#   bench_render   frame time on llvmpipe (EGL): fill, draw, read back, PNG
#   bench_game     real-time factor of a whole game, against the bare Bullet step, and the
#                  step's breakdown (plain main, no Google Benchmark)
find_package(benchmark REQUIRED)
find_package(nanoflann REQUIRED)

# the drifting hand session and the memory filling both programs share
add_library(sticky_bench_common STATIC bench_common.cpp)
target_link_libraries(sticky_bench_common
  PUBLIC sticky_learning sticky_scenarios sticky_io Eigen3::Eigen
  PRIVATE sticky_warnings)

add_executable(bench_learner bench_learner.cpp)
target_link_libraries(bench_learner PRIVATE sticky_bench_common benchmark::benchmark sticky_warnings)

add_executable(bench_search bench_search.cpp)
target_link_libraries(bench_search PRIVATE sticky_bench_common benchmark::benchmark
  nanoflann::nanoflann sticky_warnings)

add_executable(bench_game bench_game.cpp)
target_link_libraries(bench_game PRIVATE sticky_game sticky_warnings)
target_compile_definitions(bench_game PRIVATE STICKY_ASSETS_DIR="${CMAKE_SOURCE_DIR}/assets")

if(STICKY_BUILD_APP)
  add_executable(bench_render bench_render.cpp)
  target_link_libraries(bench_render PRIVATE sticky_bench_common sticky_game sticky_scene
    sticky_render sticky_warnings)
  target_compile_definitions(bench_render PRIVATE STICKY_ASSETS_DIR="${CMAKE_SOURCE_DIR}/assets")
endif()
