include(GoogleTest)

# One executable per ctest label keeps link time low on small machines.
function(proc_test_suite name label)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${ARGN})
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE proc::proc proc_warnings proc_fp GTest::gtest_main
                        kissfft::kissfft-float TBB::tbb)
  target_compile_definitions(${name} PRIVATE
    PROC_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    PROC_GRAMMARS="${PROJECT_SOURCE_DIR}/grammars"
    PROC_CLI_PATH="$<TARGET_FILE:proc_cli>")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

proc_test_suite(proc_unit_tests unit
  core/*_test.cpp maps/*_test.cpp mesh/*_test.cpp io/*_test.cpp terrain/*_test.cpp noise/*_test.cpp lsystem/*_test.cpp
  render/*_test.cpp scene/*_test.cpp fractal/*_test.cpp)
target_link_libraries(proc_unit_tests PRIVATE PkgConfig::MPFR)  # the deep-zoom oracle
proc_test_suite(proc_determinism_tests determinism determinism/*_test.cpp)
proc_test_suite(proc_slow_tests slow slow/*_test.cpp)
proc_test_suite(proc_cli_tests cli cli/*_test.cpp)
add_dependencies(proc_cli_tests proc_cli)
target_link_libraries(proc_cli_tests PRIVATE nlohmann_json::nlohmann_json)

# Golden cases: a command, its inputs and a reference made independently
# (oiiotool patterns, analytic values), compared with idiff.
if(PROC_IDIFF)
  file(GLOB golden_cases CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/golden/*.cmake)
  foreach(case IN LISTS golden_cases)
    get_filename_component(case_name ${case} NAME_WE)
    add_test(NAME golden.${case_name}
             COMMAND ${CMAKE_COMMAND} -DPROC=$<TARGET_FILE:proc_cli> -DIDIFF=${PROC_IDIFF}
                     -DWORK=${CMAKE_CURRENT_BINARY_DIR}/golden/${case_name} -P ${case})
    set_tests_properties(golden.${case_name} PROPERTIES LABELS golden)
  endforeach()
endif()

# Lint: the include graph against libproc/CMakeLists.txt's allowed arrows.
set(_proc_table "set(PROC_MODULES ${PROC_MODULES})\n")
foreach(m IN LISTS PROC_MODULES)
  string(APPEND _proc_table "set(PROC_MODULE_USES_${m} \"${PROC_MODULE_USES_${m}}\")\n")
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/layering_table.cmake "${_proc_table}")
add_test(NAME lint.layering
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DTABLE=${CMAKE_CURRENT_BINARY_DIR}/layering_table.cmake -P ${CMAKE_CURRENT_SOURCE_DIR}/lint/layering.cmake)
set_tests_properties(lint.layering PROPERTIES LABELS lint)

# Lint: every C++ file as clang-format 14 leaves it (other versions format
# differently, so the check needs exactly that one).
find_program(PROC_CLANG_FORMAT NAMES clang-format-14)
if(PROC_CLANG_FORMAT)
  add_test(NAME lint.format
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DCLANG_FORMAT=${PROC_CLANG_FORMAT}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/lint/format.cmake)
  set_tests_properties(lint.format PROPERTIES LABELS lint)
else()
  add_test(NAME lint.format COMMAND ${CMAKE_COMMAND} -E echo
           "lint.format needs clang-format-14 (scripts/bootstrap installs it)")
  set_tests_properties(lint.format PROPERTIES LABELS lint WILL_FAIL ON)
endif()

# Hostile inputs (issue 13): one test per class of tests/hostile/cases/, each
# case generated at run time and run through proc (exit code, one message,
# time and memory caps, nothing left behind). Skipped (77) where a class needs
# what the machine does not allow (mounting a tmpfs).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  file(GLOB hostile_classes CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hostile/cases/[a-z]*.py)
  foreach(class_file IN LISTS hostile_classes)
    get_filename_component(class ${class_file} NAME_WE)
    add_test(NAME hostile.${class}
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/hostile/hostile.py
                     --proc $<TARGET_FILE:proc_cli> --class ${class})
    set_tests_properties(hostile.${class} PROPERTIES LABELS hostile SKIP_RETURN_CODE 77 TIMEOUT 300)
  endforeach()
  # Every verb's --json object against docs/report.schema.json (issue 17).
  add_test(NAME json.reports
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/json/check_reports.py
                   --proc $<TARGET_FILE:proc_cli> --root ${PROJECT_SOURCE_DIR})
  set_tests_properties(json.reports PROPERTIES LABELS cli SKIP_RETURN_CODE 77 TIMEOUT 600)
  # The man page built from --help (cli/man_page.py) covers every verb.
  add_test(NAME man.page
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_man_page.py
                   --proc $<TARGET_FILE:proc_cli> --page ${PROJECT_BINARY_DIR}/cli/proc.1)
  set_tests_properties(man.page PROPERTIES LABELS cli)
endif()
