# Every C++ file is as clang-format leaves it (ctest `lint.format`).
#   cmake -DSOURCE_DIR=<repo> -DCLANG_FORMAT=<clang-format-14> -P format.cmake
# The style is the repository's .clang-format; fix with
#   clang-format -i $(git ls-files '*.cpp' '*.hpp')
cmake_minimum_required(VERSION 3.25)
set(files "")
foreach(dir libproc cli tests bench)
  file(GLOB_RECURSE found ${SOURCE_DIR}/${dir}/*.cpp ${SOURCE_DIR}/${dir}/*.hpp)
  list(APPEND files ${found})
endforeach()
list(FILTER files EXCLUDE REGEX "/tests/fuzz/corpus/")
set(unformatted "")
foreach(f IN LISTS files)
  execute_process(COMMAND ${CLANG_FORMAT} --dry-run --Werror --style=file ${f}
                  WORKING_DIRECTORY ${SOURCE_DIR} RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT rc EQUAL 0)
    string(APPEND unformatted "  ${f}\n")
  endif()
endforeach()
list(LENGTH files n)
if(unformatted)
  message(FATAL_ERROR "not formatted with ${CLANG_FORMAT} (run clang-format -i on them):\n${unformatted}")
endif()
message(STATUS "${n} files formatted")
