function(proc_bench name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE proc::proc proc_warnings proc_fp benchmark::benchmark TBB::tbb)
endfunction()
proc_bench(bench_terrain terrain_bench.cpp)
# Peer for the terrain mesher (Debian libmeshoptimizer-dev).
find_package(meshoptimizer CONFIG)
if(NOT meshoptimizer_FOUND)
  message(FATAL_ERROR "bench/ needs meshoptimizer: install the Debian package 'libmeshoptimizer-dev' "
                      "(scripts/bootstrap installs it), or configure with -DPROC_BUILD_BENCH=OFF")
endif()
proc_bench(terrain_mesh_study terrain_mesh_study.cpp)
target_link_libraries(terrain_mesh_study PRIVATE meshoptimizer::meshoptimizer)
proc_bench(noise_bounds noise_bounds.cpp)

# Peers for the noise benchmark (Debian libstb-dev, libnoise-dev).
find_path(PROC_STB_INCLUDE stb/stb_perlin.h)
find_path(PROC_LIBNOISE_INCLUDE libnoise/noise.h)
find_library(PROC_LIBNOISE noise)
if(NOT PROC_STB_INCLUDE OR NOT PROC_LIBNOISE_INCLUDE OR NOT PROC_LIBNOISE)
  message(FATAL_ERROR "bench/ needs stb_perlin and libnoise: install the Debian packages 'libstb-dev' and "
                      "'libnoise-dev' (scripts/bootstrap installs them), or configure with -DPROC_BUILD_BENCH=OFF")
endif()
proc_bench(bench_noise noise_bench.cpp)
target_include_directories(bench_noise SYSTEM PRIVATE ${PROC_STB_INCLUDE} ${PROC_LIBNOISE_INCLUDE})
target_link_libraries(bench_noise PRIVATE ${PROC_LIBNOISE})

proc_bench(bench_lsystem lsystem_bench.cpp)
target_compile_definitions(bench_lsystem PRIVATE PROC_GRAMMARS_DIR="${PROJECT_SOURCE_DIR}/grammars")

proc_bench(bench_turtle turtle_bench.cpp)
target_compile_definitions(bench_turtle PRIVATE PROC_GRAMMARS_DIR="${PROJECT_SOURCE_DIR}/grammars")

proc_bench(bench_render render_bench.cpp)
target_link_libraries(bench_render PRIVATE embree)
proc_bench(realism_study realism_study.cpp)
proc_bench(stderr_study stderr_study.cpp)
proc_bench(bench_fractal fractal_bench.cpp)
proc_bench(mandelbrot_study mandelbrot_study.cpp)
proc_bench(dimension_study dimension_study.cpp)

# OBJ writing: OpenMesh's writer (the old path, kept only here) against io::writeMesh.
proc_bench(bench_mesh_write mesh_write_bench.cpp)
target_link_libraries(bench_mesh_write PRIVATE OpenMeshCore)
proc_bench(deep_zoom_study deep_zoom_study.cpp)
proc_bench(noise_filter_study noise_filter_study.cpp)
