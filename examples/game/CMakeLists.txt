# A program of another project that plays the game through the installed engine:
#   cmake --install build --prefix P
#   cmake -S examples/game -B build-game-example -DCMAKE_PREFIX_PATH=P
cmake_minimum_required(VERSION 3.25)
project(sticky_game_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(StickyHands 0.1 CONFIG REQUIRED COMPONENTS game)
add_executable(game_example main.cpp)
target_link_libraries(game_example PRIVATE StickyHands::game)
