find_package(CLI11 CONFIG REQUIRED)
add_executable(arplace_cli main.cpp cmd_query.cpp cmd_bench.cpp)
set_target_properties(arplace_cli PROPERTIES OUTPUT_NAME arplace)
target_link_libraries(arplace_cli PRIVATE arplace::arplace arplace::io arplace::render CLI11::CLI11 nlohmann_json::nlohmann_json)
arplace_set_warnings(arplace_cli)
install(TARGETS arplace_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Regenerates the shipped synthetic models (models/*.gsm.json) from their analytic definition.
add_executable(arplace_make_synthetic_models ${PROJECT_SOURCE_DIR}/tools/make_synthetic_models.cpp)
target_link_libraries(arplace_make_synthetic_models PRIVATE arplace::arplace arplace::io)
