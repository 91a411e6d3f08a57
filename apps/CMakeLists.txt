find_package(CLI11 CONFIG REQUIRED)
file(GLOB ARPLACE_COMMAND_SOURCES CONFIGURE_DEPENDS cmd_*.cpp)
# The subcommands, compiled once for the program and for fuzz_cli (tests/fuzz), which runs them
# in-process (an object library: the commands register themselves, so every object is linked);
# in the fuzzing tree they carry libFuzzer's coverage like the library.
add_library(arplace_commands OBJECT ${ARPLACE_COMMAND_SOURCES})
target_link_libraries(arplace_commands PUBLIC arplace::arplace arplace::io arplace::render arplace::sim
                      arplace::learn arplace::eval arplace_fixtures CLI11::CLI11 nlohmann_json::nlohmann_json)
arplace_target_flags(arplace_commands)
if(ARPLACE_FUZZ_COVERAGE)
  target_compile_options(arplace_commands PRIVATE -fsanitize=fuzzer-no-link)
endif()
add_executable(arplace_cli main.cpp)
set_target_properties(arplace_cli PROPERTIES OUTPUT_NAME arplace)
target_link_libraries(arplace_cli PRIVATE arplace_commands)
arplace_target_flags(arplace_cli)
install(TARGETS arplace_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Regenerates the shipped synthetic models (models/synthetic/*.gsm.json) from their analytic definition.
add_executable(arplace_make_synthetic_models ${PROJECT_SOURCE_DIR}/tools/make_synthetic_models.cpp)
target_link_libraries(arplace_make_synthetic_models PRIVATE arplace::arplace arplace::io arplace_test_support)
arplace_target_flags(arplace_make_synthetic_models)
# Regenerates the shipped office map (scenes/maps/office.*) of the scale benchmark.
add_executable(arplace_make_office_map ${PROJECT_SOURCE_DIR}/tools/make_office_map.cpp)
target_link_libraries(arplace_make_office_map PRIVATE arplace::arplace arplace::io arplace_test_support)
arplace_target_flags(arplace_make_office_map)
# Regenerates robots/b21r.urdf from robots/b21r.yaml (io::robotToUrdf).
add_executable(arplace_make_b21r_urdf ${PROJECT_SOURCE_DIR}/tools/make_b21r_urdf.cpp)
target_link_libraries(arplace_make_b21r_urdf PRIVATE arplace::arplace arplace::io)
arplace_target_flags(arplace_make_b21r_urdf)
