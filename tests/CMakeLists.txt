find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# One test file per header (tests/unit/<module>/test_<header>.cpp), all in one executable.
file(GLOB_RECURSE ARPLACE_TEST_SOURCES CONFIGURE_DEPENDS unit/*.cpp)
add_executable(arplace_tests ${ARPLACE_TEST_SOURCES})
target_include_directories(arplace_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(arplace_tests PRIVATE arplace::arplace arplace::io arplace::render GTest::gtest GTest::gmock GTest::gtest_main
  nlohmann_json::nlohmann_json)
foreach(optional arplace_learn arplace_sim arplace_eval)
  if(TARGET ${optional})
    target_link_libraries(arplace_tests PRIVATE ${optional})
  endif()
endforeach()
if(TARGET arplace_cli)
  add_dependencies(arplace_tests arplace_cli)  # tests/unit/cli runs the real program
endif()
target_compile_definitions(arplace_tests PRIVATE
  ARPLACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ARPLACE_CLI="$<$<TARGET_EXISTS:arplace_cli>:$<TARGET_FILE:arplace_cli>>")
arplace_set_warnings(arplace_tests)
gtest_discover_tests(arplace_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The steady-state query path must not allocate: this executable counts every operator new.
add_executable(arplace_alloc_tests alloc/test_no_allocation.cpp)
target_link_libraries(arplace_alloc_tests PRIVATE arplace::arplace arplace::io GTest::gtest)
target_compile_definitions(arplace_alloc_tests PRIVATE ARPLACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(NOT ARPLACE_SANITIZE)
  add_test(NAME no_allocation_in_steady_state COMMAND arplace_alloc_tests)
endif()
