soilbin_test(NAME sweep_runner_test SOURCES sweep_test.cpp DEPS soilbin::sweep soilbin::core)
