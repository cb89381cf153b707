# draft: one Dewesoft export in, one steady-state record out; replicates aggregated; tables and
# figures. Used by soilbin-draft and the session processing.
soilbin_library(NAME draft PUBLIC_DEPS soilbin::signal soilbin::io soilbin::figure soilbin::core
                PRIVATE_DEPS nlohmann_json::nlohmann_json)
soilbin_embed_schema(TARGET soilbin_draft SCHEMA draft_channel_config
                     CONSTANT kDraftChannelConfigSchema)
