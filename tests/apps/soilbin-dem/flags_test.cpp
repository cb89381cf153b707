// soilbin-dem's flags: bad input to sweep and bin is refused before any bed is prepared, and a
// flag of another subcommand is a usage error naming the subcommands it belongs to.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "soilbin/core/check.h"
#include "soilbin/core/file_util.h"
#include "test_util.h"

namespace soilbin::soil_bin {
namespace {

namespace fs = std::filesystem;

bool Has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

fs::path Write(const testing::ScratchDir& dir, const std::string& name, const std::string& text) {
  const fs::path p = dir / name;
  SOILBIN_CHECK(WriteFileAtomically(p, text).ok());
  return p;
}

// The CLI refuses bad input before it prepares a bed (no DEM time, no output folder).
TEST(SweepFlagsCliTest, BadInputIsRefusedBeforeAnyDemWork) {
  testing::ScratchDir dir;
  const std::string bin = testing::TestDataPath("soil_bin/bin_tiny.yaml").string();
  const std::string tool = testing::BinaryPath("soilbin-dem").string();
  const auto good = Write(dir, "c.csv", "speed_mm_s,depth_mm\n450,25\n");
  const auto bad_csv = Write(dir, "bad.csv", "speed_mm_s,depth_mm\n450,25\nfast,40\n");
  const auto ovr = Write(dir, "o.json",
                         "{\"format\": \"soilbin-effect-override/1\", \"effects\": [{\"effect\": "
                         "\"tool_adhesion\", \"pair\": \"particle-tool\", \"parameter\": "
                         "\"adhesion_stress\", \"value\": 1e9}]}");
  const auto two = Write(dir, "two.yaml",
                         "bin: " + bin +
                             "\nconditions: [{speed_mm_s: 450, depth_mm: 25}]\n"
                             "variants: [{name: baseline}, {name: other}]\n");
  const std::string out = " --output-dir " + (dir / "out").string() + " -q";
  struct Case {
    std::string args;
    int exit;
    std::string message;
  };
  const std::vector<Case> cases = {
      {bin, 2, "give --conditions FILE"},
      {bin + " --conditions " + bad_csv.string(), 1, bad_csv.string() + ":3:1 'speed_mm_s'"},
      {bin + " --conditions " + good.string() + " --effect-override " + ovr.string(), 1,
       ovr.string() + ": effects[0].value: tool_adhesion.adhesion_stress = 1e+09 Pa"},
      {bin + " --conditions " + good.string() + " --seed 3x", 2,
       "--seed: expected a non-negative integer, found '3x'"},
      {two.string() + " --table " + (dir / "t.csv").string(), 2, "has 2 variants"},
      {good.string(), 1, "expected a sweep file (bin: PATH"},
  };
  for (const auto& c : cases) {
    std::string output;
    EXPECT_EQ(testing::RunCommand(tool + " sweep " + c.args + out, &output), c.exit) << c.args;
    EXPECT_TRUE(Has(output, c.message)) << c.args << "\n" << output;
  }
  EXPECT_FALSE(fs::exists(dir / "out"));
  // `bin` takes the same model flags and checks them first too.
  std::string output;
  EXPECT_EQ(
      testing::RunCommand(
          tool + " bin " + bin + " --speed 450 --depth 25 --effect-override " + ovr.string() + out,
          &output),
      1);
  EXPECT_TRUE(Has(output, ovr.string() + ": effects[0].value")) << output;
  EXPECT_EQ(
      testing::RunCommand(tool + " bin " + bin + " --speed 450 --depth 25 --seed x" + out, &output),
      2);
  EXPECT_TRUE(Has(output, "--seed: expected")) << output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  // A flag of another subcommand is a usage error naming the subcommand it belongs to.
  const std::vector<Case> foreign = {
      {"bin " + bin + " --speed 450 --depth 25 --conditions " + good.string(), 2,
       "--conditions is not a flag of `soilbin-dem bin` (it belongs to: sweep)"},
      {"sweep " + bin + " --conditions " + good.string() + " --rake-deg 30", 2,
       "--rake-deg is not a flag of `soilbin-dem sweep` (it belongs to: shank)"},
      {"export liggghts " + bin + " --speed 450 --depth 25 --table t.csv", 2,
       "--table is not a flag of `soilbin-dem export liggghts`"},
      {"validate " + bin + " --speed 450", 2, "--speed is not a flag of `soilbin-dem validate`"},
  };
  for (const auto& c : foreign) {
    EXPECT_EQ(testing::RunCommand(tool + " " + c.args + " -q", &output), c.exit) << c.args;
    EXPECT_TRUE(Has(output, c.message)) << c.args << "\n" << output;
  }
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace soilbin::soil_bin
