soilbin_test(NAME soil_bin_settings_test SOURCES settings_test.cpp
             DEPS soilbin::soil_bin soilbin::sweep soilbin::core)
soilbin_test(NAME soil_bin_physics_test SOURCES bin_physics_test.cpp
             DEPS soilbin::soil_bin soilbin::sweep soilbin::signal soilbin::core LABELS long)
soilbin_test(NAME soil_bin_sweep_flags_test SOURCES sweep_flags_test.cpp
             DEPS soilbin::soil_bin soilbin::dem soilbin::core)
soilbin_test(NAME soil_bin_liggghts_deck_test SOURCES liggghts_deck_test.cpp
             DEPS soilbin::soil_bin soilbin::core)
# LIGGGHTS over MPI against the bundled engine on the tiny bin (DEM runs: long).
soilbin_test(NAME soil_bin_liggghts_cross_engine_test SOURCES liggghts_cross_engine_test.cpp
             DEPS soilbin::soil_bin soilbin::core LABELS long)
if(TARGET soil_bin_liggghts_cross_engine_test)
  add_dependencies(soil_bin_liggghts_cross_engine_test soilbin-dem)
endif()
soilbin_test(NAME soil_bin_resolution_test SOURCES resolution_test.cpp DEPS soilbin::soil_bin)
soilbin_test(NAME soil_bin_mirror_plane_test SOURCES mirror_plane_test.cpp
             DEPS soilbin::soil_bin soilbin::dem soilbin::core)
soilbin_test(NAME soil_bin_mirror_zone_test SOURCES mirror_zone_test.cpp
             DEPS soilbin::soil_bin soilbin::core LABELS long)
if(TARGET soil_bin_mirror_zone_test)
  add_dependencies(soil_bin_mirror_zone_test soilbin-dem)
endif()
