file(GLOB PROC_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(proc_cli ${PROC_CLI_SOURCES})
set_target_properties(proc_cli PROPERTIES OUTPUT_NAME proc)
target_link_libraries(proc_cli PRIVATE proc::proc proc_warnings proc_fp CLI11::CLI11
                      nlohmann_json::nlohmann_json)
install(TARGETS proc_cli RUNTIME DESTINATION bin)

# The man page, generated from the binary's own --help at build time
# (help2man and Python from scripts/bootstrap); installed as man1/proc.1.
find_program(PROC_HELP2MAN help2man)
find_package(Python3 COMPONENTS Interpreter)
if(PROC_HELP2MAN AND Python3_FOUND)
  include(GNUInstallDirs)
  add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/proc.1
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/man_page.py --proc $<TARGET_FILE:proc_cli>
            --help2man ${PROC_HELP2MAN} --out ${CMAKE_CURRENT_BINARY_DIR}/proc.1
    DEPENDS proc_cli ${CMAKE_CURRENT_SOURCE_DIR}/man_page.py
    COMMENT "Generating the man page proc.1 (help2man)"
    VERBATIM)
  add_custom_target(proc_man ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/proc.1)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/proc.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(STATUS "help2man or Python 3 not found: no man page (scripts/bootstrap installs them)")
endif()
