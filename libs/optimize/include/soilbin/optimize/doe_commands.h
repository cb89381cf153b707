// The subcommands of soilbin-doe, as library calls (docs/soilbin-doe.md): each takes its typed
// flags (registered with Boost.Program_options by apps/soilbin-doe through libs/cli) and returns
// the Status that the tool turns into its exit code (InvalidArgument: a usage error, exit 2).
//   design  a design of experiments (stats::GenerateDesign) as CSV in natural and coded units,
//           optionally its JSON summary, a check that it supports a model, and a comparison with
//           a published design as a set of runs (DataError, exit 1, when they differ)
//   fit     a response surface per response (stats::FitResponseSurface) in coded units:
//           R_coefficients.csv, R_anova.csv, R_anova_sequential.csv, R_fitted.csv, R_fit.json,
//           R_report.txt and, with --grid N, R_surface_grid.csv
// Both read the factors from a table and/or NAME:UNIT:LOW:HIGH flags (ReadFactorTable,
// ParseFactorFlag). Every output is written atomically.
#ifndef SOILBIN_OPTIMIZE_DOE_COMMANDS_H_
#define SOILBIN_OPTIMIZE_DOE_COMMANDS_H_

#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/stats/design.h"
#include "soilbin/stats/response_surface.h"

namespace soilbin::optimize {

inline constexpr char kDoeTool[] = "soilbin-doe";

// A factors table (CSV): name (or parameter, factor), unit (optional), low (or minimum, min),
// high (or maximum, max), one factor a row. Errors name the file (and the cell, from io).
Result<std::vector<stats::Factor>> ReadFactorTable(const std::filesystem::path& path);

// "NAME:UNIT:LOW:HIGH", e.g. "speed_mm_s:mm/s:350:450"; InvalidArgument otherwise.
Result<stats::Factor> ParseFactorFlag(const std::string& text);

// The table's factors (when `file` is not empty), then the flags'.
Result<std::vector<stats::Factor>> GatherFactors(const std::string& file,
                                                 const std::vector<std::string>& flags);

// The CCD axial distance of `--alpha`: a rule ("face", "rotatable", "orthogonal") or a number
// (kCustom with that alpha, in coded units).
struct AxialSetting {
  stats::AxialDistance rule = stats::AxialDistance::kFaceCentred;
  double alpha = 1.0;  // Used when rule == kCustom.
};
// "face", "rotatable", "orthogonal" or a positive number; InvalidArgument otherwise ("custom"
// itself is refused: the number is the custom value).
Result<AxialSetting> AxialSettingFromString(std::string_view text);

struct DesignFlags {
  stats::DesignKind type = stats::DesignKind::kCentralComposite;
  std::string factors_file;
  std::vector<std::string> factor;     // NAME:UNIT:LOW:HIGH.
  std::vector<std::string> generator;  // E.g. "E=-ABCD".
  AxialSetting alpha;
  bool inscribed = false;
  int centre = 0;
  int levels = 2;
  int runs = 0;
  int replicates = 1;
  int lhs_candidates = 1;
  bool randomise = false;
  std::uint64_t seed = 1;
  std::string out;      // Design table (CSV), required.
  std::string summary;  // Design summary (JSON), optional.
  std::string compare;  // A published design (CSV) to compare with, optional.
  // Fail unless the design supports this model (absent: no check).
  std::optional<stats::ModelOrder> check_model;
};
Status RunDesign(const DesignFlags& flags);

struct FitFlags {
  std::string data;
  std::string factors_file;
  std::vector<std::string> factor;
  std::string factor_columns;  // Coded by the observed ranges when no ranges are given.
  std::string responses;       // Comma-separated; each is fitted on its own.
  stats::ModelOrder model = stats::ModelOrder::kQuadratic;
  bool backward = false;
  double alpha_out = 0.10;
  bool no_hierarchy = false;
  std::string out_dir;  // Empty: the working directory.
  std::string prefix;   // File names are <prefix>_<response>_*.
  int grid = 0;         // 0 or ≥ 2 points per axis over the first two factors.
};
// `print`: each fit's text report also goes there (--print); may be null.
Status RunFit(const FitFlags& flags, std::ostream* print);

}  // namespace soilbin::optimize

#endif  // SOILBIN_OPTIMIZE_DOE_COMMANDS_H_
