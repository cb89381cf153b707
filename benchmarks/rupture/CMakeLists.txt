# Full-resolution frame timing of the rupture pipeline against bare JPEG decode (same run).
add_executable(rupture_benchmark rupture_benchmark.cpp)
target_link_libraries(rupture_benchmark PRIVATE soilbin::imaging benchmark::benchmark
                      soilbin_build_flags)
