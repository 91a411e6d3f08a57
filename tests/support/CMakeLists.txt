# Test support, not installed: synthetic models with analytic answers (also used by the
# single-edge benchmark and tools/make_synthetic_models.cpp) and helpers of the tests.
add_library(arplace_test_support STATIC synthetic.cpp office.cpp)
target_include_directories(arplace_test_support PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(arplace_test_support PUBLIC arplace::arplace arplace::sim)
arplace_target_flags(arplace_test_support)
