#include "yaml_json.h"

#include <fmt/format.h>

#include "soilbin/core/strings.h"

namespace soilbin::soil_bin {

nlohmann::json YamlToJson(const YAML::Node& n, const std::string& path,
                          std::map<std::string, std::string>* marks) {
  if (n.Mark().line >= 0)
    (*marks)[path] = fmt::format("{}:{}", n.Mark().line + 1, n.Mark().column + 1);
  if (n.IsMap()) {
    nlohmann::json o = nlohmann::json::object();
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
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
        return static_cast<long long>(*d);
      }
      return *d;
    }
    return s;
  }
  return nullptr;
}

}  // namespace soilbin::soil_bin
