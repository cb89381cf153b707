soilbin_app(NAME soilbin-diagnose SOURCES main.cpp
            DEPS soilbin::diagnose soilbin::archive soilbin::io soilbin::cli soilbin::core)
