// soilbin-optimize: fits a response surface per response and finds the factor setting that
// maximises the Derringer–Suich overall desirability (the article's Eq. 3).
//
//   soilbin-optimize --problem sample_data/doe/article_optimisation.json --out-dir opt
//
// Every flag and every key of the problem file is documented in docs/soilbin-optimize.md.
#include <fmt/format.h>

#include <boost/program_options.hpp>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "soilbin/cli/cli.h"
#include "soilbin/core/strings.h"
#include "soilbin/optimize/problem.h"
#include "soilbin/optimize/solve.h"

namespace po = boost::program_options;

namespace soilbin {
namespace {

constexpr char kTool[] = "soilbin-optimize";

struct Flags {
  std::string problem;
  std::string out_dir = "optimize";
  std::optional<int> starts, grid, seed_int;
  std::vector<std::string> evaluate;
  std::vector<std::string> evaluate_responses;
  bool print = false;
};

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

Status Run(const Flags& flags) {
  SOILBIN_ASSIGN_OR_RETURN(optimize::Problem p, optimize::LoadProblem(flags.problem));
  if (flags.starts) p.options.starts = *flags.starts;
  if (flags.grid) p.grid_points = *flags.grid;
  if (flags.seed_int) p.options.seed = static_cast<std::uint64_t>(*flags.seed_int);
  const std::size_t k = p.factors.size();
  for (const auto& e : flags.evaluate) {
    SOILBIN_ASSIGN_OR_RETURN(auto v, ParsePoint(e, k));
    p.evaluate.push_back(v);
  }
  for (const auto& e : flags.evaluate_responses) {
    SOILBIN_ASSIGN_OR_RETURN(auto v, ParseResponseValues(e));
    p.evaluate_responses.push_back(v);
  }
  optimize::SolveOptions options;
  options.out_dir = flags.out_dir;
  options.problem_name = flags.problem;
  if (flags.print) options.fit_reports = &std::cout;
  return optimize::SolveAndWrite(std::move(p), options);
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
