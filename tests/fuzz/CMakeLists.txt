# libFuzzer targets, built by the "fuzz" preset (clang). Each has a seed
# corpus in corpus/<name>/; .ci/run runs each for a few seconds.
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
