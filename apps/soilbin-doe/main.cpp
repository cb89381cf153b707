// soilbin-doe: designs of experiments and response-surface fits.
//
//   soilbin-doe design --type ccd --factors F.csv --generator E=-ABCD --alpha face --centre 2
//                      --out runs.csv
//   soilbin-doe fit --data runs_with_results.csv --factors F.csv --response y --model quadratic
//                   --out-dir fit
//
// The flags of each subcommand; the commands are libs/optimize (doe_commands.h). Every flag is
// documented in docs/soilbin-doe.md.
#include <boost/program_options.hpp>
#include <functional>
#include <iostream>
#include <string>

#include "soilbin/cli/cli.h"
#include "soilbin/cli/flags.h"
#include "soilbin/cli/optional_value.h"
#include "soilbin/optimize/doe_commands.h"

namespace soilbin {
namespace {

namespace po = boost::program_options;
using optimize::kDoeTool;

// Both subcommands' flags, so that a flag of the other one is refused by name.
struct Flags {
  optimize::DesignFlags design;
  optimize::FitFlags fit;
  bool print = false;  // fit --print
};

void Describe(const std::string& command, po::options_description* d, Flags* all) {
  if (command == "design") {
    optimize::DesignFlags& f = all->design;
    // clang-format off
    d->add_options()
        ("type", cli::ParsedValue(&f.type, stats::DesignKindFromString)->default_value("ccd"),
         "ccd, factorial, fractional, box-behnken, plackett-burman or lhs")
        ("factors", po::value(&f.factors_file),
         "factors table (CSV): name|parameter, unit, low|minimum, high|maximum")
        ("factor", po::value(&f.factor)->composing(), "a factor NAME:UNIT:LOW:HIGH (repeatable)")
        ("generator", po::value(&f.generator)->composing(),
         "fraction generator, e.g. E=-ABCD (repeatable; letters A..H, J.. in factor order)")
        ("alpha", cli::ParsedValue(&f.alpha, optimize::AxialSettingFromString)->default_value("face"),
         "CCD axial distance: face, rotatable, orthogonal or a number")
        ("inscribed", po::bool_switch(&f.inscribed),
         "CCD: scale so the axial points sit on the factor limits")
        ("centre", po::value(&f.centre)->default_value(f.centre), "number of centre points")
        ("center", po::value(&f.centre), "alias of --centre")
        ("levels", po::value(&f.levels)->default_value(f.levels), "factorial: levels per factor")
        ("runs", po::value(&f.runs)->default_value(f.runs),
         "plackett-burman: 8, 12, 16, 20 or 24 (0: smallest that fits); lhs: sample count")
        ("replicates", po::value(&f.replicates)->default_value(f.replicates),
         "replicates of the non-centre runs")
        ("lhs-candidates", po::value(&f.lhs_candidates)->default_value(f.lhs_candidates),
         "lhs: draw this many and keep the one with the largest minimum distance")
        ("randomise", po::bool_switch(&f.randomise), "randomise the run order (seeded)")
        ("seed", po::value(&f.seed)->default_value(f.seed), "random seed (run order, lhs)")
        ("out,o", po::value(&f.out)->required(), "design table to write (CSV)")
        ("summary", po::value(&f.summary), "design summary to write (JSON)")
        ("compare", po::value(&f.compare),
         "a published design (CSV) to compare with as a set of runs; exit 1 if it differs")
        ("check-model", cli::ParsedValue(&f.check_model, stats::ModelOrderFromString),
         "fail unless the design supports this model: linear, 2fi or quadratic");
    // clang-format on
  } else if (command == "fit") {
    optimize::FitFlags& f = all->fit;
    // clang-format off
    d->add_options()
        ("data", po::value(&f.data)->required(), "runs with their measured responses (CSV)")
        ("response", po::value(&f.responses)->required(),
         "response column(s), comma-separated; each is fitted on its own")
        ("factors", po::value(&f.factors_file), "factors table (CSV) giving names and ranges")
        ("factor", po::value(&f.factor)->composing(), "a factor NAME:UNIT:LOW:HIGH (repeatable)")
        ("factor-columns", po::value(&f.factor_columns),
         "factor columns when no ranges are given (coded by the observed ranges)")
        ("model", cli::ParsedValue(&f.model, stats::ModelOrderFromString)->default_value("quadratic"),
         "linear, 2fi or quadratic")
        ("backward", po::bool_switch(&f.backward), "backward elimination of terms")
        ("alpha-out", po::value(&f.alpha_out)->default_value(f.alpha_out),
         "backward elimination: remove terms with p above this")
        ("no-hierarchy", po::bool_switch(&f.no_hierarchy),
         "backward elimination: allow removing A while AB or A^2 stays")
        ("out-dir,o", po::value(&f.out_dir)->default_value("."), "output directory")
        ("prefix", po::value(&f.prefix), "output file name stem before the response name")
        ("grid", po::value(&f.grid)->default_value(0),
         "also write <response>_surface_grid.csv: the fit on an N x N grid over the first two "
         "factors, the others at their centre (plot-ready)")
        ("print", po::bool_switch(&all->print), "also print the text report on stdout");
    // clang-format on
  }
}

// `soilbin-doe COMMAND`: its flags (ParseSubcommand) under its own --help caption; errors under
// the tool's name.
int SubMain(const std::string& command, const std::string& caption, int argc, char** argv,
            const std::function<Status(const Flags&)>& run) {
  Flags f;
  return cli::ParseSubcommand(
      kDoeTool, command, argc, argv, {"design", "fit"},
      [&](const std::string& c, po::options_description* d, po::positional_options_description*) {
        Describe(c, d, &f);
      },
      [&] { return run(f); }, {.caption = caption, .prefix = kDoeTool});
}

int DesignMain(int argc, char** argv) {
  return SubMain(
      "design",
      "Usage: soilbin-doe design --type TYPE (--factors FILE | --factor N:U:LO:HI ...) --out FILE "
      "[options]\n\nWrites a design of experiments as CSV in natural and coded units.\n\nOptions",
      argc, argv, [](const Flags& f) { return optimize::RunDesign(f.design); });
}

int FitMain(int argc, char** argv) {
  return SubMain(
      "fit",
      "Usage: soilbin-doe fit --data FILE --response COL (--factors FILE | --factor N:U:LO:HI ... "
      "| --factor-columns A,B) [options]\n\nFits a response surface in coded units and writes the "
      "coefficient table, the ANOVA and the fit statistics.\n\nOptions",
      argc, argv,
      [](const Flags& f) { return optimize::RunFit(f.fit, f.print ? &std::cout : nullptr); });
}

}  // namespace
}  // namespace soilbin

int main(int argc, char** argv) {
  return soilbin::cli::RunSubcommands(
      soilbin::optimize::kDoeTool, argc, argv,
      {{"design",
        "write a design of experiments (CCD, factorial, fractional, Box-Behnken, "
        "Plackett-Burman, Latin hypercube) in natural and coded units",
        soilbin::DesignMain},
       {"fit", "fit a response surface with coefficient table, ANOVA, lack of fit, R², PRESS",
        soilbin::FitMain}});
}
