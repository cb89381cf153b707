# signal: tare, resampling, running averages, steady-state windows, replicate aggregation.
soilbin_library(NAME signal PUBLIC_DEPS soilbin::core)
