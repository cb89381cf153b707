soilbin_app(NAME soilbin-session SOURCES main.cpp
            DEPS soilbin::processing soilbin::session soilbin::cli soilbin::core)
