file(GLOB PROC_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(proc_cli ${PROC_CLI_SOURCES})
set_target_properties(proc_cli PROPERTIES OUTPUT_NAME proc)
target_link_libraries(proc_cli PRIVATE proc::proc proc_warnings proc_fp CLI11::CLI11
                      nlohmann_json::nlohmann_json)
install(TARGETS proc_cli RUNTIME DESTINATION bin)
