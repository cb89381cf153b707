# Throughput of the DEM core (particle-steps/s on 1 and 2 threads, bytes per particle) on a small
# settled bed. Run: <build>/benchmarks/dem_bench. The side-by-side comparison with LIGGGHTS on the
# shared workloads is run_vs_liggghts.sh.
add_executable(dem_bench dem_bench.cpp)
target_link_libraries(dem_bench PRIVATE soilbin::dem soilbin::core benchmark::benchmark
                      soilbin_build_flags)
set_target_properties(dem_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/benchmarks")
