# profile: geometry of a soil-rupture cross-section (surface fit, trapezoid area, width, depth).
# Plain point vectors in, no images: the DEM virtual soil bin reuses it.
soilbin_library(NAME profile PUBLIC_DEPS soilbin::core PRIVATE_DEPS fmt::fmt)
