find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# One test file per header (tests/unit/<module>/test_<header>.cpp), in one executable. The few
# tests that cannot run instrumented (ARPLACE_SANITIZE) build into a second one:
#  - the kinematics of the capability map: Debian's Orocos KDL is not instrumented and frees Eigen
#    buffers that instrumented code allocated (ASan reports a bad free inside KDL's JacobiSVD);
#  - the allocation counter (tests/alloc): it replaces operator new, as ASan does;
#  - the office benchmark: a second per step in the release build, minutes instrumented.
set(ARPLACE_UNINSTRUMENTED_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/unit/sim/test_capability_map.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/unit/fixtures/test_office_benchmark.cpp)
file(GLOB_RECURSE ARPLACE_TEST_SOURCES CONFIGURE_DEPENDS unit/*.cpp)
list(REMOVE_ITEM ARPLACE_TEST_SOURCES ${ARPLACE_UNINSTRUMENTED_TESTS})

set(ARPLACE_TEST_LIBRARIES arplace::arplace arplace::io arplace::render arplace::sim arplace::learn arplace::eval
    arplace_fixtures arplace_test_support GTest::gtest GTest::gmock GTest::gtest_main nlohmann_json::nlohmann_json)

function(arplace_add_test_executable name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARPLACE_TEST_LIBRARIES})
  target_compile_definitions(${name} PRIVATE
    ARPLACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ARPLACE_CLI="$<$<TARGET_EXISTS:arplace_cli>:$<TARGET_FILE:arplace_cli>>")
  target_precompile_headers(${name} PRIVATE <gtest/gtest.h> <gmock/gmock.h> <Eigen/Core> <Eigen/Dense>
                            <nlohmann/json.hpp> <filesystem> <map> <string> <vector>)
  arplace_target_flags(${name})
  if(TARGET arplace_cli)
    add_dependencies(${name} arplace_cli)  # tests/unit/cli runs the real program
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

if(NOT ARPLACE_TESTS STREQUAL "uninstrumented")
  arplace_add_test_executable(arplace_tests ${ARPLACE_TEST_SOURCES})
endif()
if(NOT ARPLACE_TESTS STREQUAL "instrumented")
  arplace_add_test_executable(arplace_uninstrumented_tests ${ARPLACE_UNINSTRUMENTED_TESTS})
  # The steady-state query path must not allocate: this executable counts every operator new.
  add_executable(arplace_alloc_tests alloc/test_no_allocation.cpp)
  target_link_libraries(arplace_alloc_tests PRIVATE arplace::arplace arplace::io arplace_fixtures GTest::gtest)
  target_compile_definitions(arplace_alloc_tests PRIVATE ARPLACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  arplace_target_flags(arplace_alloc_tests)
  add_test(NAME no_allocation_in_steady_state COMMAND arplace_alloc_tests)
endif()

# The Python module's tests (tests/python, pytest) and its examples (examples/python), run on the
# module of this build by Debian's interpreter; uninstrumented (an instrumented extension would need
# the sanitizer runtime preloaded into python3).
if(TARGET arplace_python AND NOT ARPLACE_TESTS STREQUAL "instrumented")
  add_test(NAME python_module
    COMMAND ${ARPLACE_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_module PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;ARPLACE_CLI=$<TARGET_FILE:arplace_cli>;PYTHONDONTWRITEBYTECODE=1")
endif()
