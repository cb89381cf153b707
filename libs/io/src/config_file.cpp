#include "soilbin/io/config_file.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>
#include <set>
#include <tuple>
#include <unordered_map>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>
#include <vector>

#include "soilbin/core/file_util.h"
#include "soilbin/core/strings.h"
#include "soilbin/core/text_position.h"
#include "soilbin/core/utf8.h"

namespace soilbin::io {
namespace {

using nlohmann::json;

TextPosition ToPosition(const YAML::Mark& m) { return {m.line + 1, m.column + 1}; }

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
                   ConfigDocument* doc, json* out) {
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
        const TextPosition key_pos = ToPosition(kv.first.Mark());
        if (!kv.first.IsScalar())
          return ParseError(fmt::format("{}:{}:{}: a mapping key must be a plain name", source,
                                        key_pos.line, key_pos.column));
        const std::string key = kv.first.Scalar();
        const std::string child = pointer + "/" + EscapePointerToken(key);
        if (out->contains(key)) {
          const TextPosition first = doc->key_at[child];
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

}  // namespace

std::string DescribeConfigValue(const json& v) {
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

namespace {

std::string QuotedValue(const std::string& description) {
  // "... 'name'." -> name
  const std::size_t end = description.rfind('\'');
  if (end == std::string::npos || end == 0) return "";
  const std::size_t start = description.rfind('\'', end - 1);
  if (start == std::string::npos) return "";
  return description.substr(start + 1, end - start - 1);
}

struct Violation {
  TextPosition at;
  std::string key_path;
  std::string message;
  std::string ToString(const std::string& source) const {
    return fmt::format("{}:{}:{}: {}{}{}", source, at.line, at.column, key_path,
                       key_path.empty() ? "" : ": ", message);
  }
};

std::vector<Violation> DescribeViolations(const valijson::ValidationResults& results,
                                          const ConfigDocument& doc, const json& schema) {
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
    v.at = doc.At(pointer);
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
          value ? DescribeConfigValue(*value) : "nothing");
    } else {
      const json* s = SchemaAt(schema, r.tokens);
      const std::string expected = s ? DescribeExpected(*s) : d;
      v.message = fmt::format("expected {}, found {}", expected,
                              value ? DescribeConfigValue(*value) : std::string("nothing"));
    }
    const std::string text = v.ToString("");
    if (seen.insert(text).second) out.push_back(std::move(v));
  }
  std::stable_sort(out.begin(), out.end(), [](const Violation& a, const Violation& b) {
    return std::tie(a.at.line, a.at.column) < std::tie(b.at.line, b.at.column);
  });
  return out;
}

// 1-based line and column of byte `offset` in `text`.
TextPosition LineColumn(std::string_view text, std::size_t offset) {
  TextPosition p{1, 1};
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++p.line;
      p.column = 1;
    } else {
      ++p.column;
    }
  }
  return p;
}

// Positions of the values and keys of a JSON text that nlohmann::json has already accepted (so
// the scan may assume well-formed JSON). Keeps a running line/column while it walks the text.
class JsonPositionScanner {
 public:
  JsonPositionScanner(std::string_view text, ConfigDocument* doc) : text_(text), doc_(doc) {}

  void Scan() {
    SkipSpace();
    Value("");
  }

 private:
  void Advance() {
    if (i_ < text_.size() && text_[i_] == '\n') {
      ++line_;
      column_ = 1;
    } else {
      ++column_;
    }
    ++i_;
  }
  void SkipSpace() {
    while (i_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[i_]))) Advance();
  }
  // The string token at i_ (decoded), leaving i_ after its closing quote.
  std::string String() {
    const std::size_t start = i_;
    Advance();  // Opening quote.
    while (i_ < text_.size() && text_[i_] != '"') {
      if (text_[i_] == '\\') Advance();
      Advance();
    }
    Advance();  // Closing quote.
    try {
      return json::parse(text_.substr(start, i_ - start)).get<std::string>();
    } catch (const std::exception&) {
      return std::string(text_.substr(start + 1, i_ - start - 2));
    }
  }
  void Value(const std::string& pointer) {
    if (i_ >= text_.size()) return;
    doc_->value_at[pointer] = {line_, column_};
    const char c = text_[i_];
    if (c == '{') {
      Advance();
      SkipSpace();
      while (i_ < text_.size() && text_[i_] != '}') {
        const TextPosition key_pos{line_, column_};
        const std::string child = pointer + "/" + EscapePointerToken(String());
        doc_->key_at[child] = key_pos;
        SkipSpace();
        Advance();  // ':'
        SkipSpace();
        Value(child);
        SkipSpace();
        if (i_ < text_.size() && text_[i_] == ',') Advance();
        SkipSpace();
      }
      Advance();
    } else if (c == '[') {
      Advance();
      SkipSpace();
      for (std::size_t index = 0; i_ < text_.size() && text_[i_] != ']'; ++index) {
        Value(pointer + "/" + std::to_string(index));
        SkipSpace();
        if (i_ < text_.size() && text_[i_] == ',') Advance();
        SkipSpace();
      }
      Advance();
    } else if (c == '"') {
      String();
    } else {
      while (i_ < text_.size() && text_[i_] != ',' && text_[i_] != '}' && text_[i_] != ']' &&
             !std::isspace(static_cast<unsigned char>(text_[i_])))
        Advance();
    }
  }

  std::string_view text_;
  ConfigDocument* doc_;
  std::size_t i_ = 0;
  int line_ = 1;
  int column_ = 1;
};

}  // namespace

const char* ToString(ConfigSyntax s) { return s == ConfigSyntax::kJson ? "json" : "yaml"; }

Result<ConfigSyntax> ConfigSyntaxFromString(std::string_view s) {
  if (s == "json") return ConfigSyntax::kJson;
  if (s == "yaml") return ConfigSyntax::kYaml;
  return InvalidArgumentError(
      fmt::format("unknown configuration syntax '{}', expected yaml or json", s));
}

ConfigSyntax ConfigSyntaxForPath(const std::filesystem::path& path) {
  return ToLower(path.extension().string()) == ".json" ? ConfigSyntax::kJson : ConfigSyntax::kYaml;
}

std::string EscapePointerToken(std::string_view s) {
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

std::string KeyPathOfPointer(const json& root, std::string_view pointer) {
  std::string path;
  const json* node = &root;
  std::size_t start = 1;
  while (start <= pointer.size() && !pointer.empty()) {
    std::size_t end = pointer.find('/', start);
    if (end == std::string_view::npos) end = pointer.size();
    std::string token(pointer.substr(start, end - start));
    for (std::size_t p; (p = token.find("~1")) != std::string::npos;) token.replace(p, 2, "/");
    for (std::size_t p; (p = token.find("~0")) != std::string::npos;) token.replace(p, 2, "~");
    if (node && node->is_array()) {
      path += "[" + token + "]";
      const long index = std::strtol(token.c_str(), nullptr, 10);
      node =
          index >= 0 && static_cast<std::size_t>(index) < node->size() ? &(*node)[index] : nullptr;
    } else {
      path += (path.empty() ? "" : ".") + token;
      node = node && node->is_object() && node->contains(token) ? &(*node)[token] : nullptr;
    }
    start = end + 1;
  }
  return path;
}

TextPosition ConfigDocument::At(std::string_view pointer) const {
  std::string p(pointer);
  while (true) {
    if (const auto it = value_at.find(p); it != value_at.end() && it->second.line > 0)
      return it->second;
    if (p.empty()) return {1, 1};
    p = p.substr(0, p.rfind('/'));
  }
}

std::string ConfigDocument::Where(std::string_view pointer) const {
  const TextPosition p = At(pointer);
  return fmt::format("{}:{}:{}", source, p.line, p.column);
}

std::string ConfigDocument::Message(std::string_view pointer, std::string_view message) const {
  const std::string key_path = KeyPathOfPointer(root, pointer);
  return fmt::format("{}: {}{}{}", Where(pointer), key_path, key_path.empty() ? "" : ": ", message);
}

Result<ConfigDocument> ParseConfigText(std::string_view text, const std::string& source,
                                       ConfigSyntax syntax) {
  ConfigDocument doc;
  doc.source = source;
  // Every string the file holds goes into JSON, whose writer throws on bytes that are not UTF-8;
  // a NUL makes yaml-cpp decode the stream as UTF-16/32. Both are refused at their byte (found
  // by the fuzzers: tests/fuzz/regressions/{bin,scenario,sweep}).
  SOILBIN_RETURN_IF_ERROR(CheckUtf8(text, source));
  if (syntax == ConfigSyntax::kJson) {
    try {
      doc.root = json::parse(text);
    } catch (const json::parse_error& e) {
      const TextPosition p = LineColumn(text, e.byte > 0 ? e.byte - 1 : 0);
      std::string what = e.what();
      if (const auto at = what.find("syntax error"); at != std::string::npos)
        what = what.substr(at);
      return ParseError(fmt::format("{}:{}:{}: invalid JSON ({})", source, p.line, p.column, what));
    } catch (const json::exception& e) {
      // out_of_range.406: a number past the range of a double ("1e999"), reported without a
      // position; the token it quotes locates it.
      return ParseError(fmt::format("{}{}: invalid JSON ({}){}", source,
                                    WhereQuotedTokenIs(text, e.what()), e.what(),
                                    e.id == 406 ? ": expected a number within the range of a "
                                                  "double (about ±1.8e308)"
                                                : ""));
    }
    JsonPositionScanner(text, &doc).Scan();
    return doc;
  }
  try {
    const YAML::Node root = YAML::Load(std::string(text));
    SOILBIN_RETURN_IF_ERROR(ConvertNode(root, "", source, &doc, &doc.root));
  } catch (const YAML::Exception& e) {
    return ParseError(fmt::format("{}:{}:{}: YAML syntax error: {}", source, e.mark.line + 1,
                                  e.mark.column + 1, e.msg));
  }
  return doc;
}

bool ValidateOptions::IsValid(std::string* error) const {
  if (max_errors < 1) {
    if (error) *error = fmt::format("max_errors must be >= 1, got {}", max_errors);
    return false;
  }
  if (code == StatusCode::kOk) {
    if (error) *error = "a violation's status code must not be kOk";
    return false;
  }
  return true;
}

namespace {

// A schema text parsed and compiled by valijson. Immutable once built, so any number of
// threads validate against one at once (each with its own valijson::Validator).
struct CompiledSchema {
  json schema_json;  // Kept for the messages (DescribeViolations reads titles and enums).
  valijson::Schema schema;
};

// The compiled form of `schema_text`, built once per distinct text and process. Parsing and
// compiling a schema cost more than validating a document against it (the session manifest's:
// about 60 % of ValidateConfig, docs/reliability.md), and every loader validates against one of
// a few embedded texts, so each load paid it again. Keyed by the text
// itself (not its address: a caller may pass a temporary); at most kMaxCached texts are kept
// (past that the cache starts over, for callers that validate against many generated schemas).
Result<std::shared_ptr<const CompiledSchema>> CompileSchema(std::string_view schema_text,
                                                            const std::string& schema_name) {
  constexpr std::size_t kMaxCached = 64;
  static std::mutex mutex;
  // Never destroyed: a loader may run during the destruction of other statics.
  static auto* cache = new std::unordered_map<std::string, std::shared_ptr<const CompiledSchema>>;
  std::lock_guard<std::mutex> lock(mutex);
  if (const auto it = cache->find(std::string(schema_text)); it != cache->end()) return it->second;
  auto compiled = std::make_shared<CompiledSchema>();
  try {
    compiled->schema_json = json::parse(schema_text);
    valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
    valijson::adapters::NlohmannJsonAdapter schema_adapter(compiled->schema_json);
    parser.populateSchema(schema_adapter, compiled->schema);
  } catch (const std::exception& e) {
    return InternalError(fmt::format("the schema {} is invalid: {}", schema_name, e.what()));
  }
  if (cache->size() >= kMaxCached) cache->clear();
  cache->emplace(std::string(schema_text), compiled);
  return std::shared_ptr<const CompiledSchema>(std::move(compiled));
}

}  // namespace

Status ValidateConfig(const ConfigDocument& doc, std::string_view schema_text,
                      const ValidateOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError(error);
  SOILBIN_ASSIGN_OR_RETURN(const std::shared_ptr<const CompiledSchema> compiled,
                           CompileSchema(schema_text, options.schema_name));
  const valijson::Schema& schema = compiled->schema;
  const json& schema_json = compiled->schema_json;
  valijson::Validator validator;
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter document(doc.root);
  try {
    if (validator.validate(schema, document, &results)) return Status::Ok();
  } catch (const std::exception& e) {
    // valijson stops where a value's kind breaks a constraint's own assumption (a "format"
    // constraint given a map): said as a violation of the document, not a crash.
    return Status(options.code,
                  fmt::format("{}: schema violation ({}): {}; expected each value to have the "
                              "kind (string, number, list or map) its schema entry gives",
                              doc.source, options.schema_name, e.what()));
  }
  const auto violations = DescribeViolations(results, doc, schema_json);
  std::string message = fmt::format("{}: {} schema violation(s) ({}):", doc.source,
                                    violations.size(), options.schema_name);
  int listed = 0;
  for (const auto& v : violations) {
    if (listed++ == options.max_errors) {
      message += fmt::format("\n  ... and {} more", violations.size() - listed + 1);
      break;
    }
    message += "\n  " + v.ToString(doc.source);
  }
  return Status(options.code, message);
}

Result<ConfigDocument> LoadConfig(std::string_view text, const std::string& source,
                                  std::string_view schema_json, const ValidateOptions& options,
                                  ConfigSyntax syntax) {
  SOILBIN_ASSIGN_OR_RETURN(ConfigDocument doc, ParseConfigText(text, source, syntax));
  SOILBIN_RETURN_IF_ERROR(ValidateConfig(doc, schema_json, options));
  return doc;
}

Result<ConfigDocument> LoadConfigFile(const std::filesystem::path& path,
                                      std::string_view schema_json,
                                      const ValidateOptions& options) {
  SOILBIN_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path));
  return LoadConfig(text, path.string(), schema_json, options, ConfigSyntaxForPath(path));
}

}  // namespace soilbin::io
