// An effect override (format "soilbin-effect-override/1", data_schema/
// diagnose_effect_override.schema.json): the hand-over from soilbin-diagnose to the DEM sweep.
// It lists effects to switch on over the unmodified scenario; the scenario file is never written.
//
//   {"format": "soilbin-effect-override/1", "status": "fingerprint",
//    "effects": [{"effect": "tool_adhesion", "pair": "particle-tool",
//                 "parameter": "adhesion_stress", "value": 5000.0}]}
//
// Each entry switches the catalogue effect `effect` on at one contact pair with its parameter
// `parameter` = `value`:
//   - the effect's other parameters take their catalogue defaults, or
//   - when the pair already has the effect (in the model, or set by the sweep variant), only
//     that parameter changes; the others keep the values they had.
// `pair` names the contact pair: "particle-particle" is [soil_material, soil_material];
// "particle-tool" and "particle-geometry" are [soil_material, tool_material] (the shank and the
// bin walls share the tool material); otherwise two material names "A-B" or "A,B".
// "effects": [] is the baseline: it changes nothing (the same fingerprint, the same runs).
// The other fields (name, unit, value_ci95, theta, status, ...) are the diagnosis' bookkeeping
// and do not change the model.
#ifndef SOILBIN_SOIL_BIN_EFFECT_OVERRIDE_H_
#define SOILBIN_SOIL_BIN_EFFECT_OVERRIDE_H_

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/soil_bin/soil_bin.h"

namespace soilbin::soil_bin {

inline constexpr char kEffectOverrideFormat[] = "soilbin-effect-override/1";

struct EffectOverrideEntry {
  std::string effect;     // Catalogue name (soilbin-dem effects).
  std::string pair;       // As written: "particle-particle", "particle-tool", "soil-steel", ...
  std::string parameter;  // One of the effect's parameters.
  double value = 0;       // In the parameter's unit, inside its valid range.
};

struct EffectOverride {
  std::filesystem::path source;
  std::string sha256;  // Of the file's bytes (recorded in sweep_summary.json).
  std::string status;  // "baseline", "fingerprint", "confirmed", ...; informational.
  std::vector<EffectOverrideEntry> effects;
};

// Parses and checks an override: the format, the types of the fields (errors name the file and
// the JSON path, e.g. "ovr.json: effects[1].value: expected a number, found \"abc\""), the
// effect and parameter names against the DEM catalogue and the value against the parameter's
// valid range. The same (effect, pair, parameter) twice is an error.
Result<EffectOverride> ParseEffectOverride(std::string_view json_text,
                                           const std::filesystem::path& source);
Result<EffectOverride> LoadEffectOverride(const std::filesystem::path& path);

// The materials of an entry's pair name for the bin (see the file comment); an error when the
// name is neither a role nor two of the model's materials.
Result<std::pair<std::string, std::string>> ResolveOverridePair(std::string_view pair,
                                                                const BinSettings& s);

// Adds the override's effects to `variant` (after its own pair changes), so that
// ApplyVariant(*variant, &physics) gives the variant's model with the effects switched on.
// Errors: a pair the model does not have, a merged parameter set the catalogue refuses. The
// variant's CanonicalText (and so the sweep fingerprint) changes with every effective entry.
Status ApplyEffectOverride(const EffectOverride& o, const BinSettings& s, Variant* variant);

// Checks that a variant's model builds (pairs exist, effects resolve, no more effects per pair
// than the engine takes) without running anything: the physics file's own stand-alone scenario
// with the variant applied is built once.
Status CheckVariantBuilds(const BinSettings& s, const Variant& variant);

}  // namespace soilbin::soil_bin

#endif  // SOILBIN_SOIL_BIN_EFFECT_OVERRIDE_H_
