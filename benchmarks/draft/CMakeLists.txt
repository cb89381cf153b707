# Reading + steady-state analysis throughput of DEWESoft exports (MB/s of text, runs/s), against
# reading the same bytes into memory. Run: <build>/benchmarks/draft_benchmark
add_executable(draft_benchmark draft_benchmark.cpp)
target_link_libraries(draft_benchmark PRIVATE soilbin::io soilbin::signal soilbin::synth
                      soilbin::core benchmark::benchmark soilbin_build_flags)
set_target_properties(draft_benchmark PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                      "${CMAKE_BINARY_DIR}/benchmarks")
