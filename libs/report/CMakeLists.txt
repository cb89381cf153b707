# report: self-contained HTML reports (inline CSS, inline SVG figures, embedded PNG thumbnails).
soilbin_library(NAME report PUBLIC_DEPS soilbin::core)
