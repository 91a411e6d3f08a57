# libFuzzer targets, one per parser. Build with clang: -DCMAKE_CXX_COMPILER=clang++ -DARPLACE_BUILD_FUZZ=ON.
foreach(name gsm_json scene_yaml catalog_yaml grid_json robot_yaml gather_config_yaml experience_csv)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE arplace::arplace arplace::io)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
# The gather configuration expands its design ranges with the sim module's rangeValues.
if(TARGET arplace_sim)
  target_link_libraries(fuzz_gather_config_yaml PRIVATE arplace_sim)
endif()
