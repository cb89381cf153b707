// Designs of experiments: full and fractional two-level factorials, central composite designs,
// Box–Behnken designs, Plackett–Burman screening designs and Latin hypercube samples.
//
// Every factor has a name, a unit and a range [low, high] in natural units. Coded units map the
// range onto [−1, +1]:
//
//   x = (v − c) / h,   c = (low + high) / 2,   h = (high − low) / 2,   v = c + h·x.
//
// Central composite design (CCD) with k factors: a two-level core (a full 2^k factorial or a
// 2^(k−p) fraction given by generators) at x = ±1, 2k axial points at ±α on each axis, and n_c
// centre points. α is one of
//   face-centred   α = 1                                   (three levels per factor, CCF)
//   rotatable      α = F^(1/4)                             (F = number of core runs)
//   orthogonal     α = [F (√(F + T) − √F)² / 4]^(1/4)      (T = 2k + n_c; Myers & Montgomery)
//   a given value  α > 0.
// With `inscribed` the whole design is scaled by 1/α so that the axial points sit on the range
// limits (CCI); otherwise the core sits on the limits and the axial points may leave the range
// (CCC), which the summary reports per factor.
//
// Fractional factorials: the first k − p factors form a full factorial; every generator sets one
// further factor to ± a product of base factors (the article's Table 3 core is the half fraction
// E = −ABCD). The defining relation (all products of the generator words) and the resolution (the
// length of its shortest word) are reported. Factor letters follow Design-Expert and R's FrF2:
// A, B, …, H, J, K, … (no I, which names the identity).
//
// Box–Behnken (3 ≤ k ≤ 5): every pair of factors at (±1, ±1) with the others at 0, plus centre
// points. Plackett–Burman: N = 8, 12, 16, 20 or 24 runs from the published cyclic generators
// (N = 16 from the Sylvester Hadamard matrix), k ≤ N − 1 columns, orthogonal (XᵀX = N·I).
// Latin hypercube: n samples; each factor's range is cut into n equal strata and each stratum
// holds exactly one sample; optionally the best of several candidates by the maximin distance.
//
// Standard order is Yates order (the first factor changes fastest), core before axial before
// centre runs. Randomised run order and Latin hypercube samples use std::mt19937_64 (whose output
// is fixed by the C++ standard) with a portable Fisher–Yates shuffle, so a seed gives the same
// design on every platform.
#ifndef SOILBIN_STATS_DESIGN_H_
#define SOILBIN_STATS_DESIGN_H_

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "soilbin/core/status.h"

namespace soilbin::stats {

// One experimental factor in natural units.
struct Factor {
  std::string name;  // Column name in design and data tables, e.g. "shear_modulus".
  std::string unit;  // Free text, e.g. "Pa", "mm/s", "-".
  double low = -1.0;
  double high = 1.0;

  double centre() const { return 0.5 * (low + high); }
  double half_range() const { return 0.5 * (high - low); }
  double ToCoded(double natural) const { return (natural - centre()) / half_range(); }
  // Exact at the limits and the centre (interpolates low..high rather than adding to the centre,
  // so coded −1 gives exactly `low`, not low plus rounding).
  double ToNatural(double coded) const {
    if (coded == -1.0) return low;
    if (coded == 1.0) return high;
    const double t = 0.5 * (coded + 1.0);
    return (1.0 - t) * low + t * high;
  }
};

// Checks names (non-empty, unique) and ranges (finite, low < high); the error names the factor.
Status ValidateFactors(const std::vector<Factor>& factors);

// "A", "B", …, "H", "J", … for index 0, 1, …; the index must be < 25.
std::string FactorLetter(int index);

// A regular nx × ny map over two factors of a design space, each spanning its coded range −1..+1,
// with every other factor held at a fixed point: the layout shared by response-surface and
// desirability maps. `x`/`y` are the axes in natural units; `coded` holds one coded point per
// grid node, row-major with y outer (node (ix, iy) is coded[iy * nx + ix]).
struct FactorGrid {
  int factor_x = 0, factor_y = 1;
  std::vector<double> x, y;
  std::vector<std::vector<double>> coded;
};

// Fails (naming the problem) unless factor_x and factor_y are two different factors, nx, ny >= 2
// and `fixed_natural` has one value per factor.
Result<FactorGrid> MakeFactorGrid(const std::vector<Factor>& factors, int factor_x, int factor_y,
                                  int nx, int ny, const std::vector<double>& fixed_natural);

enum class DesignKind {
  kFullFactorial,        // `levels` equally spaced coded levels per factor (2 gives 2^k).
  kFractionalFactorial,  // 2^(k−p) with p generators.
  kCentralComposite,     // Two-level core (full or fractional), axial and centre points.
  kBoxBehnken,
  kPlackettBurman,
  kLatinHypercube,
};
const char* ToString(DesignKind kind);  // "factorial", "fractional", "ccd", "box-behnken",
                                        // "plackett-burman", "lhs"
Result<DesignKind> DesignKindFromString(std::string_view s);

enum class AxialDistance { kFaceCentred, kRotatable, kOrthogonal, kCustom };
const char* ToString(AxialDistance a);  // "face", "rotatable", "orthogonal", "custom"
Result<AxialDistance> AxialDistanceFromString(std::string_view s);

enum class PointType { kFactorial, kAxial, kCentre, kEdge, kScreening, kSample };
const char* ToString(PointType t);  // "factorial", "axial", "centre", "edge", "screening", "sample"

// One generator of a two-level fraction: factor `target` = sign × Π factors in `word`.
struct Generator {
  int target = 0;         // Factor index.
  std::vector<int> word;  // Base factor indices, ascending, each < number of base factors.
  int sign = 1;           // +1 or −1.
};
// Parses "E=-ABCD", "E = ABCD", "F=+ABD" with the letters of FactorLetter; `num_factors` bounds
// the letters. The error quotes the text and says what was expected.
Result<Generator> ParseGenerator(std::string_view text, int num_factors);
std::string ToString(const Generator& g);  // "E=-ABCD"

struct DesignOptions {
  DesignKind kind = DesignKind::kCentralComposite;
  std::vector<Factor> factors;
  // kFullFactorial: levels per factor (≥ 2).
  int levels = 2;
  // kFractionalFactorial, and kCentralComposite with a fractional core: one per generated factor.
  std::vector<Generator> generators;
  // kCentralComposite.
  AxialDistance axial = AxialDistance::kFaceCentred;
  double alpha = 1.0;      // Used when axial == kCustom.
  bool inscribed = false;  // Scale so that ±α sits on the factor limits.
  // kCentralComposite, kBoxBehnken, kFullFactorial, kFractionalFactorial, kPlackettBurman.
  int centre_points = 0;
  // Whole-design replicates of the non-centre runs (≥ 1).
  int replicates = 1;
  // kPlackettBurman: 0 picks the smallest supported N > k. kLatinHypercube: the sample count.
  int runs = 0;
  // kLatinHypercube: candidates drawn, the one with the largest minimum pairwise distance kept.
  int lhs_candidates = 1;
  bool randomise = false;
  std::uint64_t seed = 1;

  bool IsValid(std::string* error) const;
};

struct DesignRun {
  int standard_order = 0;  // 1-based.
  int run_order = 0;       // 1-based; equals standard_order unless randomised.
  PointType type = PointType::kFactorial;
  std::vector<double> coded;
  std::vector<double> natural;
};

struct Design {
  DesignKind kind = DesignKind::kCentralComposite;
  std::vector<Factor> factors;
  std::vector<DesignRun> runs;  // In run order.
  double alpha = 0.0;           // CCD only: the axial distance in coded units of the core.
  std::vector<Generator> generators;
  std::vector<std::string> defining_relation;  // "I=-ABCDE", …; empty for a full core.
  int resolution = 0;                          // 0 for a full core or a non-two-level design.
  std::vector<std::string> notes;              // Human remarks (e.g. axial points beyond limits).

  int num_runs() const { return static_cast<int>(runs.size()); }
  Eigen::MatrixXd CodedMatrix() const;    // runs × factors, in run order.
  Eigen::MatrixXd NaturalMatrix() const;  // runs × factors, in run order.
};

Result<Design> GenerateDesign(const DesignOptions& options);

// Compares two run sets as multisets: every row of `a` must match exactly one row of `b` and vice
// versa, each value within abs_tol + rel_tol·|b|. Used to check a generated design against a
// published table, whose run order is arbitrary.
struct RunSetComparison {
  bool equal = false;
  std::vector<int> unmatched_a;  // 0-based rows of a with no partner in b.
  std::vector<int> unmatched_b;
  std::vector<int> partner_of_a;  // Row of b matched to each row of a, −1 if none.
};
RunSetComparison CompareRunSets(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                double rel_tol = 1e-9, double abs_tol = 1e-12);

}  // namespace soilbin::stats

#endif  // SOILBIN_STATS_DESIGN_H_
