# One helper registers each test: sticky_add_test(NAME SOURCES a.cpp b.cpp LIBS x y [LABELS l])
if(STICKY_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  function(sticky_add_test name)
    cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
    add_executable(${name} ${T_SOURCES})
    target_link_libraries(${name} PRIVATE ${T_LIBS} sticky_test_support GTest::gtest_main sticky_warnings)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
  endfunction()

  add_library(sticky_test_support INTERFACE)
  target_include_directories(sticky_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(sticky_test_support INTERFACE
    STICKY_SHARED_DATA_DIR="${STICKY_SHARED_DATA_DIR}"
    STICKY_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    STICKY_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")

  add_subdirectory(learning)
  add_subdirectory(io)
  add_subdirectory(sim)
  add_subdirectory(scenarios)
  if(STICKY_BUILD_APP)
    add_subdirectory(app)
  endif()
endif()
if(STICKY_BUILD_BENCH)
  add_subdirectory(bench)
endif()
