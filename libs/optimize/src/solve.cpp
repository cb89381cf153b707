#include "soilbin/optimize/solve.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <nlohmann/json.hpp>

#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/strings.h"
#include "soilbin/core/version.h"
#include "soilbin/io/csv_table.h"
#include "soilbin/stats/report.h"

namespace soilbin::optimize {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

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

}  // namespace

Status SolveAndWrite(Problem p, const SolveOptions& options) {
  std::string error;
  if (!p.options.IsValid(&error)) return InvalidArgumentError(error);
  if (p.grid_points < 2) return InvalidArgumentError("grid points must be ≥ 2");
  const std::size_t k = p.factors.size();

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
  SOILBIN_RETURN_IF_ERROR(stats::ValidateFactors(p.factors).WithContext(options.problem_name));

  const fs::path& dir = options.out_dir;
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
    if (options.fit_reports) *options.fit_reports << stats::FormatFitReport(*fit) << "\n";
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

  json out = {{"problem", options.problem_name},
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

}  // namespace soilbin::optimize
