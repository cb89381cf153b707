# Wall time of soilbin-session processing on full-resolution frames against the bare file-read and
# JPEG-decode time of the same inputs (same run).
add_executable(session_benchmark session_benchmark.cpp)
target_link_libraries(session_benchmark PRIVATE soilbin::processing soilbin::synth soilbin::imaging
                      soilbin::core soilbin_build_flags)
target_compile_definitions(session_benchmark PRIVATE
                           SOILBIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
