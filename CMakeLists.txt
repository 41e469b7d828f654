cmake_minimum_required(VERSION 3.25)
project(sticky_hands VERSION 0.1.0 LANGUAGES CXX)

option(STICKY_BUILD_TESTS "Build the GoogleTest suite" ON)
option(STICKY_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(STICKY_BUILD_APP "Build the sticky-hands program" ON)
option(STICKY_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(STICKY_WERROR "Treat warnings as errors" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# every executable lands in build/bin
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_library(sticky_warnings INTERFACE)
target_compile_options(sticky_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(STICKY_WERROR)
  target_compile_options(sticky_warnings INTERFACE -Werror)
endif()
if(STICKY_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
# the simulator: Bullet in double precision only (never also `bullet`, the float build: the
# two share ~1,100 symbols), URDF through urdfdom and the TinyXML it is built on
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)

# where the shared recordings live (tests skip with a message when absent)
set(STICKY_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Folder of the shared hand recordings")

add_subdirectory(engine)
if(STICKY_BUILD_APP)
  find_package(CLI11 REQUIRED)
  add_subdirectory(app)
endif()
if(STICKY_BUILD_TESTS OR STICKY_BUILD_BENCH)
  enable_testing()
  add_subdirectory(tests)
endif()
