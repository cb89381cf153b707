soilbin_test(NAME diagnose_test SOURCES diagnosis_test.cpp manifest_test.cpp noise_model_test.cpp
             plan_execute_test.cpp
             DEPS soilbin::diagnose)
soilbin_test(NAME diagnose_cli_test SOURCES diagnose_cli.cpp DEPS soilbin::core soilbin::io)
add_dependencies(diagnose_cli_test soilbin-diagnose)
