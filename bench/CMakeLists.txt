find_package(benchmark CONFIG REQUIRED)
add_executable(arplace_bench bench_arplace.cpp)
target_link_libraries(arplace_bench PRIVATE arplace::arplace benchmark::benchmark)
arplace_set_warnings(arplace_bench)

# Travel time by Dijkstra over cells x 8 headings (dissertation 6.2.3).
add_executable(arplace_bench_utility bench_traveltime.cpp)
target_link_libraries(arplace_bench_utility PRIVATE arplace::arplace benchmark::benchmark)
arplace_set_warnings(arplace_bench_utility)
