# optimize: soilbin-optimize's problem file (factors, responses with their data tables, goals and
# limits of the Derringer-Suich desirability), loaded by io's configuration loader and validated
# against data_schema/optimize_problem.schema.json, and its work: fits, the maximum of D, the
# output files (docs/soilbin-optimize.md); and soilbin-doe's commands (doe_commands.h: designs and
# response-surface fits from factor tables and data tables, docs/soilbin-doe.md).
soilbin_library(NAME optimize PUBLIC_DEPS soilbin::core soilbin::stats
                PRIVATE_DEPS soilbin::io nlohmann_json::nlohmann_json)
soilbin_embed_schema(TARGET soilbin_optimize SCHEMA optimize_problem
                     CONSTANT kOptimizeProblemSchema)
