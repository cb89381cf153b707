soilbin_test(NAME soil_bin_settings_test SOURCES settings_test.cpp
             DEPS soilbin::soil_bin soilbin::sweep soilbin::core)
soilbin_test(NAME soil_bin_physics_test SOURCES bin_physics_test.cpp
             DEPS soilbin::soil_bin soilbin::sweep soilbin::signal soilbin::core LABELS long)
