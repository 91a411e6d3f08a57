find_package(benchmark CONFIG REQUIRED)
add_executable(arplace_bench bench_arplace.cpp)
target_link_libraries(arplace_bench PRIVATE arplace::arplace benchmark::benchmark)
arplace_set_warnings(arplace_bench)
