# Compiler flags live on INTERFACE targets, never global.

add_library(proc_warnings INTERFACE)
target_compile_options(proc_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wimplicit-fallthrough)
if(PROC_WERROR)
  target_compile_options(proc_warnings INTERFACE -Werror)
endif()

# Bit-reproducible floating point: no contraction into FMA, no fast-math.
add_library(proc_fp INTERFACE)
target_compile_options(proc_fp INTERFACE -ffp-contract=off)
if(PROC_NATIVE)
  target_compile_options(proc_fp INTERFACE -march=native)
endif()

add_library(proc_sanitize INTERFACE)
if(PROC_SANITIZE)
  string(REPLACE "," ";" _proc_sans "${PROC_SANITIZE}")
  foreach(s IN LISTS _proc_sans)
    target_compile_options(proc_sanitize INTERFACE -fsanitize=${s})
    target_link_options(proc_sanitize INTERFACE -fsanitize=${s})
  endforeach()
  target_compile_options(proc_sanitize INTERFACE -fno-omit-frame-pointer -fno-sanitize-recover=all)
  # GCC's -Wmaybe-uninitialized is unreliable under sanitizer instrumentation.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(proc_sanitize INTERFACE -Wno-maybe-uninitialized)
  endif()
endif()

# Fuzzer builds instrument all of libproc for coverage; the targets add the driver.
if(PROC_BUILD_FUZZERS)
  target_compile_options(proc_sanitize INTERFACE -fsanitize=fuzzer-no-link)
endif()
