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

# Episodes per second of the MuJoCo simulator (issue 3).
if(TARGET arplace_sim)
  add_executable(arplace_bench_sim bench_sim.cpp)
  target_link_libraries(arplace_bench_sim PRIVATE arplace_sim arplace::io benchmark::benchmark)
  target_compile_definitions(arplace_bench_sim PRIVATE ARPLACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  arplace_set_warnings(arplace_bench_sim)
endif()

# Learning the full side design from the shipped dataset (issue 4).
if(TARGET arplace_learn)
  add_executable(arplace_bench_learn bench_learn.cpp)
  target_link_libraries(arplace_bench_learn PRIVATE arplace_learn arplace::io benchmark::benchmark)
  target_compile_definitions(arplace_bench_learn PRIVATE ARPLACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  arplace_set_warnings(arplace_bench_learn)
endif()
