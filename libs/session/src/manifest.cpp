#include "soilbin/session/manifest.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

#include "manifest_schema_text.h"
#include "soilbin/core/file_util.h"
#include "soilbin/core/strings.h"
#include "soilbin/core/utf8.h"

namespace soilbin::session {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Position {
  int line = 0;  // 1-based.
  int column = 0;
};

// A JSON tree built from YAML, with the position of every value and every mapping key, keyed by
// the JSON Pointer of the value.
struct LocatedDocument {
  json root;
  std::map<std::string, Position> value_at;
  std::map<std::string, Position> key_at;
};

Position ToPosition(const YAML::Mark& m) { return {m.line + 1, m.column + 1}; }

std::string EscapePointerToken(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out.push_back(c);
  }
  return out;
}

// YAML 1.2 core schema resolution of a plain scalar.
json ResolvePlainScalar(const std::string& s) {
  if (s.empty() || s == "~" || s == "null" || s == "Null" || s == "NULL") return nullptr;
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  {
    std::string_view v = s;
    bool negative = false;
    if (!v.empty() && (v[0] == '+' || v[0] == '-')) {
      negative = v[0] == '-';
      v.remove_prefix(1);
    }
    int base = 10;
    if (StartsWith(v, "0x")) {
      base = 16;
      v.remove_prefix(2);
    } else if (StartsWith(v, "0o")) {
      base = 8;
      v.remove_prefix(2);
    }
    std::int64_t i = 0;
    const auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), i, base);
    if (!v.empty() && ec == std::errc() && ptr == v.data() + v.size()) return negative ? -i : i;
  }
  const std::string lower = ToLower(s);
  if (lower == ".inf" || lower == "+.inf") return std::numeric_limits<double>::infinity();
  if (lower == "-.inf") return -std::numeric_limits<double>::infinity();
  if (lower == ".nan") return std::numeric_limits<double>::quiet_NaN();
  // A YAML float: digits with an optional point and exponent (not "inf"/"nan" spelled out).
  const bool looks_numeric =
      std::all_of(s.begin(), s.end(),
                  [](char c) {
                    return std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' ||
                           c == 'E' || c == '+' || c == '-';
                  }) &&
      std::any_of(s.begin(), s.end(),
                  [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
  if (looks_numeric)
    if (const auto d = ParseDouble(s)) return *d;
  return s;
}

Status ConvertNode(const YAML::Node& node, const std::string& pointer, const std::string& source,
                   LocatedDocument* doc, json* out) {
  doc->value_at[pointer] = ToPosition(node.Mark());
  switch (node.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null:
      *out = nullptr;
      return Status::Ok();
    case YAML::NodeType::Scalar: {
      const std::string& tag = node.Tag();
      if (tag == "!" || tag == "tag:yaml.org,2002:str")
        *out = node.Scalar();  // Quoted (or explicitly tagged) scalars are strings.
      else
        *out = ResolvePlainScalar(node.Scalar());
      return Status::Ok();
    }
    case YAML::NodeType::Sequence: {
      *out = json::array();
      std::size_t index = 0;
      for (const auto& item : node) {
        json value;
        SOILBIN_RETURN_IF_ERROR(
            ConvertNode(item, pointer + "/" + std::to_string(index++), source, doc, &value));
        out->push_back(std::move(value));
      }
      return Status::Ok();
    }
    case YAML::NodeType::Map: {
      *out = json::object();
      for (const auto& kv : node) {
        const Position key_pos = ToPosition(kv.first.Mark());
        if (!kv.first.IsScalar())
          return ParseError(fmt::format("{}:{}:{}: a mapping key must be a plain name", source,
                                        key_pos.line, key_pos.column));
        const std::string key = kv.first.Scalar();
        const std::string child = pointer + "/" + EscapePointerToken(key);
        if (out->contains(key)) {
          const Position first = doc->key_at[child];
          return ParseError(fmt::format("{}:{}:{}: key '{}' repeats the one on line {}", source,
                                        key_pos.line, key_pos.column, key, first.line));
        }
        doc->key_at[child] = key_pos;
        json value;
        SOILBIN_RETURN_IF_ERROR(ConvertNode(kv.second, child, source, doc, &value));
        (*out)[key] = std::move(value);
      }
      return Status::Ok();
    }
  }
  return InternalError("unknown YAML node type");
}

// ---------------------------------------------------------------------------------------------
// Schema violations as human messages.

struct PathToken {
  std::string key;  // Object member, or "" for an array index.
  long index = -1;
};

// valijson context ("<root>", "[runs]", "[3]", "[speed_mm_s]") to tokens, using the document to
// tell indices from keys.
std::vector<PathToken> ContextToTokens(const std::vector<std::string>& context, const json& root) {
  std::vector<PathToken> tokens;
  const json* node = &root;
  for (const std::string& part : context) {
    if (part == "<root>") continue;
    std::string name = part;
    if (name.size() >= 2 && name.front() == '[' && name.back() == ']')
      name = name.substr(1, name.size() - 2);
    PathToken t;
    if (node && node->is_array()) {
      t.index = std::strtol(name.c_str(), nullptr, 10);
      node = t.index >= 0 && static_cast<std::size_t>(t.index) < node->size() ? &(*node)[t.index]
                                                                              : nullptr;
    } else {
      t.key = name;
      node = node && node->is_object() && node->contains(name) ? &(*node)[name] : nullptr;
    }
    tokens.push_back(std::move(t));
  }
  return tokens;
}

std::string TokensToPointer(const std::vector<PathToken>& tokens) {
  std::string p;
  for (const auto& t : tokens)
    p += "/" + (t.index >= 0 ? std::to_string(t.index) : EscapePointerToken(t.key));
  return p;
}

std::string TokensToKeyPath(const std::vector<PathToken>& tokens) {
  std::string p;
  for (const auto& t : tokens) {
    if (t.index >= 0)
      p += "[" + std::to_string(t.index) + "]";
    else
      p += (p.empty() ? "" : ".") + t.key;
  }
  return p;
}

const json* Deref(const json& schema, const json* node) {
  for (int guard = 0; node && node->is_object() && node->contains("$ref") && guard < 16; ++guard) {
    const std::string ref = (*node)["$ref"].get<std::string>();
    if (!StartsWith(ref, "#")) return nullptr;
    const json::json_pointer pointer(ref.substr(1));
    if (!schema.contains(pointer)) return nullptr;
    node = &schema.at(pointer);
  }
  return node;
}

// The subschema that describes the value at `tokens`, or nullptr.
const json* SchemaAt(const json& schema, const std::vector<PathToken>& tokens) {
  const json* node = Deref(schema, &schema);
  for (const auto& t : tokens) {
    if (!node || !node->is_object()) return nullptr;
    if (t.index >= 0) {
      node = node->contains("items") ? &(*node)["items"] : nullptr;
    } else {
      const json* props = node->contains("properties") ? &(*node)["properties"] : nullptr;
      node = props && props->contains(t.key) ? &(*props)[t.key] : nullptr;
    }
    node = Deref(schema, node);
  }
  return node;
}

std::string FormatNumber(const json& v) {
  if (v.is_number_integer()) return std::to_string(v.get<std::int64_t>());
  return FormatDoubleRoundTrip(v.get<double>());
}

std::string TypePhrase(const std::string& type) {
  if (type == "number") return "a number";
  if (type == "integer") return "an integer";
  if (type == "string") return "a text";
  if (type == "boolean") return "true or false";
  if (type == "array") return "a list";
  if (type == "object") return "a mapping";
  if (type == "null") return "nothing";
  return type;
}

// "a number ≥ 0", "one of draft, vertical, lateral", "a date YYYY-MM-DD".
std::string DescribeExpected(const json& s) {
  if (s.contains("enum")) {
    std::vector<std::string> values;
    for (const auto& v : s["enum"])
      values.push_back(v.is_string() ? v.get<std::string>() : v.dump());
    return fmt::format("one of {}", fmt::join(values, ", "));
  }
  std::vector<std::string> parts;
  std::string type_text;
  if (s.contains("type")) {
    if (s["type"].is_array()) {
      std::vector<std::string> t;
      for (const auto& x : s["type"]) t.push_back(TypePhrase(x.get<std::string>()));
      type_text = fmt::format("{}", fmt::join(t, " or "));
    } else {
      type_text = TypePhrase(s["type"].get<std::string>());
    }
  }
  if (s.value("format", "") == "date") type_text = "a date YYYY-MM-DD";
  if (s.contains("minLength") && s["minLength"].get<int>() >= 1 && type_text == "a text")
    type_text = "a non-empty text";
  parts.push_back(type_text.empty() ? "a value" : type_text);
  if (s.contains("exclusiveMinimum")) parts.push_back("> " + FormatNumber(s["exclusiveMinimum"]));
  if (s.contains("minimum")) parts.push_back("≥ " + FormatNumber(s["minimum"]));
  if (s.contains("maximum")) parts.push_back("≤ " + FormatNumber(s["maximum"]));
  if (s.contains("pattern"))
    parts.push_back("made of letters, digits, '.', '_' and '-' (pattern " +
                    s["pattern"].get<std::string>() + ")");
  if (s.contains("minItems"))
    parts.push_back(fmt::format("with at least {} item(s)", s["minItems"].get<int>()));
  std::string out = parts[0];
  for (std::size_t i = 1; i < parts.size(); ++i) out += (i == 1 ? " " : ", ") + parts[i];
  return out;
}

std::string DescribeFound(const json& v) {
  if (v.is_string()) return "\"" + v.get<std::string>() + "\"";
  if (v.is_null()) return "nothing";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_float() && std::isfinite(v.get<double>()) &&
      v.get<double>() == std::floor(v.get<double>()))
    return FormatNumber(v) + ".0";  // YAML "-1.0" is a float, not the integer -1.
  if (v.is_number()) return FormatNumber(v);
  if (v.is_array()) return fmt::format("a list of {} item(s)", v.size());
  return "a mapping";
}

std::string QuotedValue(const std::string& description) {
  // "... 'name'." -> name
  const std::size_t end = description.rfind('\'');
  if (end == std::string::npos || end == 0) return "";
  const std::size_t start = description.rfind('\'', end - 1);
  if (start == std::string::npos) return "";
  return description.substr(start + 1, end - start - 1);
}

struct Violation {
  Position at;
  std::string key_path;
  std::string message;
  std::string ToString(const std::string& source) const {
    return fmt::format("{}:{}:{}: {}{}{}", source, at.line, at.column, key_path,
                       key_path.empty() ? "" : ": ", message);
  }
};

std::vector<Violation> DescribeViolations(const valijson::ValidationResults& results,
                                          const LocatedDocument& doc, const json& schema) {
  // valijson reports a failure at every level (the leaf, then "Failed to validate item #3", ...);
  // keep only the leaves.
  struct Raw {
    std::vector<PathToken> tokens;
    std::string description;
  };
  std::vector<Raw> raw;
  for (const auto& e : results)
    raw.push_back({ContextToTokens(e.context, doc.root), e.description});
  auto is_wrapper = [](const std::string& d) {
    return StartsWith(d, "Failed to validate against schema associated with property") ||
           StartsWith(d, "Failed to validate item") || StartsWith(d, "Cannot validate item") ||
           StartsWith(d, "Failed to validate against a conditional schema") ||
           StartsWith(d, "Failed to validate against child schema") ||
           StartsWith(d, "Failed to validate against additional properties");
  };
  std::vector<Violation> out;
  std::set<std::string> seen;
  for (const auto& r : raw) {
    if (is_wrapper(r.description)) continue;
    const std::string pointer = TokensToPointer(r.tokens);
    const json* value = doc.root.contains(json::json_pointer(pointer))
                            ? &doc.root.at(json::json_pointer(pointer))
                            : nullptr;
    Violation v;
    const auto at = doc.value_at.find(pointer);
    if (at != doc.value_at.end()) v.at = at->second;
    v.key_path = TokensToKeyPath(r.tokens);
    const std::string& d = r.description;
    if (StartsWith(d, "Missing required property")) {
      v.message = fmt::format("missing required key '{}'", QuotedValue(d));
    } else if (StartsWith(d, "Object contains a property that could not be validated")) {
      const std::string key = QuotedValue(d);
      const std::string child = pointer + "/" + EscapePointerToken(key);
      const auto k = doc.key_at.find(child);
      if (k != doc.key_at.end()) v.at = k->second;
      v.key_path += (v.key_path.empty() ? "" : ".") + key;
      std::vector<std::string> allowed;
      if (const json* s = SchemaAt(schema, r.tokens); s && s->contains("properties"))
        for (const auto& [name, unused] : (*s)["properties"].items()) allowed.push_back(name);
      v.message =
          fmt::format("unknown key '{}', expected one of: {}", key, fmt::join(allowed, ", "));
    } else if (StartsWith(d, "Array should contain no fewer than")) {
      v.message = fmt::format(
          "expected {}, found {}",
          [&] {
            const json* s = SchemaAt(schema, r.tokens);
            return s ? DescribeExpected(*s) : std::string("more items");
          }(),
          value ? DescribeFound(*value) : "nothing");
    } else {
      const json* s = SchemaAt(schema, r.tokens);
      const std::string expected = s ? DescribeExpected(*s) : d;
      v.message = fmt::format("expected {}, found {}", expected,
                              value ? DescribeFound(*value) : std::string("nothing"));
    }
    const std::string text = v.ToString("");
    if (seen.insert(text).second) out.push_back(std::move(v));
  }
  std::stable_sort(out.begin(), out.end(), [](const Violation& a, const Violation& b) {
    return std::tie(a.at.line, a.at.column) < std::tie(b.at.line, b.at.column);
  });
  return out;
}

// ---------------------------------------------------------------------------------------------
// Typed extraction (after validation, so types are known to be right).

std::string Str(const json& o, const char* key, std::string fallback = "") {
  return o.contains(key) && o[key].is_string() ? o[key].get<std::string>() : fallback;
}
double Num(const json& o, const char* key, double fallback = 0.0) {
  return o.contains(key) && o[key].is_number() ? o[key].get<double>() : fallback;
}
std::optional<double> OptNum(const json& o, const char* key) {
  if (o.contains(key) && o[key].is_number()) return o[key].get<double>();
  return std::nullopt;
}
// The schema has checked that the value is integral; YAML "-1.0" arrives as a double.
int Int(const json& o, const char* key, int fallback) {
  if (!o.contains(key) || !o[key].is_number()) return fallback;
  return static_cast<int>(std::llround(o[key].get<double>()));
}

template <typename E>
E EnumOr(const json& o, const char* key, E fallback, Result<E> (*from)(std::string_view)) {
  if (!o.contains(key)) return fallback;
  auto r = from(o[key].get<std::string>());
  return r.ok() ? *r : fallback;
}

}  // namespace

std::string_view SessionManifestSchemaJson() { return kSessionManifestSchemaText; }

const char* ToString(ChannelRole r) {
  switch (r) {
    case ChannelRole::kDraft:
      return "draft";
    case ChannelRole::kVertical:
      return "vertical";
    case ChannelRole::kLateral:
      return "lateral";
  }
  return "?";
}
Result<ChannelRole> ChannelRoleFromString(std::string_view s) {
  for (auto r : {ChannelRole::kDraft, ChannelRole::kVertical, ChannelRole::kLateral})
    if (s == ToString(r)) return r;
  return InvalidArgumentError(
      fmt::format("unknown channel role '{}', expected draft, vertical or lateral", s));
}

const char* ToString(TareSource s) {
  switch (s) {
    case TareSource::kSegment:
      return "segment";
    case TareSource::kZeroFile:
      return "zero-file";
    case TareSource::kNone:
      return "none";
  }
  return "?";
}
Result<TareSource> TareSourceFromString(std::string_view s) {
  for (auto t : {TareSource::kSegment, TareSource::kZeroFile, TareSource::kNone})
    if (s == ToString(t)) return t;
  return InvalidArgumentError(
      fmt::format("unknown tare source '{}', expected segment, zero-file or none", s));
}

const char* ToString(MarkerMethod m) {
  switch (m) {
    case MarkerMethod::kAruco:
      return "aruco";
    case MarkerMethod::kCheckerboard:
      return "checkerboard";
    case MarkerMethod::kScale:
      return "scale";
  }
  return "?";
}
Result<MarkerMethod> MarkerMethodFromString(std::string_view s) {
  for (auto m : {MarkerMethod::kAruco, MarkerMethod::kCheckerboard, MarkerMethod::kScale})
    if (s == ToString(m)) return m;
  return InvalidArgumentError(
      fmt::format("unknown marker method '{}', expected aruco, checkerboard or scale", s));
}

const char* ToString(IssueSeverity s) { return s == IssueSeverity::kError ? "error" : "warning"; }

std::string ManifestIssue::ToString() const {
  return fmt::format("{}: {}: {}{}{}", location, session::ToString(severity), key_path,
                     key_path.empty() ? "" : ": ", message);
}

const ChannelSetting* AcquisitionSettings::Channel(ChannelRole role) const {
  for (const auto& c : channels)
    if (c.role == role) return &c;
  return nullptr;
}

bool SessionManifest::RunUsable(std::size_t index) const {
  SOILBIN_CHECK_LT(index, runs.size());
  if (runs[index].exclude) return false;
  for (const auto& issue : issues)
    if (issue.run_index == static_cast<int>(index) && issue.severity == IssueSeverity::kError)
      return false;
  return true;
}

bool SessionManifest::HasErrors() const {
  for (const auto& issue : issues)
    if (issue.severity == IssueSeverity::kError) return true;
  return false;
}

std::vector<Condition> SessionManifest::Conditions() const {
  std::vector<Condition> out;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (!RunUsable(i)) continue;
    auto it = std::find_if(out.begin(), out.end(), [&](const Condition& c) {
      return c.speed_mm_s == runs[i].speed_mm_s && c.depth_mm == runs[i].depth_mm;
    });
    if (it == out.end()) {
      out.push_back({runs[i].speed_mm_s, runs[i].depth_mm, {}});
      it = out.end() - 1;
    }
    it->runs.push_back(static_cast<int>(i));
  }
  std::sort(out.begin(), out.end(), [](const Condition& a, const Condition& b) {
    return std::tie(a.speed_mm_s, a.depth_mm) < std::tie(b.speed_mm_s, b.depth_mm);
  });
  return out;
}

bool ManifestLoadOptions::IsValid(std::string* error) const {
  if (min_replicates < 1) {
    if (error) *error = fmt::format("min_replicates must be >= 1, got {}", min_replicates);
    return false;
  }
  if (max_schema_errors < 1) {
    if (error) *error = fmt::format("max_schema_errors must be >= 1, got {}", max_schema_errors);
    return false;
  }
  return true;
}

Result<SessionManifest> ParseSessionManifest(std::string_view yaml_text, const fs::path& path,
                                             const ManifestLoadOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError(error);
  const std::string source = path.string();
  SOILBIN_RETURN_IF_ERROR(CheckUtf8(yaml_text, source));  // Every string goes into JSON.

  // 1. YAML -> located JSON.
  LocatedDocument doc;
  try {
    const YAML::Node root = YAML::Load(std::string(yaml_text));
    SOILBIN_RETURN_IF_ERROR(ConvertNode(root, "", source, &doc, &doc.root));
  } catch (const YAML::Exception& e) {
    return ParseError(fmt::format("{}:{}:{}: YAML syntax error: {}", source, e.mark.line + 1,
                                  e.mark.column + 1, e.msg));
  }
  if (!doc.root.is_object())
    return ParseError(
        fmt::format("{}:1:1: expected a mapping with schema_version, session, "
                    "acquisition and runs, found {}",
                    source, DescribeFound(doc.root)));

  // 2. Schema validation.
  const json schema_json = json::parse(SessionManifestSchemaJson());
  valijson::Schema schema;
  try {
    valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
    valijson::adapters::NlohmannJsonAdapter schema_adapter(schema_json);
    parser.populateSchema(schema_adapter, schema);
  } catch (const std::exception& e) {
    return InternalError(std::string("the embedded manifest schema is invalid: ") + e.what());
  }
  valijson::Validator validator;
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter document(doc.root);
  if (!validator.validate(schema, document, &results)) {
    const auto violations = DescribeViolations(results, doc, schema_json);
    std::string message = fmt::format(
        "{}: {} schema violation(s) (data_schema/"
        "session_manifest.schema.json):",
        source, violations.size());
    int listed = 0;
    for (const auto& v : violations) {
      if (listed++ == options.max_schema_errors) {
        message += fmt::format("\n  ... and {} more", violations.size() - listed + 1);
        break;
      }
      message += "\n  " + v.ToString(source);
    }
    return ParseError(message);
  }

  // 3. Typed manifest.
  SessionManifest m;
  m.path = path;
  m.dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  const json& root = doc.root;
  m.schema_version = root["schema_version"].get<int>();
  const json& s = root["session"];
  m.session.id = Str(s, "id");
  m.session.date = Str(s, "date");
  m.session.operator_name = Str(s, "operator");
  m.session.location = Str(s, "location");
  m.session.notes = Str(s, "notes");
  const json& soil = s["soil"];
  m.session.soil = {Str(soil, "name"), Str(soil, "texture"), Num(soil, "moisture_pct"),
                    Num(soil, "bulk_density_mg_m3"), OptNum(soil, "cone_index_kpa")};
  const json& tool = s["tool"];
  m.session.tool = {Str(tool, "id"),           Str(tool, "type"),
                    Num(tool, "width_mm"),     OptNum(tool, "thickness_mm"),
                    OptNum(tool, "length_mm"), OptNum(tool, "rake_angle_deg")};
  const json& acq = root["acquisition"];
  m.acquisition.sample_rate_hz = Num(acq, "sample_rate_hz");
  for (const auto& c : acq["channels"]) {
    ChannelSetting ch;
    ch.role = EnumOr(c, "role", ChannelRole::kDraft, &ChannelRoleFromString);
    ch.name = Str(c, "name");
    ch.sign = Int(c, "sign", 1);
    ch.unit = Str(c, "unit");
    m.acquisition.channels.push_back(std::move(ch));
  }
  if (acq.contains("tare")) {
    const json& t = acq["tare"];
    m.acquisition.tare.source = EnumOr(t, "source", TareSource::kSegment, &TareSourceFromString);
    m.acquisition.tare.start_s = Num(t, "start_s", 0.0);
    m.acquisition.tare.duration_s = Num(t, "duration_s", 0.5);
    if (t.contains("zero_file")) m.acquisition.tare.zero_file = m.dir / Str(t, "zero_file");
  }
  if (acq.contains("markers")) {
    const json& k = acq["markers"];
    MarkerLayout& l = m.acquisition.markers;
    l.method = EnumOr(k, "method", MarkerMethod::kAruco, &MarkerMethodFromString);
    l.dictionary = Str(k, "dictionary", l.dictionary);
    l.marker_side_mm = Num(k, "marker_side_mm", l.marker_side_mm);
    l.marker_dx_mm = Num(k, "marker_dx_mm", l.marker_dx_mm);
    l.marker_dy_mm = Num(k, "marker_dy_mm", l.marker_dy_mm);
    l.min_markers = Int(k, "min_markers", l.min_markers);
    l.inner_corners_x = Int(k, "inner_corners_x", l.inner_corners_x);
    l.inner_corners_y = Int(k, "inner_corners_y", l.inner_corners_y);
    l.square_mm = Num(k, "square_mm", l.square_mm);
    l.mm_per_px = Num(k, "mm_per_px", l.mm_per_px);
  }
  const auto where = [&](const std::string& pointer, bool key = false) {
    const auto& table = key ? doc.key_at : doc.value_at;
    const auto it = table.find(pointer);
    const Position p = it == table.end() ? Position{1, 1} : it->second;
    return fmt::format("{}:{}:{}", source, p.line, p.column);
  };
  const json& runs = root["runs"];
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const json& r = runs[i];
    RunEntry run;
    run.id = Str(r, "id");
    run.speed_mm_s = Num(r, "speed_mm_s");
    run.depth_mm = Num(r, "depth_mm");
    run.replicate = Int(r, "replicate", 1);
    run.log = m.dir / Str(r, "log");
    if (r.contains("frames"))
      for (const auto& f : r["frames"]) run.frames.push_back(m.dir / f.get<std::string>());
    if (r.contains("video")) run.video = m.dir / Str(r, "video");
    run.notes = Str(r, "notes");
    run.exclude = r.contains("exclude") && r["exclude"].get<bool>();
    run.exclude_reason = Str(r, "exclude_reason");
    run.line = doc.value_at[fmt::format("/runs/{}", i)].line;
    m.runs.push_back(std::move(run));
  }

  // 4. Semantic checks.
  std::map<std::string, std::size_t> first_with_id;
  for (std::size_t i = 0; i < m.runs.size(); ++i) {
    const auto [it, inserted] = first_with_id.emplace(m.runs[i].id, i);
    if (!inserted) {
      m.issues.push_back(
          {IssueSeverity::kError, where(fmt::format("/runs/{}/id", i)),
           fmt::format("runs[{}].id", i),
           fmt::format("duplicate run id '{}' (first used by runs[{}] on line {}); this run is "
                       "skipped",
                       m.runs[i].id, it->second, m.runs[it->second].line),
           static_cast<int>(i)});
    }
  }
  if (options.check_files) {
    const auto check = [&](const fs::path& file, const std::string& pointer,
                           const std::string& key_path, int run_index) {
      std::error_code ec;
      if (fs::is_regular_file(file, ec)) return;
      const bool is_dir = fs::is_directory(file, ec);
      const std::string as_written = root.at(json::json_pointer(pointer)).get<std::string>();
      m.issues.push_back(
          {IssueSeverity::kError, where(pointer), key_path,
           fmt::format("{} '{}' {} (paths are relative to the manifest's folder {})",
                       is_dir ? "path" : "file", as_written,
                       is_dir ? "is a folder, expected a file" : "not found", m.dir.string()),
           run_index});
    };
    if (acq.contains("tare") && acq["tare"].contains("zero_file"))
      check(m.acquisition.tare.zero_file, "/acquisition/tare/zero_file",
            "acquisition.tare.zero_file", -1);
    for (std::size_t i = 0; i < m.runs.size(); ++i) {
      const int ri = static_cast<int>(i);
      check(m.runs[i].log, fmt::format("/runs/{}/log", i), fmt::format("runs[{}].log", i), ri);
      for (std::size_t f = 0; f < m.runs[i].frames.size(); ++f)
        check(m.runs[i].frames[f], fmt::format("/runs/{}/frames/{}", i, f),
              fmt::format("runs[{}].frames[{}]", i, f), ri);
      if (!m.runs[i].video.empty())
        check(m.runs[i].video, fmt::format("/runs/{}/video", i), fmt::format("runs[{}].video", i),
              ri);
    }
  }
  for (const auto& c : m.Conditions()) {
    if (static_cast<int>(c.runs.size()) >= options.min_replicates) continue;
    const int first = c.runs.front();
    m.issues.push_back(
        {IssueSeverity::kWarning, where(fmt::format("/runs/{}", first)),
         fmt::format("runs[{}]", first),
         fmt::format("condition speed {} mm/s, depth {} mm has {} usable replicate(s), expected at "
                     "least {}: its SD is undefined",
                     FormatDoubleRoundTrip(c.speed_mm_s), FormatDoubleRoundTrip(c.depth_mm),
                     c.runs.size(), options.min_replicates),
         first});
  }
  return m;
}

Result<SessionManifest> LoadSessionManifest(const fs::path& path,
                                            const ManifestLoadOptions& options) {
  SOILBIN_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path));
  return ParseSessionManifest(text, path, options);
}

}  // namespace soilbin::session
