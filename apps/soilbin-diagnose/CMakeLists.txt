# soilbin-diagnose: the commands are libs/diagnose (commands.h); the tool reads the lab archive
# (libs/archive) for --experiment-archive.
soilbin_app(NAME soilbin-diagnose SOURCES main.cpp flags.cpp
            DEPS soilbin::diagnose soilbin::archive soilbin::io soilbin::cli soilbin::core)
