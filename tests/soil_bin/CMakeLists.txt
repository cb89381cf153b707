soilbin_test(NAME soil_bin_settings_test SOURCES settings_test.cpp
             DEPS soilbin::soil_bin soilbin::sweep soilbin::core)
soilbin_test(NAME soil_bin_physics_test SOURCES bin_physics_test.cpp
             DEPS soilbin::soil_bin soilbin::sweep soilbin::signal soilbin::core LABELS long)
soilbin_test(NAME soil_bin_sweep_flags_test SOURCES sweep_flags_test.cpp
             DEPS soilbin::soil_bin soilbin::dem soilbin::core)
soilbin_test(NAME soil_bin_sweep_flags_dem_test SOURCES sweep_flags_dem_test.cpp
             DEPS soilbin::soil_bin soilbin::io soilbin::core nlohmann_json::nlohmann_json
             LABELS long)
