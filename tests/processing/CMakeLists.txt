# The 45-run sample session takes several seconds in the optimised build: LABELS long.
soilbin_test(NAME processing_test SOURCES session_processing_test.cpp camera_calibration_test.cpp DEPS
                 soilbin::processing soilbin::synth soilbin::archive soilbin::io soilbin::core)
    soilbin_test(NAME processing_sample_test SOURCES sample_session_test.cpp DEPS
                     soilbin::processing soilbin::archive soilbin::io soilbin::core LABELS long)
