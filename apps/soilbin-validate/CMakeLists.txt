soilbin_app(NAME soilbin-validate SOURCES main.cpp
            DEPS soilbin::validation soilbin::archive soilbin::io soilbin::cli soilbin::core)
