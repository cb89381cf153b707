# The sweep runner and the Slurm layer without daemons (every *_test.cpp but the cluster test).
file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
list(REMOVE_ITEM _tests "${CMAKE_CURRENT_SOURCE_DIR}/slurm_cluster_test.cpp")
soilbin_test(NAME sweep_runner_test SOURCES ${_tests}
             DEPS soilbin::sweep soilbin::core nlohmann_json::nlohmann_json)

# soilbin-dem sweep --scheduler slurm on real daemons (a one-node cluster on this machine,
# scripts/slurm-local): the fixture starts munged, slurmctld and slurmd before the test and stops
# them after. Runs DEM (five tiny-bin conditions; eight reduced compression tests of a
# calibration): labelled long, not in the sanitizer pass. Not RUN_SERIAL: its jobs run one at a
# time or two at once on this machine's cores, so running it alone left a core
# idle for its ~100 s at the end of CI's test phase; beside other tests its jobs only take longer,
# far inside the 240 s each WaitForQueue allows.
if(NOT SOILBIN_SANITIZE AND TARGET soilbin-dem AND TARGET soilbin-calibrate)
  set(_slurm_dir "${CMAKE_BINARY_DIR}/slurm_local")
  add_executable(slurm_cluster_test slurm_cluster_test.cpp)
  target_link_libraries(slurm_cluster_test PRIVATE soilbin::core nlohmann_json::nlohmann_json
                        soilbin_test_util GTest::gtest GTest::gtest_main soilbin_build_flags)
  set_target_properties(slurm_cluster_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                        "${CMAKE_BINARY_DIR}/tests")
  add_dependencies(slurm_cluster_test soilbin-dem soilbin-calibrate soilbin-diagnose)
  add_test(NAME slurm_local_start
           COMMAND "${PROJECT_SOURCE_DIR}/scripts/slurm-local" start "${_slurm_dir}")
  add_test(NAME slurm_local_stop
           COMMAND "${PROJECT_SOURCE_DIR}/scripts/slurm-local" stop "${_slurm_dir}")
  add_test(NAME slurm_cluster_test COMMAND slurm_cluster_test)
  set_tests_properties(slurm_local_start PROPERTIES FIXTURES_SETUP slurm LABELS long)
  set_tests_properties(slurm_local_stop PROPERTIES FIXTURES_CLEANUP slurm LABELS long)
  set_tests_properties(slurm_cluster_test PROPERTIES
    FIXTURES_REQUIRED slurm LABELS long TIMEOUT 600
    ENVIRONMENT "SLURM_CONF=${_slurm_dir}/slurm.conf;SOILBIN_BIN_DIR=${CMAKE_BINARY_DIR}/bin")
endif()
