# libFuzzer targets, built by the "fuzz" preset (clang). Each has a seed
# corpus in corpus/<name>/; .ci/run replays the hostile corpus through them
# (the fuzz.hostile test) and runs each for a few seconds.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PROC_BUILD_FUZZERS needs clang (CMAKE_CXX_COMPILER=clang++)")
endif()
function(proc_fuzzer name source)
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE proc::proc)
endfunction()
proc_fuzzer(fuzz_raw raw_fuzz.cpp)
proc_fuzzer(fuzz_lsystem lsystem_fuzz.cpp)
proc_fuzzer(fuzz_scene scene_fuzz.cpp)
proc_fuzzer(fuzz_ifs ifs_fuzz.cpp)
proc_fuzzer(fuzz_mesh mesh_fuzz.cpp)

# The hostile corpus (tests/hostile, generated) through the matching targets,
# each input within 2 s and 2 GiB: `ctest --test-dir build/fuzz`.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME fuzz.hostile COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/hostile_corpus.py
                                     --run ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(fuzz.hostile PROPERTIES LABELS fuzz TIMEOUT 300)
endif()
