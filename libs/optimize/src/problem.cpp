#include "soilbin/optimize/problem.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "schemas/optimize_problem_schema.h"
#include "soilbin/core/file_util.h"
#include "soilbin/io/config_file.h"

namespace soilbin::optimize {
namespace {

using nlohmann::json;

// Sets *out from o[key] when the key is there and not null (the schema has checked the type).
template <typename T>
void Get(const json& o, const char* key, T* out) {
  if (o.contains(key) && !o[key].is_null()) *out = o[key].get<T>();
}

bool Has(const json& o, const char* key) { return o.contains(key) && !o[key].is_null(); }

}  // namespace

Result<Problem> ParseProblem(std::string_view text, const std::filesystem::path& source,
                             bool syntax_json) {
  // Keys, types and ranges: data_schema/optimize_problem.schema.json. The checks below are those
  // a schema does not express (pairs of keys, a key required by another's value, sizes).
  io::ValidateOptions validate;
  validate.schema_name = "data_schema/optimize_problem.schema.json";
  SOILBIN_ASSIGN_OR_RETURN(
      const io::ConfigDocument doc,
      io::LoadConfig(text, source.string(), schemas::kOptimizeProblemSchema, validate,
                     syntax_json ? io::ConfigSyntax::kJson : io::ConfigSyntax::kYaml));
  const json& j = doc.root;
  Problem p;
  const std::filesystem::path base = source.parent_path();
  for (std::size_t i = 0; i < j["factors"].size(); ++i) {
    const json& f = j["factors"][i];
    stats::Factor factor;
    Get(f, "name", &factor.name);
    Get(f, "unit", &factor.unit);
    const bool has_low = Has(f, "low");
    if (has_low != Has(f, "high"))
      return ParseError(
          doc.Message(fmt::format("/factors/{}", i), "give both 'low' and 'high' or neither"));
    Get(f, "low", &factor.low);
    Get(f, "high", &factor.high);
    p.factors.push_back(factor);
    p.range_given.push_back(has_low);
  }
  for (std::size_t i = 0; i < j["responses"].size(); ++i) {
    const json& r = j["responses"][i];
    const std::string pointer = fmt::format("/responses/{}", i);
    ResponseSpec s;
    std::string data, model = "quadratic", goal;
    Get(r, "name", &s.name);
    Get(r, "data", &data);
    s.data = std::filesystem::path(data).is_absolute() ? std::filesystem::path(data) : base / data;
    s.column = s.name;
    Get(r, "column", &s.column);
    Get(r, "model", &model);
    SOILBIN_ASSIGN_OR_RETURN(s.fit.order, stats::ModelOrderFromString(model));
    Get(r, "backward", &s.fit.backward_elimination);
    Get(r, "alpha_out", &s.fit.alpha_to_remove);
    Get(r, "goal", &goal);
    SOILBIN_ASSIGN_OR_RETURN(s.desirability.goal, stats::GoalFromString(goal));
    s.lower_given = Has(r, "lower");
    s.upper_given = Has(r, "upper");
    Get(r, "lower", &s.desirability.lower);
    Get(r, "upper", &s.desirability.upper);
    if (s.desirability.goal == stats::Goal::kTarget && !Has(r, "target"))
      return ParseError(doc.Message(pointer, "missing key 'target' (goal target)"));
    Get(r, "target", &s.desirability.target);
    Get(r, "shape", &s.desirability.shape);
    Get(r, "upper_shape", &s.desirability.upper_shape);
    Get(r, "importance", &s.desirability.importance);
    std::string error;
    if (!s.fit.IsValid(&error)) return ParseError(doc.Message(pointer, error));
    p.responses.push_back(s);
  }
  if (j.contains("optimizer")) {
    const json& o = j["optimizer"];
    Get(o, "starts", &p.options.starts);
    Get(o, "seed", &p.options.seed);
    Get(o, "scan_points", &p.options.scan_points);
  }
  if (j.contains("grid")) {
    const json& g = j["grid"];
    Get(g, "x", &p.grid_x);
    Get(g, "y", &p.grid_y);
    Get(g, "points", &p.grid_points);
  }
  Get(j, "evaluate", &p.evaluate);
  for (std::size_t i = 0; i < p.evaluate.size(); ++i)
    if (p.evaluate[i].size() != p.factors.size())
      return ParseError(doc.Message(fmt::format("/evaluate/{}", i),
                                    fmt::format("each point needs {} factor values, found {}",
                                                p.factors.size(), p.evaluate[i].size())));
  Get(j, "evaluate_responses", &p.evaluate_responses);
  return p;
}

Result<Problem> LoadProblem(const std::filesystem::path& path) {
  SOILBIN_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path));
  return ParseProblem(text, path, io::ConfigSyntaxForPath(path) == io::ConfigSyntax::kJson);
}

}  // namespace soilbin::optimize
