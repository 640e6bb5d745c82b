# The include graph against the allowed arrows (ctest `lint.layering`).
#   cmake -DSOURCE_DIR=<repo> -DTABLE=<file setting PROC_MODULES and
#         PROC_MODULE_USES_<m>> -P layering.cmake
# Fails, naming file:line, on:
#  - an #include "proc/<x>/…" from module m where x is neither m nor in
#    PROC_MODULE_USES_m (the table in libproc/CMakeLists.txt, from DESIGN.md);
#  - a private #include "…" that is not a file of the same module folder;
#  - a folder under libproc/src or libproc/include/proc that is no module;
#  - TBB or Embree included by cli/ (the CLI parses, calls and reports).
# The build enforces the public arrows too (per-module include scopes); this
# check also covers private headers and gives one message per violation.
cmake_minimum_required(VERSION 3.25)
include(${TABLE})
set(problems "")

function(scan_file file module allowed)
  # One list item per line: list separators, brackets and backslashes out first.
  file(READ ${file} content)
  foreach(c ";" "[" "]" "\\")
    string(REPLACE "${c}" " " content "${content}")
  endforeach()
  string(REPLACE "\n" ";" lines "${content}")
  set(n 0)
  foreach(line IN LISTS lines)
    math(EXPR n "${n} + 1")
    if(line MATCHES "^[ \t]*#[ \t]*include[ \t]*<(proc/[^>]+)>")
      string(APPEND problems "${file}:${n}: include project headers with quotes: \"${CMAKE_MATCH_1}\"\n")
    endif()
    if(line MATCHES "^[ \t]*#[ \t]*include[ \t]*\"([^\"]+)\"")
      set(target "${CMAKE_MATCH_1}")
      if(target MATCHES "^proc/([a-z_]+)/")
        set(to "${CMAKE_MATCH_1}")
        if(NOT to STREQUAL module AND NOT to IN_LIST allowed)
          string(APPEND problems "${file}:${n}: ${module} may not include ${to} (\"${target}\"); "
                       "allowed: ${module} ${allowed}\n")
        endif()
      elseif(module STREQUAL "cli")
        # cli/ includes its own headers by name
      else()
        get_filename_component(dir ${file} DIRECTORY)
        if(target MATCHES "\\.\\." OR NOT EXISTS ${dir}/${target})
          string(APPEND problems "${file}:${n}: private include \"${target}\" is not a file of "
                       "${module}'s own folder\n")
        endif()
      endif()
    endif()
    if(module STREQUAL "cli" AND line MATCHES "^[ \t]*#[ \t]*include[ \t]*<(tbb|embree[0-9]*)/")
      string(APPEND problems "${file}:${n}: cli/ includes ${CMAKE_MATCH_1}: parallel loops and rays "
                   "belong in the library\n")
    endif()
  endforeach()
  set(problems "${problems}" PARENT_SCOPE)
endfunction()

foreach(root libproc/src libproc/include/proc)
  file(GLOB dirs LIST_DIRECTORIES true ${SOURCE_DIR}/${root}/*)
  foreach(d IN LISTS dirs)
    if(IS_DIRECTORY ${d})
      get_filename_component(m ${d} NAME)
      if(NOT m IN_LIST PROC_MODULES)
        string(APPEND problems "${d}: '${m}' is not a module of libproc/CMakeLists.txt's table\n")
      endif()
    endif()
  endforeach()
endforeach()

foreach(m IN LISTS PROC_MODULES)
  file(GLOB_RECURSE files ${SOURCE_DIR}/libproc/src/${m}/*.cpp ${SOURCE_DIR}/libproc/src/${m}/*.hpp
                          ${SOURCE_DIR}/libproc/include/proc/${m}/*.hpp)
  foreach(f IN LISTS files)
    scan_file(${f} ${m} "${PROC_MODULE_USES_${m}}")
  endforeach()
endforeach()
file(GLOB cli_files ${SOURCE_DIR}/cli/*.cpp ${SOURCE_DIR}/cli/*.hpp)
foreach(f IN LISTS cli_files)
  scan_file(${f} cli "${PROC_MODULES}")
endforeach()

if(problems)
  message(FATAL_ERROR "include graph:\n${problems}")
endif()
message(STATUS "include graph: every arrow allowed")
