#include "soilbin/stats/design.h"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <limits>
#include <random>
#include <set>

#include "soilbin/core/strings.h"

namespace soilbin::stats {

namespace {

constexpr std::string_view kLetters = "ABCDEFGHJKLMNOPQRSTUVWXYZ";

// Uniform integer in [0, n) from the raw 64-bit stream (rejection sampling, no modulo bias), so
// the sequence does not depend on the standard library's distributions.
std::uint64_t UniformIndex(std::mt19937_64& rng, std::uint64_t n) {
  const std::uint64_t limit =
      std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % n;
  std::uint64_t r;
  do {
    r = rng();
  } while (r >= limit);
  return r % n;
}

double Uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

template <typename T>
void Shuffle(std::vector<T>& v, std::mt19937_64& rng) {
  for (std::size_t i = v.size(); i > 1; --i) {
    const std::size_t j = UniformIndex(rng, i);
    std::swap(v[i - 1], v[j]);
  }
}

// Rows of a two-level full factorial in Yates order: factor j is −1/+1 with period 2^(j+1).
std::vector<std::vector<double>> TwoLevelFull(int k) {
  const int n = 1 << k;
  std::vector<std::vector<double>> rows(n, std::vector<double>(k));
  for (int r = 0; r < n; ++r)
    for (int j = 0; j < k; ++j) rows[r][j] = ((r >> j) & 1) ? 1.0 : -1.0;
  return rows;
}

// Plackett & Burman (1946) first rows for the cyclic constructions.
const char* PlackettBurmanGenerator(int n) {
  switch (n) {
    case 8:
      return "+++-+--";
    case 12:
      return "++-+++---+-";
    case 20:
      return "++--++++-+-+----++-";
    case 24:
      return "+++++-+-++--++--+-+----";
    default:
      return nullptr;
  }
}

// The (n − 1)-column Plackett–Burman matrix, rows × columns in {−1, +1}.
std::vector<std::vector<double>> PlackettBurmanMatrix(int n) {
  std::vector<std::vector<double>> rows;
  if (n == 16) {
    // Sylvester Hadamard matrix H16 (entry (r, c) = (−1)^popcount(r & c)) with its constant
    // column dropped: 15 orthogonal ±1 columns (signs flipped so row 0 is all −1).
    for (int r = 0; r < 16; ++r) {
      std::vector<double> row;
      for (int c = 1; c < 16; ++c)
        row.push_back((std::popcount(static_cast<unsigned>(r & c)) % 2) ? 1.0 : -1.0);
      rows.push_back(row);
    }
    return rows;
  }
  const std::string g = PlackettBurmanGenerator(n);
  const int m = n - 1;
  for (int r = 0; r < m; ++r) {
    std::vector<double> row(m);
    // Row r is the generator cyclically shifted r places to the right.
    for (int c = 0; c < m; ++c) row[c] = g[(c - r + m) % m] == '+' ? 1.0 : -1.0;
    rows.push_back(row);
  }
  rows.push_back(std::vector<double>(m, -1.0));
  return rows;
}

// Generator words as bit masks over all k factors (the target's own bit included), multiplied
// together in every combination: the defining relation's words.
std::vector<std::pair<unsigned, int>> DefiningWords(const std::vector<Generator>& gens) {
  std::vector<std::pair<unsigned, int>> words;
  const int p = static_cast<int>(gens.size());
  for (int mask = 1; mask < (1 << p); ++mask) {
    unsigned bits = 0;
    int sign = 1;
    for (int g = 0; g < p; ++g) {
      if (!((mask >> g) & 1)) continue;
      unsigned w = 1u << gens[g].target;
      for (int f : gens[g].word) w |= 1u << f;
      bits ^= w;
      sign *= gens[g].sign;
    }
    words.push_back({bits, sign});
  }
  return words;
}

std::string WordString(unsigned bits, int sign, int k) {
  std::string s = sign < 0 ? "I=-" : "I=";
  for (int f = 0; f < k; ++f)
    if ((bits >> f) & 1) s += kLetters[f];
  return s;
}

}  // namespace

Result<FactorGrid> MakeFactorGrid(const std::vector<Factor>& factors, int factor_x, int factor_y,
                                  int nx, int ny, const std::vector<double>& fixed_natural) {
  const int k = static_cast<int>(factors.size());
  if (factor_x < 0 || factor_x >= k || factor_y < 0 || factor_y >= k || factor_x == factor_y)
    return InvalidArgumentError(fmt::format(
        "grid factors {} and {} must be two different factors of {}", factor_x, factor_y, k));
  if (nx < 2 || ny < 2) return InvalidArgumentError("a grid needs at least 2 × 2 points");
  if (static_cast<int>(fixed_natural.size()) != k)
    return InvalidArgumentError(fmt::format("the fixed point needs {} values", k));
  FactorGrid grid;
  grid.factor_x = factor_x;
  grid.factor_y = factor_y;
  const auto coded_x = [nx](int ix) { return -1.0 + 2.0 * ix / (nx - 1); };
  const auto coded_y = [ny](int iy) { return -1.0 + 2.0 * iy / (ny - 1); };
  for (int ix = 0; ix < nx; ++ix) grid.x.push_back(factors[factor_x].ToNatural(coded_x(ix)));
  for (int iy = 0; iy < ny; ++iy) grid.y.push_back(factors[factor_y].ToNatural(coded_y(iy)));
  std::vector<double> coded(k);
  for (int j = 0; j < k; ++j) coded[j] = factors[j].ToCoded(fixed_natural[j]);
  grid.coded.reserve(static_cast<std::size_t>(nx) * ny);
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      coded[factor_x] = coded_x(ix);
      coded[factor_y] = coded_y(iy);
      grid.coded.push_back(coded);
    }
  return grid;
}

Status ValidateFactors(const std::vector<Factor>& factors) {
  if (factors.empty()) return InvalidArgumentError("a design needs at least one factor");
  std::set<std::string> names;
  for (std::size_t i = 0; i < factors.size(); ++i) {
    const Factor& f = factors[i];
    const std::string label = f.name.empty() ? fmt::format("factor {}", i + 1) : f.name;
    if (f.name.empty()) return InvalidArgumentError(fmt::format("{}: the name is empty", label));
    if (!names.insert(f.name).second)
      return InvalidArgumentError(fmt::format("factor name '{}' appears twice", f.name));
    if (!std::isfinite(f.low) || !std::isfinite(f.high))
      return InvalidArgumentError(fmt::format("factor '{}': the range is not finite", f.name));
    if (!(f.low < f.high))
      return InvalidArgumentError(
          fmt::format("factor '{}': low ({}) must be below high ({})", f.name, f.low, f.high));
  }
  return Status::Ok();
}

std::string FactorLetter(int index) {
  SOILBIN_CHECK(index >= 0 && index < static_cast<int>(kLetters.size())) << index;
  return std::string(1, kLetters[index]);
}

const char* ToString(DesignKind kind) {
  switch (kind) {
    case DesignKind::kFullFactorial:
      return "factorial";
    case DesignKind::kFractionalFactorial:
      return "fractional";
    case DesignKind::kCentralComposite:
      return "ccd";
    case DesignKind::kBoxBehnken:
      return "box-behnken";
    case DesignKind::kPlackettBurman:
      return "plackett-burman";
    case DesignKind::kLatinHypercube:
      return "lhs";
  }
  return "unknown";
}

Result<DesignKind> DesignKindFromString(std::string_view s) {
  for (DesignKind k :
       {DesignKind::kFullFactorial, DesignKind::kFractionalFactorial, DesignKind::kCentralComposite,
        DesignKind::kBoxBehnken, DesignKind::kPlackettBurman, DesignKind::kLatinHypercube})
    if (s == ToString(k)) return k;
  return InvalidArgumentError(
      fmt::format("unknown design type '{}', expected factorial, fractional, ccd, box-behnken, "
                  "plackett-burman or lhs",
                  s));
}

const char* ToString(AxialDistance a) {
  switch (a) {
    case AxialDistance::kFaceCentred:
      return "face";
    case AxialDistance::kRotatable:
      return "rotatable";
    case AxialDistance::kOrthogonal:
      return "orthogonal";
    case AxialDistance::kCustom:
      return "custom";
  }
  return "unknown";
}

Result<AxialDistance> AxialDistanceFromString(std::string_view s) {
  for (AxialDistance a : {AxialDistance::kFaceCentred, AxialDistance::kRotatable,
                          AxialDistance::kOrthogonal, AxialDistance::kCustom})
    if (s == ToString(a)) return a;
  return InvalidArgumentError(fmt::format(
      "unknown axial distance '{}', expected face, rotatable, orthogonal or custom", s));
}

const char* ToString(PointType t) {
  switch (t) {
    case PointType::kFactorial:
      return "factorial";
    case PointType::kAxial:
      return "axial";
    case PointType::kCentre:
      return "centre";
    case PointType::kEdge:
      return "edge";
    case PointType::kScreening:
      return "screening";
    case PointType::kSample:
      return "sample";
  }
  return "unknown";
}

Result<Generator> ParseGenerator(std::string_view text, int num_factors) {
  auto bad = [&](std::string_view why) {
    return InvalidArgumentError(
        fmt::format("generator '{}': {} (expected e.g. 'E=-ABCD')", text, why));
  };
  auto letter_index = [&](char c) -> int {
    const char u = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    const auto pos = kLetters.find(u);
    if (pos == std::string_view::npos || static_cast<int>(pos) >= num_factors) return -1;
    return static_cast<int>(pos);
  };
  const auto eq = text.find('=');
  if (eq == std::string_view::npos) return bad("no '='");
  const std::string_view lhs = Trim(text.substr(0, eq));
  std::string_view rhs = Trim(text.substr(eq + 1));
  if (lhs.size() != 1) return bad("the left side must be one factor letter");
  Generator g;
  g.target = letter_index(lhs[0]);
  if (g.target < 0)
    return bad(fmt::format("'{}' is not one of the {} factor letters {}", lhs, num_factors,
                           kLetters.substr(0, num_factors)));
  if (!rhs.empty() && (rhs[0] == '-' || rhs[0] == '+')) {
    g.sign = rhs[0] == '-' ? -1 : 1;
    rhs = Trim(rhs.substr(1));
  }
  if (rhs.empty()) return bad("the right side names no factors");
  for (char c : rhs) {
    if (c == '*' || c == ' ') continue;
    const int f = letter_index(c);
    if (f < 0) return bad(fmt::format("'{}' is not a factor letter", c));
    if (std::find(g.word.begin(), g.word.end(), f) != g.word.end())
      return bad(fmt::format("'{}' appears twice", c));
    g.word.push_back(f);
  }
  std::sort(g.word.begin(), g.word.end());
  if (std::find(g.word.begin(), g.word.end(), g.target) != g.word.end())
    return bad("the generated factor appears on its own right side");
  return g;
}

std::string ToString(const Generator& g) {
  std::string s = std::string(1, kLetters[g.target]) + (g.sign < 0 ? "=-" : "=");
  for (int f : g.word) s += kLetters[f];
  return s;
}

bool DesignOptions::IsValid(std::string* error) const {
  auto fail = [&](std::string m) {
    if (error) *error = std::move(m);
    return false;
  };
  const Status fs = ValidateFactors(factors);
  if (!fs.ok()) return fail(fs.message());
  const int k = static_cast<int>(factors.size());
  if (centre_points < 0) return fail("centre_points must be ≥ 0");
  if (replicates < 1) return fail("replicates must be ≥ 1");
  const bool two_level = kind == DesignKind::kFractionalFactorial ||
                         kind == DesignKind::kCentralComposite ||
                         (kind == DesignKind::kFullFactorial && levels == 2);
  if (two_level && k > static_cast<int>(kLetters.size()))
    return fail(fmt::format("at most {} factors in a two-level design", kLetters.size()));
  if (!generators.empty() && kind != DesignKind::kFractionalFactorial &&
      kind != DesignKind::kCentralComposite)
    return fail(
        fmt::format("generators apply only to fractional and ccd designs, not {}", ToString(kind)));
  if (kind == DesignKind::kFractionalFactorial && generators.empty())
    return fail("a fractional factorial needs at least one generator (e.g. E=-ABCD)");
  if (!generators.empty()) {
    const int p = static_cast<int>(generators.size());
    const int base = k - p;
    if (base < 2) return fail(fmt::format("{} generators leave fewer than 2 base factors", p));
    std::set<int> targets;
    for (const Generator& g : generators) {
      if (g.target < base || g.target >= k)
        return fail(fmt::format(
            "generator {}: the generated factor must be one of the last {} factors ({}..{})",
            ToString(g), p, kLetters[base], kLetters[k - 1]));
      if (!targets.insert(g.target).second)
        return fail(fmt::format("factor {} is generated twice", kLetters[g.target]));
      if (g.word.size() < 2)
        return fail(
            fmt::format("generator {}: the word needs at least two base factors", ToString(g)));
      for (int f : g.word)
        if (f >= base)
          return fail(fmt::format("generator {}: {} is not a base factor (base factors {}..{})",
                                  ToString(g), kLetters[f], kLetters[0], kLetters[base - 1]));
      if (g.sign != 1 && g.sign != -1) return fail("generator sign must be +1 or −1");
    }
  }
  switch (kind) {
    case DesignKind::kFullFactorial:
      if (levels < 2) return fail("levels must be ≥ 2");
      if (std::pow(static_cast<double>(levels), k) > 1e6)
        return fail(fmt::format("{}^{} runs is too many", levels, k));
      break;
    case DesignKind::kFractionalFactorial:
      break;
    case DesignKind::kCentralComposite:
      if (k < 2) return fail("a central composite design needs at least 2 factors");
      if (axial == AxialDistance::kCustom && !(alpha > 0.0 && std::isfinite(alpha)))
        return fail(fmt::format("alpha must be a positive number, got {}", alpha));
      break;
    case DesignKind::kBoxBehnken:
      if (k < 3 || k > 5)
        return fail(fmt::format(
            "Box–Behnken designs are built for 3 to 5 factors (pairwise construction), not {}", k));
      break;
    case DesignKind::kPlackettBurman:
      if (runs != 0 && runs != 8 && runs != 12 && runs != 16 && runs != 20 && runs != 24)
        return fail(fmt::format("Plackett–Burman runs must be 8, 12, 16, 20 or 24, not {}", runs));
      if (k > 23) return fail("Plackett–Burman designs here take at most 23 factors");
      if (runs != 0 && k > runs - 1)
        return fail(fmt::format("{} runs screen at most {} factors, not {}", runs, runs - 1, k));
      break;
    case DesignKind::kLatinHypercube:
      if (runs < 2) return fail("a Latin hypercube needs runs ≥ 2");
      if (lhs_candidates < 1) return fail("lhs_candidates must be ≥ 1");
      break;
  }
  return true;
}

Eigen::MatrixXd Design::CodedMatrix() const {
  Eigen::MatrixXd m(runs.size(), factors.size());
  for (std::size_t r = 0; r < runs.size(); ++r)
    for (std::size_t j = 0; j < factors.size(); ++j) m(r, j) = runs[r].coded[j];
  return m;
}

Eigen::MatrixXd Design::NaturalMatrix() const {
  Eigen::MatrixXd m(runs.size(), factors.size());
  for (std::size_t r = 0; r < runs.size(); ++r)
    for (std::size_t j = 0; j < factors.size(); ++j) m(r, j) = runs[r].natural[j];
  return m;
}

Result<Design> GenerateDesign(const DesignOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError(error);
  const int k = static_cast<int>(options.factors.size());
  Design d;
  d.kind = options.kind;
  d.factors = options.factors;
  d.generators = options.generators;
  std::mt19937_64 rng(options.seed);

  std::vector<std::pair<PointType, std::vector<double>>> points;  // Standard order, unreplicated.
  auto add = [&](PointType t, std::vector<double> x) { points.push_back({t, std::move(x)}); };

  // Two-level core (full or fraction) for factorial, fractional and CCD designs.
  auto two_level_core = [&]() {
    const int p = static_cast<int>(options.generators.size());
    const int base = k - p;
    for (auto row : TwoLevelFull(base)) {
      row.resize(k);
      for (const Generator& g : options.generators) {
        double v = g.sign;
        for (int f : g.word) v *= row[f];
        row[g.target] = v;
      }
      add(PointType::kFactorial, row);
    }
    if (p > 0) {
      int res = std::numeric_limits<int>::max();
      for (auto [bits, sign] : DefiningWords(options.generators)) {
        d.defining_relation.push_back(WordString(bits, sign, k));
        res = std::min(res, std::popcount(bits));
      }
      d.resolution = res;
    }
  };

  switch (options.kind) {
    case DesignKind::kFullFactorial: {
      if (options.levels == 2) {
        two_level_core();
      } else {
        const int L = options.levels;
        int n = 1;
        for (int j = 0; j < k; ++j) n *= L;
        for (int r = 0; r < n; ++r) {
          std::vector<double> x(k);
          int rem = r;
          for (int j = 0; j < k; ++j) {
            x[j] = -1.0 + 2.0 * (rem % L) / (L - 1);
            rem /= L;
          }
          add(PointType::kFactorial, x);
        }
      }
      break;
    }
    case DesignKind::kFractionalFactorial:
      two_level_core();
      break;
    case DesignKind::kCentralComposite: {
      two_level_core();
      const double F = static_cast<double>(points.size());
      const double T = 2.0 * k + options.centre_points;
      switch (options.axial) {
        case AxialDistance::kFaceCentred:
          d.alpha = 1.0;
          break;
        case AxialDistance::kRotatable:
          d.alpha = std::pow(F, 0.25);
          break;
        case AxialDistance::kOrthogonal: {
          const double q = std::sqrt(F + T) - std::sqrt(F);
          d.alpha = std::pow(F * q * q / 4.0, 0.25);
          break;
        }
        case AxialDistance::kCustom:
          d.alpha = options.alpha;
          break;
      }
      for (int j = 0; j < k; ++j)
        for (double s : {-1.0, 1.0}) {
          std::vector<double> x(k, 0.0);
          x[j] = s * d.alpha;
          add(PointType::kAxial, x);
        }
      if (options.inscribed)
        for (auto& pt : points)
          for (double& v : pt.second) v /= d.alpha;
      break;
    }
    case DesignKind::kBoxBehnken:
      for (int i = 0; i < k; ++i)
        for (int j = i + 1; j < k; ++j)
          for (const auto& [a, b] :
               std::vector<std::pair<double, double>>{{-1, -1}, {1, -1}, {-1, 1}, {1, 1}}) {
            std::vector<double> x(k, 0.0);
            x[i] = a;
            x[j] = b;
            add(PointType::kEdge, x);
          }
      break;
    case DesignKind::kPlackettBurman: {
      int n = options.runs;
      if (n == 0)
        for (int c : {8, 12, 16, 20, 24})
          if (c - 1 >= k) {
            n = c;
            break;
          }
      for (auto row : PlackettBurmanMatrix(n)) {
        row.resize(k);
        add(PointType::kScreening, row);
      }
      break;
    }
    case DesignKind::kLatinHypercube: {
      const int n = options.runs;
      std::vector<std::vector<double>> best;
      double best_score = -1.0;
      for (int c = 0; c < options.lhs_candidates; ++c) {
        std::vector<std::vector<double>> u(n, std::vector<double>(k));
        for (int j = 0; j < k; ++j) {
          std::vector<int> perm(n);
          for (int i = 0; i < n; ++i) perm[i] = i;
          Shuffle(perm, rng);
          for (int i = 0; i < n; ++i) u[i][j] = (perm[i] + Uniform01(rng)) / n;
        }
        double score = std::numeric_limits<double>::infinity();
        if (options.lhs_candidates > 1)
          for (int a = 0; a < n; ++a)
            for (int b = a + 1; b < n; ++b) {
              double s = 0.0;
              for (int j = 0; j < k; ++j) s += (u[a][j] - u[b][j]) * (u[a][j] - u[b][j]);
              score = std::min(score, s);
            }
        if (score > best_score) {
          best_score = score;
          best = std::move(u);
        }
      }
      for (auto& row : best) {
        for (double& v : row) v = 2.0 * v - 1.0;
        add(PointType::kSample, row);
      }
      break;
    }
  }

  // Replicates of the non-centre runs, then the centre points.
  std::vector<std::pair<PointType, std::vector<double>>> all;
  for (int r = 0; r < options.replicates; ++r) all.insert(all.end(), points.begin(), points.end());
  if (options.kind != DesignKind::kLatinHypercube)
    for (int c = 0; c < options.centre_points; ++c)
      all.push_back({PointType::kCentre, std::vector<double>(k, 0.0)});

  for (std::size_t i = 0; i < all.size(); ++i) {
    DesignRun run;
    run.standard_order = static_cast<int>(i) + 1;
    run.type = all[i].first;
    run.coded = all[i].second;
    for (double& v : run.coded)
      if (v == 0.0) v = 0.0;  // No "-0" in tables.
    run.natural.resize(k);
    for (int j = 0; j < k; ++j) run.natural[j] = d.factors[j].ToNatural(run.coded[j]);
    d.runs.push_back(std::move(run));
  }
  if (options.randomise) Shuffle(d.runs, rng);
  for (std::size_t i = 0; i < d.runs.size(); ++i) d.runs[i].run_order = static_cast<int>(i) + 1;

  if (options.kind == DesignKind::kCentralComposite && !options.inscribed && d.alpha > 1.0)
    for (const Factor& f : d.factors)
      d.notes.push_back(fmt::format(
          "axial points of '{}' at {} and {} {} lie outside its range [{}, {}] (alpha = {:.6g}); "
          "use inscribed to keep them inside",
          f.name, f.ToNatural(-d.alpha), f.ToNatural(d.alpha), f.unit, f.low, f.high, d.alpha));
  if (d.resolution > 0 && d.resolution < 5)
    d.notes.push_back(
        fmt::format("resolution {} fraction: two-factor interactions are aliased with {}",
                    d.resolution, d.resolution <= 3 ? "main effects" : "each other"));
  return d;
}

RunSetComparison CompareRunSets(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double rel_tol,
                                double abs_tol) {
  RunSetComparison c;
  c.partner_of_a.assign(a.rows(), -1);
  if (a.cols() != b.cols()) {
    for (int i = 0; i < a.rows(); ++i) c.unmatched_a.push_back(i);
    for (int i = 0; i < b.rows(); ++i) c.unmatched_b.push_back(i);
    return c;
  }
  std::vector<bool> used(b.rows(), false);
  for (int i = 0; i < a.rows(); ++i) {
    for (int j = 0; j < b.rows(); ++j) {
      if (used[j]) continue;
      bool same = true;
      for (int col = 0; col < a.cols() && same; ++col)
        same = std::abs(a(i, col) - b(j, col)) <= abs_tol + rel_tol * std::abs(b(j, col));
      if (same) {
        used[j] = true;
        c.partner_of_a[i] = j;
        break;
      }
    }
    if (c.partner_of_a[i] < 0) c.unmatched_a.push_back(i);
  }
  for (int j = 0; j < b.rows(); ++j)
    if (!used[j]) c.unmatched_b.push_back(j);
  c.equal = c.unmatched_a.empty() && c.unmatched_b.empty();
  return c;
}

}  // namespace soilbin::stats
