// soilbin-optimize: fits a response surface per response and finds the factor setting that
// maximises the Derringer–Suich overall desirability (the article's Eq. 3).
//
//   soilbin-optimize --problem sample_data/doe/article_optimisation.json --out-dir opt
//
// Every flag and every key of the problem file is documented in docs/soilbin-optimize.md.
#include <fmt/format.h>

#include <boost/program_options.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "soilbin/cli/cli.h"
#include "soilbin/core/cli.h"
#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/strings.h"
#include "soilbin/core/version.h"
#include "soilbin/io/csv_table.h"
#include "soilbin/stats/desirability.h"
#include "soilbin/stats/optimize.h"
#include "soilbin/stats/report.h"
#include "soilbin/stats/response_surface.h"

namespace po = boost::program_options;
namespace fs = std::filesystem;
using nlohmann::json;

namespace soilbin {
namespace {

constexpr char kTool[] = "soilbin-optimize";

struct ResponseSpec {
  std::string name;
  fs::path data;
  std::string column;
  stats::FitOptions fit;
  stats::DesirabilitySpec desirability;
  bool lower_given = false;
  bool upper_given = false;
};

struct Problem {
  std::vector<stats::Factor> factors;  // Ranges may be filled from the data.
  std::vector<bool> range_given;
  std::vector<ResponseSpec> responses;
  stats::OptimizeOptions options;
  int grid_points = 101;
  std::string grid_x, grid_y;
  std::vector<std::vector<double>> evaluate;
  std::vector<std::map<std::string, double>> evaluate_responses;
};

struct Flags {
  std::string problem;
  std::string out_dir = "optimize";
  std::optional<int> starts, grid, seed_int;
  std::vector<std::string> evaluate;
  std::vector<std::string> evaluate_responses;
  bool print = false;
};

// Reads key `key` of object `o` as T, with the JSON path in the error.
template <typename T>
Status Get(const json& o, const char* key, const std::string& where, T* out, bool required) {
  if (!o.contains(key) || o[key].is_null()) {
    if (required) return ParseError(fmt::format("{}: missing key '{}'", where, key));
    return Status::Ok();
  }
  try {
    *out = o[key].get<T>();
  } catch (const json::exception& e) {
    return ParseError(fmt::format("{}.{}: {}", where, key, e.what()));
  }
  return Status::Ok();
}

// Unknown keys are errors, so that a misspelt "importance" is not silently ignored.
Status CheckKeys(const json& o, std::initializer_list<const char*> allowed,
                 const std::string& where) {
  if (!o.is_object()) return ParseError(fmt::format("{}: expected a JSON object", where));
  for (const auto& [key, value] : o.items()) {
    bool known = false;
    for (const char* a : allowed) known = known || key == a;
    if (!known) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      return ParseError(fmt::format("{}: unknown key '{}' (known: {})", where, key, list));
    }
  }
  return Status::Ok();
}

Result<Problem> ReadProblem(const std::string& path) {
  SOILBIN_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path));
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    return ParseError(fmt::format("{}: {}", path, e.what()));
  }
  SOILBIN_RETURN_IF_ERROR(CheckKeys(j,
                                    {"description", "factors", "responses", "optimizer", "grid",
                                     "evaluate", "evaluate_responses"},
                                    path));
  Problem p;
  const fs::path base = fs::path(path).parent_path();
  if (!j.contains("factors") || !j["factors"].is_array() || j["factors"].empty())
    return ParseError(fmt::format("{}: 'factors' must be a non-empty array", path));
  for (std::size_t i = 0; i < j["factors"].size(); ++i) {
    const json& f = j["factors"][i];
    const std::string where = fmt::format("{}: factors[{}]", path, i);
    SOILBIN_RETURN_IF_ERROR(CheckKeys(f, {"name", "unit", "low", "high"}, where));
    stats::Factor factor;
    SOILBIN_RETURN_IF_ERROR(Get(f, "name", where, &factor.name, true));
    SOILBIN_RETURN_IF_ERROR(Get(f, "unit", where, &factor.unit, false));
    const bool has_low = f.contains("low") && !f["low"].is_null();
    const bool has_high = f.contains("high") && !f["high"].is_null();
    if (has_low != has_high)
      return ParseError(fmt::format("{}: give both 'low' and 'high' or neither", where));
    SOILBIN_RETURN_IF_ERROR(Get(f, "low", where, &factor.low, false));
    SOILBIN_RETURN_IF_ERROR(Get(f, "high", where, &factor.high, false));
    p.factors.push_back(factor);
    p.range_given.push_back(has_low);
  }
  if (!j.contains("responses") || !j["responses"].is_array() || j["responses"].empty())
    return ParseError(fmt::format("{}: 'responses' must be a non-empty array", path));
  for (std::size_t i = 0; i < j["responses"].size(); ++i) {
    const json& r = j["responses"][i];
    const std::string where = fmt::format("{}: responses[{}]", path, i);
    SOILBIN_RETURN_IF_ERROR(
        CheckKeys(r,
                  {"name", "data", "column", "model", "backward", "alpha_out", "goal", "lower",
                   "upper", "target", "shape", "upper_shape", "importance"},
                  where));
    ResponseSpec s;
    std::string data, model = "quadratic", goal;
    SOILBIN_RETURN_IF_ERROR(Get(r, "name", where, &s.name, true));
    SOILBIN_RETURN_IF_ERROR(Get(r, "data", where, &data, true));
    s.data = fs::path(data).is_absolute() ? fs::path(data) : base / data;
    s.column = s.name;
    SOILBIN_RETURN_IF_ERROR(Get(r, "column", where, &s.column, false));
    SOILBIN_RETURN_IF_ERROR(Get(r, "model", where, &model, false));
    auto order = stats::ModelOrderFromString(model);
    if (!order.ok()) return ParseError(fmt::format("{}: {}", where, order.status().message()));
    s.fit.order = *order;
    SOILBIN_RETURN_IF_ERROR(Get(r, "backward", where, &s.fit.backward_elimination, false));
    SOILBIN_RETURN_IF_ERROR(Get(r, "alpha_out", where, &s.fit.alpha_to_remove, false));
    SOILBIN_RETURN_IF_ERROR(Get(r, "goal", where, &goal, true));
    auto g = stats::GoalFromString(goal);
    if (!g.ok()) return ParseError(fmt::format("{}: {}", where, g.status().message()));
    s.desirability.goal = *g;
    s.lower_given = r.contains("lower") && !r["lower"].is_null();
    s.upper_given = r.contains("upper") && !r["upper"].is_null();
    SOILBIN_RETURN_IF_ERROR(Get(r, "lower", where, &s.desirability.lower, false));
    SOILBIN_RETURN_IF_ERROR(Get(r, "upper", where, &s.desirability.upper, false));
    SOILBIN_RETURN_IF_ERROR(Get(r, "target", where, &s.desirability.target,
                                s.desirability.goal == stats::Goal::kTarget));
    SOILBIN_RETURN_IF_ERROR(Get(r, "shape", where, &s.desirability.shape, false));
    SOILBIN_RETURN_IF_ERROR(Get(r, "upper_shape", where, &s.desirability.upper_shape, false));
    SOILBIN_RETURN_IF_ERROR(Get(r, "importance", where, &s.desirability.importance, false));
    std::string error;
    if (!s.fit.IsValid(&error)) return ParseError(fmt::format("{}: {}", where, error));
    p.responses.push_back(s);
  }
  if (j.contains("optimizer")) {
    const json& o = j["optimizer"];
    const std::string where = fmt::format("{}: optimizer", path);
    SOILBIN_RETURN_IF_ERROR(CheckKeys(o, {"starts", "seed", "scan_points"}, where));
    SOILBIN_RETURN_IF_ERROR(Get(o, "starts", where, &p.options.starts, false));
    SOILBIN_RETURN_IF_ERROR(Get(o, "seed", where, &p.options.seed, false));
    SOILBIN_RETURN_IF_ERROR(Get(o, "scan_points", where, &p.options.scan_points, false));
  }
  if (j.contains("grid")) {
    const json& g = j["grid"];
    const std::string where = fmt::format("{}: grid", path);
    SOILBIN_RETURN_IF_ERROR(CheckKeys(g, {"x", "y", "points"}, where));
    SOILBIN_RETURN_IF_ERROR(Get(g, "x", where, &p.grid_x, false));
    SOILBIN_RETURN_IF_ERROR(Get(g, "y", where, &p.grid_y, false));
    SOILBIN_RETURN_IF_ERROR(Get(g, "points", where, &p.grid_points, false));
  }
  if (j.contains("evaluate")) {
    const std::string where = fmt::format("{}: evaluate", path);
    SOILBIN_RETURN_IF_ERROR(Get(j, "evaluate", path, &p.evaluate, false));
    for (const auto& e : p.evaluate)
      if (e.size() != p.factors.size())
        return ParseError(
            fmt::format("{}: each point needs {} factor values", where, p.factors.size()));
  }
  if (j.contains("evaluate_responses"))
    SOILBIN_RETURN_IF_ERROR(Get(j, "evaluate_responses", path, &p.evaluate_responses, false));
  return p;
}

// "450,150" → {450, 150}.
Result<std::vector<double>> ParsePoint(const std::string& text, std::size_t k) {
  std::vector<double> v;
  for (auto part : Split(text, ',')) {
    const auto d = ParseDouble(part);
    if (!d)
      return InvalidArgumentError(fmt::format("--evaluate '{}': '{}' is not a number", text, part));
    v.push_back(*d);
  }
  if (v.size() != k)
    return InvalidArgumentError(
        fmt::format("--evaluate '{}': {} values for {} factors", text, v.size(), k));
  return v;
}

// "draft_N=36.2,rupture_mm2=8550" → map.
Result<std::map<std::string, double>> ParseResponseValues(const std::string& text) {
  std::map<std::string, double> m;
  for (auto part : Split(text, ',')) {
    const auto eq = part.find('=');
    const auto v = eq == std::string_view::npos ? std::nullopt : ParseDouble(part.substr(eq + 1));
    if (!v)
      return InvalidArgumentError(
          fmt::format("--evaluate-responses '{}': expected NAME=VALUE pairs", text));
    m[std::string(Trim(part.substr(0, eq)))] = *v;
  }
  return m;
}

json PointJson(const std::vector<const stats::ResponseSurface*>& fits,
               const stats::DesirabilityPoint& p) {
  json factors = json::object(), responses = json::object(), d = json::object();
  for (std::size_t j = 0; j < p.natural.size(); ++j)
    factors[fits[0]->factors[j].name] = p.natural[j];
  for (std::size_t i = 0; i < fits.size(); ++i) {
    responses[fits[i]->response] = p.responses[i];
    d[fits[i]->response] = p.desirabilities[i];
  }
  return {{"factors", factors},
          {"coded", p.coded},
          {"predicted", responses},
          {"desirability", d},
          {"D", p.overall}};
}

// x y D per line, a blank line after each row of the grid: gnuplot's grid format for pm3d.
std::string GnuplotGridData(const stats::DesirabilityGrid& grid) {
  std::string s = "# x y D (rows of constant y separated by blank lines)\n";
  const std::size_t nx = grid.x.size();
  for (std::size_t iy = 0; iy < grid.y.size(); ++iy) {
    for (std::size_t ix = 0; ix < nx; ++ix)
      s += fmt::format("{} {} {}\n", FormatDoubleRoundTrip(grid.x[ix]),
                       FormatDoubleRoundTrip(grid.y[iy]),
                       FormatDoubleRoundTrip(grid.points[iy * nx + ix].overall));
    s += "\n";
  }
  return s;
}

std::string GnuplotScript(const std::vector<const stats::ResponseSurface*>& fits,
                          const stats::DesirabilityGrid& grid, const stats::DesirabilityPoint& best,
                          const std::vector<std::vector<double>>& evaluated) {
  std::string marks;
  for (const auto& e : evaluated)
    marks += fmt::format("{} {}\n", FormatDoubleRoundTrip(e[grid.factor_x]),
                         FormatDoubleRoundTrip(e[grid.factor_y]));
  const auto& fx = fits[0]->factors[grid.factor_x];
  const auto& fy = fits[0]->factors[grid.factor_y];
  return fmt::format(
      "# Contour map of the overall desirability D with the optimum marked (like the article's\n"
      "# Figure 6). Run in the output directory: gnuplot desirability_contour.gp\n"
      "set terminal pngcairo size 900,700 font ',11' noenhanced\n"
      "set output 'desirability_contour.png'\n"
      "set xlabel '{} ({})'\nset ylabel '{} ({})'\n"
      "set title 'Overall desirability D: maximum {:.3f} at {:.1f} {}, {:.1f} {}'\n"
      "set xrange [{}:{}]\nset yrange [{}:{}]\nset cbrange [0:1]\nset cblabel 'D'\n"
      "set palette rgbformulae 33,13,10\n"
      "set contour base\nset cntrparam levels incremental 0.1,0.1,0.9\n"
      "set table 'desirability_contours.dat'\nunset surface\n"
      "splot 'desirability_grid.dat' using 1:2:3 with lines notitle\nunset table\n"
      "unset contour\nset view map\n"
      "plot 'desirability_grid.dat' using 1:2:3 with image notitle, \\\n"
      "     'desirability_contours.dat' using 1:2 with lines lc rgb 'black' notitle, \\\n"
      "     '-' using 1:2 with points pt 7 ps 2 lc rgb 'red' title 'optimum'{}\n"
      "{} {}\ne\n{}",
      fx.name, fx.unit, fy.name, fy.unit, best.overall, best.natural[grid.factor_x], fx.unit,
      best.natural[grid.factor_y], fy.unit, grid.x.front(), grid.x.back(), grid.y.front(),
      grid.y.back(),
      marks.empty() ? ""
                    : ", \\\n     '-' using 1:2 with points pt 2 ps 2 lw 2 lc rgb 'black' "
                      "title 'evaluated (--evaluate)'",
      FormatDoubleRoundTrip(best.natural[grid.factor_x]),
      FormatDoubleRoundTrip(best.natural[grid.factor_y]), marks.empty() ? "" : marks + "e\n");
}

Status Run(const Flags& flags) {
  SOILBIN_ASSIGN_OR_RETURN(Problem p, ReadProblem(flags.problem));
  if (flags.starts) p.options.starts = *flags.starts;
  if (flags.grid) p.grid_points = *flags.grid;
  if (flags.seed_int) p.options.seed = static_cast<std::uint64_t>(*flags.seed_int);
  std::string error;
  if (!p.options.IsValid(&error)) return InvalidArgumentError(error);
  if (p.grid_points < 2) return InvalidArgumentError("grid points must be ≥ 2");
  const std::size_t k = p.factors.size();
  for (const auto& e : flags.evaluate) {
    SOILBIN_ASSIGN_OR_RETURN(auto v, ParsePoint(e, k));
    p.evaluate.push_back(v);
  }
  for (const auto& e : flags.evaluate_responses) {
    SOILBIN_ASSIGN_OR_RETURN(auto v, ParseResponseValues(e));
    p.evaluate_responses.push_back(v);
  }

  // Read every response's data; factor ranges not given default to the union of observed ranges.
  struct Data {
    Eigen::MatrixXd x;
    Eigen::VectorXd y;
  };
  std::vector<Data> data;
  for (const auto& r : p.responses) {
    SOILBIN_ASSIGN_OR_RETURN(io::CsvTable t, io::ReadCsvFile(r.data));
    Data d{Eigen::MatrixXd(t.num_rows(), k), Eigen::VectorXd(t.num_rows())};
    for (std::size_t j = 0; j < k; ++j) {
      SOILBIN_ASSIGN_OR_RETURN(const std::size_t c, t.ColumnIndex(p.factors[j].name));
      for (std::size_t i = 0; i < t.num_rows(); ++i) {
        SOILBIN_ASSIGN_OR_RETURN(d.x(i, j), t.Number(i, c));
      }
    }
    SOILBIN_ASSIGN_OR_RETURN(const std::size_t c, t.ColumnIndex(r.column));
    for (std::size_t i = 0; i < t.num_rows(); ++i) {
      SOILBIN_ASSIGN_OR_RETURN(d.y(i), t.Number(i, c));
    }
    data.push_back(std::move(d));
  }
  for (std::size_t j = 0; j < k; ++j) {
    if (p.range_given[j]) continue;
    double lo = data[0].x.col(j).minCoeff(), hi = data[0].x.col(j).maxCoeff();
    for (const auto& d : data) {
      lo = std::min(lo, d.x.col(j).minCoeff());
      hi = std::max(hi, d.x.col(j).maxCoeff());
    }
    p.factors[j].low = lo;
    p.factors[j].high = hi;
    LogInfo("factor {}: range [{}, {}] {} from the data", p.factors[j].name, lo, hi,
            p.factors[j].unit);
  }
  SOILBIN_RETURN_IF_ERROR(stats::ValidateFactors(p.factors).WithContext(flags.problem));

  const fs::path dir(flags.out_dir);
  std::vector<stats::ResponseSurface> fits;
  std::vector<stats::DesirabilitySpec> specs;
  json fits_json = json::array();
  for (std::size_t i = 0; i < p.responses.size(); ++i) {
    auto& r = p.responses[i];
    auto fit = stats::FitResponseSurface(p.factors, data[i].x, data[i].y, r.fit, r.name);
    if (!fit.ok()) return fit.status().WithContext(fmt::format("response '{}'", r.name));
    if (!r.lower_given) r.desirability.lower = data[i].y.minCoeff();
    if (!r.upper_given) r.desirability.upper = data[i].y.maxCoeff();
    if (!r.desirability.IsValid(&error))
      return InvalidArgumentError(fmt::format("response '{}': {}", r.name, error));
    LogInfo("{}: {} model, R² = {:.4f}, adj. R² = {:.4f}; desirability {} on [{}, {}]{}{}", r.name,
            stats::ToString(r.fit.order), fit->r_squared, fit->adj_r_squared,
            stats::ToString(r.desirability.goal), r.desirability.lower, r.desirability.upper,
            r.lower_given && r.upper_given ? "" : " (observed range)",
            r.desirability.goal == stats::Goal::kTarget
                ? fmt::format(", target {}", r.desirability.target)
                : "");
    SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(dir / (r.name + "_coefficients.csv"),
                                                stats::FormatCoefficientsCsv(*fit)));
    SOILBIN_RETURN_IF_ERROR(
        WriteFileAtomically(dir / (r.name + "_anova.csv"), stats::FormatAnovaCsv(*fit, false)));
    SOILBIN_RETURN_IF_ERROR(
        WriteFileAtomically(dir / (r.name + "_report.txt"), stats::FormatFitReport(*fit)));
    if (flags.print) std::cout << stats::FormatFitReport(*fit) << "\n";
    fits_json.push_back(
        {{"response", r.name},
         {"data", r.data.string()},
         {"column", r.column},
         {"model", stats::ToString(r.fit.order)},
         {"terms", fit->term_names},
         {"coefficients_coded",
          std::vector<double>(fit->coefficients.data(),
                              fit->coefficients.data() + fit->coefficients.size())},
         {"r_squared", fit->r_squared},
         {"adj_r_squared", fit->adj_r_squared},
         {"pred_r_squared", fit->pred_r_squared ? json(*fit->pred_r_squared) : json(nullptr)},
         {"sigma", fit->sigma},
         {"model_p_value", fit->model.p_value ? json(*fit->model.p_value) : json(nullptr)},
         {"desirability",
          {{"goal", stats::ToString(r.desirability.goal)},
           {"lower", r.desirability.lower},
           {"upper", r.desirability.upper},
           {"limits_from", r.lower_given && r.upper_given ? "problem file" : "observed range"},
           {"target", r.desirability.goal == stats::Goal::kTarget ? json(r.desirability.target)
                                                                  : json(nullptr)},
           {"shape", r.desirability.shape},
           {"upper_shape", r.desirability.upper_shape},
           {"importance", r.desirability.importance}}}});
    fits.push_back(std::move(fit).value());
    specs.push_back(r.desirability);
  }
  std::vector<const stats::ResponseSurface*> ptrs;
  for (const auto& f : fits) ptrs.push_back(&f);

  SOILBIN_ASSIGN_OR_RETURN(const stats::OptimizeSummary opt,
                           stats::MaximizeDesirability(ptrs, specs, p.options));
  std::string where;
  for (std::size_t j = 0; j < k; ++j)
    where += fmt::format("{}{} = {:.4g} {}", j ? ", " : "", p.factors[j].name, opt.best.natural[j],
                         p.factors[j].unit);
  std::string what;
  for (std::size_t i = 0; i < fits.size(); ++i)
    what += fmt::format("{}{} = {:.4g} (d = {:.3f})", i ? ", " : "", fits[i].response,
                        opt.best.responses[i], opt.best.desirabilities[i]);
  LogInfo("optimum D = {:.4f} at {}: {}", opt.best.overall, where, what);

  // Grid for the contour map over two factors, the others at the optimum.
  int gx = 0, gy = k > 1 ? 1 : 0;
  auto find = [&](const std::string& name, int* out) -> Status {
    if (name.empty()) return Status::Ok();
    for (std::size_t j = 0; j < k; ++j)
      if (p.factors[j].name == name) {
        *out = static_cast<int>(j);
        return Status::Ok();
      }
    return InvalidArgumentError(fmt::format("grid factor '{}' is not a factor", name));
  };
  SOILBIN_RETURN_IF_ERROR(find(p.grid_x, &gx));
  SOILBIN_RETURN_IF_ERROR(find(p.grid_y, &gy));
  if (k >= 2) {
    SOILBIN_ASSIGN_OR_RETURN(const stats::DesirabilityGrid grid,
                             stats::EvaluateDesirabilityGrid(ptrs, specs, gx, gy, p.grid_points,
                                                             p.grid_points, opt.best.natural));
    SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(
        dir / "desirability_grid.csv", stats::FormatDesirabilityPointsCsv(ptrs, grid.points)));
    SOILBIN_RETURN_IF_ERROR(
        WriteFileAtomically(dir / "desirability_grid.dat", GnuplotGridData(grid)));
    SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(dir / "desirability_contour.gp",
                                                GnuplotScript(ptrs, grid, opt.best, p.evaluate)));
  }
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(
      dir / "local_optima.csv", stats::FormatDesirabilityPointsCsv(ptrs, opt.local_optima)));

  json evaluated = json::array();
  for (const auto& e : p.evaluate) {
    SOILBIN_ASSIGN_OR_RETURN(const auto pt, stats::EvaluateDesirability(ptrs, specs, e));
    LogInfo("at ({}): D = {:.4f} ({})", fmt::join(e, ", "), pt.overall,
            fmt::join(pt.desirabilities, ", "));
    evaluated.push_back(PointJson(ptrs, pt));
  }
  json evaluated_responses = json::array();
  for (const auto& m : p.evaluate_responses) {
    std::vector<double> y;
    for (const auto& f : fits) {
      const auto it = m.find(f.response);
      if (it == m.end())
        return InvalidArgumentError(
            fmt::format("evaluate_responses: no value for response '{}'", f.response));
      y.push_back(it->second);
    }
    SOILBIN_ASSIGN_OR_RETURN(const double D, stats::OverallDesirability(specs, y));
    json d = json::object();
    for (std::size_t i = 0; i < fits.size(); ++i)
      d[fits[i].response] = stats::Desirability(specs[i], y[i]);
    LogInfo("responses {}: D = {:.4f}", json(m).dump(), D);
    evaluated_responses.push_back({{"responses", m}, {"desirability", d}, {"D", D}});
  }

  json out = {{"problem", flags.problem},
              {"factors", json::array()},
              {"fits", fits_json},
              {"optimum", PointJson(ptrs, opt.best)},
              {"local_optima", opt.local_optima.size()},
              {"starts", opt.starts},
              {"evaluations", opt.evaluations},
              {"seed", p.options.seed},
              {"evaluated_points", evaluated},
              {"evaluated_responses", evaluated_responses},
              {"generator", VersionString()}};
  for (const auto& f : p.factors)
    out["factors"].push_back(
        {{"name", f.name}, {"unit", f.unit}, {"low", f.low}, {"high", f.high}});
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(dir / "optimum.json", out.dump(2) + "\n"));
  LogInfo(
      "wrote {}/optimum.json, local_optima.csv, desirability_grid.csv, "
      "desirability_contour.gp and per-response fits",
      dir.string());
  return Status::Ok();
}

}  // namespace
}  // namespace soilbin

int main(int argc, char** argv) {
  soilbin::Flags flags;
  po::options_description desc(
      "Usage: soilbin-optimize --problem FILE.json [options]\n\nFits a response surface per "
      "response and maximises the Derringer-Suich overall desirability over the factor "
      "box.\n\nOptions");
  // Optional overrides of the problem file: set only when given.
  const auto set_starts = [&](int v) { flags.starts = v; };
  const auto set_grid = [&](int v) { flags.grid = v; };
  const auto set_seed = [&](int v) { flags.seed_int = v; };
  // clang-format off
  desc.add_options()
      ("problem", po::value(&flags.problem)->required(),
       "optimisation problem (JSON): factors, responses with data, goals and limits")
      ("out-dir,o", po::value(&flags.out_dir)->default_value(flags.out_dir), "output directory")
      ("starts", po::value<int>()->notifier(set_starts),
       "local searches (overrides the problem file)")
      ("seed", po::value<int>()->notifier(set_seed),
       "seed of the random starts (overrides the problem file)")
      ("grid", po::value<int>()->notifier(set_grid),
       "points per axis of the desirability grid (default 101)")
      ("evaluate", po::value(&flags.evaluate)->composing(),
       "also report D at this factor setting, e.g. 450,150 (repeatable)")
      ("evaluate-responses", po::value(&flags.evaluate_responses)->composing(),
       "also report D for these response values, e.g. draft_N=36.2,rupture_mm2=8550 (repeatable)")
      ("print", po::bool_switch(&flags.print), "print each fit's text report on stdout");
  // clang-format on
  return soilbin::cli::ParseAndRun(soilbin::kTool, argc, argv, desc, nullptr,
                                   [&] { return soilbin::Run(flags); });
}
