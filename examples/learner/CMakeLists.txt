# A program of another project that uses the installed engine's learner and nothing else:
#   cmake --install build --prefix P
#   cmake -S examples/learner -B build-example -DCMAKE_PREFIX_PATH=P && cmake --build build-example
cmake_minimum_required(VERSION 3.25)
project(sticky_learner_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(StickyHands 0.1 CONFIG REQUIRED COMPONENTS learning)
add_executable(learner_example main.cpp)
target_link_libraries(learner_example PRIVATE StickyHands::learning)
