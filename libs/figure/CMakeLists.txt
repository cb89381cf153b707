# figure: figures for every tool, drawn by gnuplot (run as a program; Debian gnuplot-nox).
soilbin_library(NAME figure PUBLIC_DEPS soilbin::core)
