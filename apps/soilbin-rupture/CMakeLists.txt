soilbin_app(NAME soilbin-rupture SOURCES main.cpp flags.cpp DEPS soilbin::rupture soilbin::cli soilbin::core)
