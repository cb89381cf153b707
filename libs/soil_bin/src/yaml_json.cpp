#include "yaml_json.h"

#include <fmt/format.h>

#include <cmath>

#include "soilbin/core/strings.h"

namespace soilbin::soil_bin {

nlohmann::json YamlToJson(const YAML::Node& n, const std::string& path,
                          std::map<std::string, std::string>* marks) {
  if (n.Mark().line >= 0)
    (*marks)[path] = fmt::format("{}:{}", n.Mark().line + 1, n.Mark().column + 1);
  if (n.IsMap()) {
    nlohmann::json o = nlohmann::json::object();
    for (const auto& kv : n) {
      // A key that is a map or a list has no string form (yaml-cpp would throw BadConversion).
      if (!kv.first.IsScalar())
        throw YAML::ParserException(kv.first.Mark(),
                                    "a key must be a single value, not a map or a list");
      const std::string k = kv.first.Scalar();
      o[k] = YamlToJson(kv.second, path.empty() ? k : path + "." + k, marks);
    }
    return o;
  }
  if (n.IsSequence()) {
    nlohmann::json a = nlohmann::json::array();
    for (std::size_t i = 0; i < n.size(); ++i) {
      a.push_back(YamlToJson(n[i], fmt::format("{}[{}]", path, i), marks));
    }
    return a;
  }
  if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    if (n.Tag() == "!") return s;  // Quoted.
    if (s == "true") return true;
    if (s == "false") return false;
    if (const auto d = ParseDouble(s)) {
      if (s.find_first_not_of("+-0123456789") == std::string::npos) {
        // Only where it fits (a cast of a larger double is undefined); else the double.
        if (std::fabs(*d) < 9.2e18) return static_cast<long long>(*d);
      }
      return *d;
    }
    return s;
  }
  return nullptr;
}

}  // namespace soilbin::soil_bin
