// A calibration of known truth on the real virtual tests (reduced size): the target is the DEM's
// own angle of repose at known parameters, and soilbin-calibrate identify must recover what that
// target can pin down and say what it cannot.
//
// The soil is cohesionless (tests/data/calib/soil_cohesionless.yaml: Hertz-Mindlin with EPSD
// rolling resistance, Table 1/4 values, no EEPA), two parameters are free: soil-soil static
// friction (0.1-0.6) and soil shear modulus (1-10 MPa, Table 2). Physics: a cohesionless pile's
// angle is set by sliding and rolling friction; the shear modulus only sets how far the grains
// overlap (a fraction of a per cent of their size here), not the slope at which they can rest. So
// the repose target pins static friction and leaves the shear modulus free, which is what the
// tool has to report, with an uncertainty that the truth falls within.
//
// The truth run is part of the test (`soilbin-calibrate evaluate` at the true parameters, the
// same virtual-test options as the calibration); its standard error over the pile's sectors is
// the target's sd. 7 to 11 repose runs of the reduced test in a 50 mm x 70 mm tube (5 mm
// spheres, ≈ 1,100 particles; the 40 mm tube's pile is too noisy), 2 at a time.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "soilbin/core/file_util.h"
#include "test_util.h"

namespace soilbin {
namespace {

constexpr double kTrueFriction = 0.30;
constexpr double kTrueShearModulus = 3.0e6;

// Rows of a CSV file with a header, as maps column -> text.
std::vector<std::map<std::string, std::string>> ReadCsv(const std::filesystem::path& path) {
  std::vector<std::map<std::string, std::string>> rows;
  auto text = ReadFileToString(path);
  EXPECT_TRUE(text.ok()) << path;
  if (!text.ok()) return rows;
  std::istringstream in(*text);
  std::string line;
  std::vector<std::string> header;
  auto split = [](const std::string& l) {
    std::vector<std::string> out;
    std::stringstream ss(l);
    std::string cell;
    while (std::getline(ss, cell, ',')) out.push_back(cell);
    return out;
  };
  std::getline(in, line);
  header = split(line);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto cells = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

std::string Parameters() {
  return R"(parameters:
  - {name: static_friction, unit: "-", low: 0.10, high: 0.60,
     maps_to: {kind: pair_friction, pair: [soil, soil]}}
  - {name: shear_modulus, unit: Pa, low: 1.0e6, high: 1.0e7,
     maps_to: {kind: material_shear_modulus, material: soil}}
)";
}

std::string Command(const std::string& sub, const std::filesystem::path& file,
                    const std::filesystem::path& out, const std::string& extra = "") {
  return fmt::format("{} {} -c {} -o {} -q --no-figures {}",
                     testing::BinaryPath("soilbin-calibrate").string(), sub, file.string(),
                     out.string(), extra);
}

TEST(CalibDemKnownTruth, ReposePinsStaticFrictionAndLeavesShearModulusFree) {
  testing::ScratchDir dir;
  const std::string soil = testing::TestDataPath("calib/soil_cohesionless.yaml").string();
  // 1. The truth: the reduced repose test at the true parameters.
  const std::string truth_file = fmt::format(R"(name: known_truth_run
soil_model: {}
max_parallel: 2
{}tests:
  - {{name: repose, options: {{container_diameter: 0.05, bed_height: 0.07}}}}
targets:
  - {{name: repose_deg, unit: deg, test: repose, measured: 1}}
  - {{name: repose_se_deg, unit: deg, test: repose, measured: 1}}
)",
                                             soil, Parameters());
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "truth.yaml", truth_file));
  std::string output;
  ASSERT_EQ(testing::RunCommand(Command("evaluate", dir / "truth.yaml", dir / "truth"), &output), 0)
      << output;
  const auto truth = ReadCsv(dir / "truth" / "evaluate.csv");
  ASSERT_EQ(truth.size(), 2u);
  const double target = std::stod(truth[0].at("value"));
  const double target_se = std::stod(truth[1].at("value"));
  std::printf("truth: repose %.2f +/- %.2f deg at friction %.2f, G %.3g Pa\n", target, target_se,
              kTrueFriction, kTrueShearModulus);
  // A pile that stands, its angle measured to better than a sixth.
  ASSERT_GT(target, 10.0);
  ASSERT_GT(target_se, 0.0);
  ASSERT_LT(target_se, target / 6);

  // 2. The calibration: both parameters free, the measured angle with its standard error; the
  // sequential method stops at a DEM run within one standard error.
  const std::string calibration =
      fmt::format(R"(name: known_truth_calibration
soil_model: {}
tolerance: {}
max_parallel: 2
{}tests:
  - {{name: repose, options: {{container_diameter: 0.05, bed_height: 0.07}}}}
targets:
  - {{name: repose_deg, unit: deg, test: repose, measured: {}, sd: {}}}
sequential: {{initial_runs: 6, max_runs: 10, batch_size: 2}}
)",
                  soil, target_se / target, Parameters(), target, target_se);
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "calibration.yaml", calibration));
  ASSERT_EQ(
      testing::RunCommand(
          Command("identify", dir / "calibration.yaml", dir / "out", "--samples 20000"), &output),
      0)
      << output;
  std::printf("%s\n", output.c_str());
  if (auto t = ReadFileToString(dir / "out" / "identifiability.csv"); t.ok())
    std::printf("%s\n", t->c_str());
  if (auto t = ReadFileToString(dir / "out" / "sequential_runs.csv"); t.ok())
    std::printf("%s\n", t->c_str());
  const auto verdicts = ReadCsv(dir / "out" / "identifiability.csv");
  ASSERT_EQ(verdicts.size(), 2u);
  const auto& mu = verdicts[0];
  const auto& g = verdicts[1];
  ASSERT_EQ(mu.at("parameter"), "static_friction");
  ASSERT_EQ(g.at("parameter"), "shear_modulus");
  auto num = [](const std::map<std::string, std::string>& r, const std::string& k) {
    return std::stod(r.at(k));
  };

  // Static friction: pinned, and the truth within two reported standard deviations.
  EXPECT_EQ(mu.at("identifiable"), "yes") << output;
  EXPECT_LT(num(mu, "posterior_ratio"), 0.5);
  EXPECT_NEAR(num(mu, "value"), kTrueFriction, 2.0 * num(mu, "sd")) << output;
  EXPECT_LE(num(mu, "accepted_min"), kTrueFriction);
  EXPECT_GE(num(mu, "accepted_max"), kTrueFriction);
  // Shear modulus: not identifiable; the equally good set spans most of its range and holds the
  // truth.
  EXPECT_EQ(g.at("identifiable"), "no") << output;
  EXPECT_GT(num(g, "fraction_of_range"), 0.6);
  EXPECT_LE(num(g, "accepted_min"), kTrueShearModulus);
  EXPECT_GE(num(g, "accepted_max"), kTrueShearModulus);

  // The verdicts rest on physics, not on an artefact of the fit: over the DEM runs the angle rises
  // with friction by many slope standard errors, while its slope against the shear modulus is
  // within the DEM's scatter (less than the target's scale over the whole half range).
  auto json_text = ReadFileToString(dir / "out" / "identifiability.json");
  ASSERT_TRUE(json_text.ok());
  const auto j = nlohmann::json::parse(*json_text);
  ASSERT_EQ(j.at("sensitivity_source"), "regression");
  const double b_mu = j["regression"]["slope"][0][0];
  const double se_mu = j["regression"]["slope_se"][0][0];
  const double b_g = j["regression"]["slope"][0][1];
  const double scale = j["target_scale"][0];
  EXPECT_GT(b_mu, 3.0 * se_mu) << "repose must rise with static friction";
  EXPECT_GT(b_mu, 2.0 * scale);
  EXPECT_LT(std::abs(b_g), scale) << "repose must not see the shear modulus beyond its scatter";
}

}  // namespace
}  // namespace soilbin
