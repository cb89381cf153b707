// Effect overrides from soilbin-diagnose on top of the soil-bin model (effect_override.h).
#include "soilbin/soil_bin/effect_override.h"

#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "soilbin/core/file_util.h"
#include "soilbin/core/sha256.h"
#include "soilbin/core/strings.h"
#include "soilbin/dem/effect.h"
#include "soilbin/dem/scenario.h"
#include "soilbin/dem/simulation.h"

namespace soilbin::soil_bin {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// "line L, column C" of a byte offset (for JSON syntax errors).
std::string LineColumn(std::string_view text, std::size_t byte) {
  int line = 1, column = 1;
  for (std::size_t i = 0; i < std::min(byte, text.size()); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return fmt::format("{}:{}", line, column);
}

std::string Found(const json& j) {
  const std::string d = j.dump();
  return d.size() > 40 ? d.substr(0, 37) + "..." : d;
}

std::string CatalogueNames() {
  std::string names;
  for (const auto& e : dem::EffectCatalogue::Get().effects()) {
    names += (names.empty() ? "" : ", ") + e->info().name;
  }
  return names;
}

const dem::EffectParameterInfo* FindParameter(const dem::EffectInfo& info, std::string_view name) {
  for (const auto& p : info.parameters) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

const dem::Scenario::Pair* FindPair(const dem::Scenario& sc, const std::string& a,
                                    const std::string& b) {
  for (const auto& p : sc.pairs) {
    if ((p.a == a && p.b == b) || (p.a == b && p.b == a)) return &p;
  }
  return nullptr;
}

}  // namespace

Result<EffectOverride> ParseEffectOverride(std::string_view json_text, const fs::path& source) {
  const std::string file = source.string();
  json j;
  try {
    j = json::parse(json_text);
  } catch (const json::parse_error& e) {
    return ParseError(fmt::format("{}:{}: not valid JSON: {}", file,
                                  LineColumn(json_text, e.byte > 0 ? e.byte - 1 : 0), e.what()));
  } catch (const json::exception& e) {  // out_of_range: a number overflows a double.
    return ParseError(fmt::format("{}: not valid JSON: {}", file, e.what()));
  }
  auto bad = [&](const std::string& path, const std::string& what) {
    return DataError(fmt::format("{}: {}: {}", file, path, what));
  };
  if (!j.is_object()) return bad("(root)", "expected an object, found " + Found(j));
  if (!j.contains("format")) {
    return bad("format", fmt::format("missing (expected \"{}\")", kEffectOverrideFormat));
  }
  if (!j["format"].is_string() || j["format"].get<std::string>() != kEffectOverrideFormat) {
    return bad("format",
               fmt::format("expected \"{}\", found {}", kEffectOverrideFormat, Found(j["format"])));
  }
  EffectOverride o;
  o.source = source;
  o.sha256 = Sha256Hex(json_text);
  if (j.contains("status")) {
    // Any text: the diagnosis' state of the strength (predicted, confirmed, ...), not the model.
    if (!j["status"].is_string()) {
      return bad("status", "expected a string, found " + Found(j["status"]));
    }
    o.status = j["status"].get<std::string>();
  }
  if (!j.contains("effects")) return bad("effects", "missing (expected an array; [] = baseline)");
  const json& effects = j["effects"];
  if (!effects.is_array()) return bad("effects", "expected an array, found " + Found(effects));
  const auto& catalogue = dem::EffectCatalogue::Get();
  for (std::size_t i = 0; i < effects.size(); ++i) {
    const std::string at = fmt::format("effects[{}]", i);
    const json& e = effects[i];
    if (!e.is_object()) return bad(at, "expected an object, found " + Found(e));
    EffectOverrideEntry entry;
    for (const char* key : {"effect", "pair", "parameter"}) {
      if (!e.contains(key)) return bad(at + "." + key, "missing (expected a string)");
      if (!e[key].is_string() || e[key].get<std::string>().empty()) {
        return bad(at + "." + key, "expected a non-empty string, found " + Found(e[key]));
      }
    }
    entry.effect = e["effect"].get<std::string>();
    entry.pair = e["pair"].get<std::string>();
    entry.parameter = e["parameter"].get<std::string>();
    if (!e.contains("value")) return bad(at + ".value", "missing (expected a number)");
    if (!e["value"].is_number()) {
      return bad(at + ".value", "expected a number, found " + Found(e["value"]));
    }
    entry.value = e["value"].get<double>();
    const dem::ContactEffect* effect = catalogue.Find(entry.effect);
    if (!effect) {
      return bad(at + ".effect", fmt::format("unknown effect '{}' (the DEM catalogue has: {}; "
                                             "see soilbin-dem effects)",
                                             entry.effect, CatalogueNames()));
    }
    const dem::EffectInfo& info = effect->info();
    const dem::EffectParameterInfo* p = FindParameter(info, entry.parameter);
    if (!p) {
      std::string have;
      for (const auto& q : info.parameters) have += (have.empty() ? "" : ", ") + q.name;
      return bad(at + ".parameter", fmt::format("effect '{}' has no parameter '{}' (it has: {})",
                                                entry.effect, entry.parameter, have));
    }
    if (!(entry.value >= p->min_value && entry.value <= p->max_value)) {
      return bad(
          at + ".value",
          fmt::format("{}.{} = {:g} {} is outside its valid range [{:g}, {:g}]", entry.effect,
                      entry.parameter, entry.value, p->unit, p->min_value, p->max_value));
    }
    for (std::size_t k = 0; k < o.effects.size(); ++k) {
      const auto& q = o.effects[k];
      if (q.effect == entry.effect && q.pair == entry.pair && q.parameter == entry.parameter) {
        return bad(at, fmt::format("sets {}.{} at pair '{}' again (effects[{}] already does)",
                                   entry.effect, entry.parameter, entry.pair, k));
      }
    }
    o.effects.push_back(entry);
  }
  return o;
}

Result<EffectOverride> LoadEffectOverride(const fs::path& path) {
  SOILBIN_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path));
  return ParseEffectOverride(text, path);
}

Result<std::pair<std::string, std::string>> ResolveOverridePair(std::string_view pair,
                                                                const BinSettings& s) {
  const std::string name(Trim(pair));
  if (name == "particle-particle") return std::make_pair(s.soil_material, s.soil_material);
  if (name == "particle-tool" || name == "particle-geometry") {
    return std::make_pair(s.soil_material, s.tool_material);
  }
  auto known = [&](std::string_view m) {
    return std::any_of(s.physics.materials.begin(), s.physics.materials.end(),
                       [&](const dem::Material& x) { return x.name == m; });
  };
  std::vector<std::pair<std::string, std::string>> splits;
  if (name.find(',') != std::string::npos) {
    const auto cut = name.find(',');
    splits.emplace_back(Trim(std::string_view(name).substr(0, cut)),
                        Trim(std::string_view(name).substr(cut + 1)));
  } else {
    // Material names may hold '-' themselves: every cut that gives two known materials counts.
    for (std::size_t cut = name.find('-'); cut != std::string::npos;
         cut = name.find('-', cut + 1)) {
      const std::string a = name.substr(0, cut), b = name.substr(cut + 1);
      if (known(a) && known(b)) splits.emplace_back(a, b);
    }
  }
  std::string materials;
  for (const auto& m : s.physics.materials) materials += (materials.empty() ? "" : ", ") + m.name;
  const std::string expected = fmt::format(
      "expected particle-particle, particle-tool, particle-geometry, or two of the model's "
      "materials ({}) as A-B or A,B",
      materials);
  if (splits.size() > 1) {
    return DataError(fmt::format("pair '{}' is ambiguous: {}", name, expected));
  }
  if (splits.empty() || !known(splits[0].first) || !known(splits[0].second)) {
    return DataError(fmt::format("unknown pair '{}': {}", name, expected));
  }
  return splits[0];
}

Status ApplyEffectOverride(const EffectOverride& o, const BinSettings& s, Variant* variant) {
  const std::string file = o.source.string();
  // The model as the variant leaves it, updated entry by entry so that two entries on one
  // effect merge.
  dem::Scenario model = s.physics;
  SOILBIN_RETURN_IF_ERROR(ApplyVariant(*variant, &model));
  const auto& catalogue = dem::EffectCatalogue::Get();
  for (std::size_t i = 0; i < o.effects.size(); ++i) {
    const EffectOverrideEntry& e = o.effects[i];
    const std::string at = fmt::format("{}: effects[{}]", file, i);
    auto ab = ResolveOverridePair(e.pair, s);
    if (!ab.ok()) return ab.status().WithContext(at + ".pair");
    const dem::Scenario::Pair* pair = FindPair(model, ab->first, ab->second);
    if (!pair) {
      std::string have;
      for (const auto& p : model.pairs)
        have += fmt::format("{}[{}, {}]", have.empty() ? "" : ", ", p.a, p.b);
      return DataError(
          fmt::format("{}.pair: the model ({}) has no contact pair [{}, {}] (it has: {})", at,
                      s.physics.name, ab->first, ab->second, have));
    }
    dem::EffectSetting setting{e.effect, {}};
    for (const auto& old : pair->properties.effects) {
      if (old.name == e.effect) setting = old;  // Already on: keep its other parameters.
    }
    bool set = false;
    for (auto& [k, v] : setting.given) {
      if (k == e.parameter) {
        v = e.value;
        set = true;
      }
    }
    if (!set) setting.given.emplace_back(e.parameter, e.value);
    const dem::ContactEffect* effect = catalogue.Find(e.effect);
    if (!effect) return DataError(fmt::format("{}.effect: unknown effect '{}'", at, e.effect));
    std::vector<double> resolved(effect->info().parameters.size());
    const Status st = dem::ResolveEffectParameters(*effect, setting.given, resolved.data());
    if (!st.ok()) return DataError(fmt::format("{}: {}", at, st.message()));
    PairOverride po;
    po.a = ab->first;
    po.b = ab->second;
    po.effects.push_back(setting);
    Variant step;
    step.name = variant->name;
    step.pairs.push_back(po);
    SOILBIN_RETURN_IF_ERROR(ApplyVariant(step, &model));
    variant->pairs.push_back(po);
  }
  return Status::Ok();
}

Status CheckVariantBuilds(const BinSettings& s, const Variant& variant) {
  dem::Scenario sc = s.physics;
  SOILBIN_RETURN_IF_ERROR(ApplyVariant(variant, &sc));
  if (const Status st = ToRunSize(s, &sc); !st.ok()) {
    return DataError(fmt::format("variant '{}': {}", variant.name, st.message()));
  }
  sc.output = {};
  auto sim = dem::BuildSimulation(sc);
  if (!sim.ok()) {
    return DataError(fmt::format("variant '{}': the model does not build: {}", variant.name,
                                 sim.status().message()));
  }
  return Status::Ok();
}

}  // namespace soilbin::soil_bin
