find_package(benchmark CONFIG REQUIRED)
add_executable(arplace_bench bench_arplace.cpp)
target_link_libraries(arplace_bench PRIVATE arplace::arplace benchmark::benchmark)
arplace_set_warnings(arplace_bench)

# Travel time by Dijkstra over cells x 8 headings (dissertation 6.2.3).
add_executable(arplace_bench_utility bench_traveltime.cpp)
target_link_libraries(arplace_bench_utility PRIVATE arplace::arplace benchmark::benchmark)
arplace_set_warnings(arplace_bench_utility)

# The chapter-7 case study as one session step, and the incremental updates (dissertation 7).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_session.cpp)
  add_executable(arplace_bench_session bench_session.cpp)
  target_link_libraries(arplace_bench_session PRIVATE arplace::arplace arplace::io benchmark::benchmark)
  arplace_set_warnings(arplace_bench_session)
endif()
