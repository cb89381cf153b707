# Reliability: the bad-input corpus (tests/data/bad/) run through every tool that reads it, and
# the fuzzers' regression inputs (tests/fuzz/regressions/) fed to the parsers.
soilbin_test(NAME bad_input_test SOURCES bad_input_test.cpp
             DEPS soilbin::synth soilbin::io soilbin::core)
target_compile_definitions(bad_input_test PRIVATE
  SOILBIN_BAD_DIR="${PROJECT_SOURCE_DIR}/tests/data/bad")
add_dependencies(bad_input_test soilbin-draft soilbin-session soilbin-rupture soilbin-dem
                 soilbin-validate soilbin-labtests)

soilbin_test(NAME archive_faults_test SOURCES archive_faults_test.cpp
             DEPS soilbin::core SQLite::SQLite3)
add_dependencies(archive_faults_test soilbin-archive)

soilbin_test(NAME dem_resume_test SOURCES dem_resume_test.cpp DEPS soilbin::core LABELS long)
if(TARGET dem_resume_test)
  add_dependencies(dem_resume_test soilbin-dem)
endif()

soilbin_test(NAME checkpoint_restart_test SOURCES checkpoint_restart_test.cpp
             DEPS soilbin::dem soilbin::core)
