// The effect registry: each effect registers itself in its own file with an order key, the build
// collects them in key order (cmake/GenerateEffectList.cmake), and the order, which is the order
// effects run in within a contact, is pinned here because it is part of the results.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "soilbin/core/file_util.h"
#include "soilbin/dem/effect.h"
#include "test_util.h"

namespace soilbin::dem {
namespace {

using soilbin::testing::RunCommand;
using soilbin::testing::ScratchDir;
using soilbin::testing::SourcePath;

std::vector<std::string> CatalogueNames() {
  std::vector<std::string> names;
  for (const auto& e : EffectCatalogue::Get().effects()) names.push_back(e->info().name);
  return names;
}

TEST(DemEffectRegistryTest, OrderIsThatOfTheKeys) {
  // Keys 10, 20, ... 80 in rolling_constant_torque.cpp ... rate_damping.cpp. Changing this order
  // changes the results of every pair with two or more force effects.
  const std::vector<std::string> expected{
      "rolling_constant_torque", "rolling_epsd",  "eepa",
      "linear_cohesion",         "liquid_bridge", "tool_adhesion",
      "hysteretic_spring",       "rate_damping"};
  EXPECT_EQ(CatalogueNames(), expected);
}

TEST(DemEffectRegistryTest, EveryEffectHasNamedDistinctParametersAndItsStrength) {
  for (const auto& e : EffectCatalogue::Get().effects()) {
    const EffectInfo& info = e->info();
    std::set<std::string> names;
    for (const auto& p : info.parameters) {
      EXPECT_TRUE(names.insert(p.name).second) << info.name << ": " << p.name << " twice";
      EXPECT_FALSE(p.description.empty()) << info.name << "." << p.name;
    }
    EXPECT_LE(info.state_size, kMaxEffectState) << info.name;
    if (!info.strength_parameter.empty()) {
      EXPECT_TRUE(names.count(info.strength_parameter)) << info.name;
    }
    for (const auto& [param, exponent] : info.size_exponents) {
      EXPECT_TRUE(names.count(param)) << info.name << ": size rule for unknown " << param;
    }
  }
}

// The generator refuses two effects with one key and a file without its registration line,
// naming the file; it sorts by the numeric key.
TEST(DemEffectRegistryTest, GeneratorSortsByKeyAndRefusesDuplicatesAndMissingLines) {
  ScratchDir dir;
  auto write = [&](const std::string& name, const std::string& body) {
    std::ofstream(dir / name) << "// an effect\n" << body << "\n";
    return (dir / name).string();
  };
  const std::string a = write("a.cpp", "SOILBIN_REGISTER_EFFECT(Alpha, 100);");
  const std::string b = write("b.cpp", "SOILBIN_REGISTER_EFFECT(Beta, 9);");
  const std::string c = write("c.cpp", "SOILBIN_REGISTER_EFFECT(Gamma, 100);");
  const std::string d = write("d.cpp", "// SOILBIN_REGISTER_EFFECT(Delta, 5); in a comment");
  const std::string script = SourcePath("cmake/GenerateEffectList.cmake").string();
  const std::string out = (dir / "list.inc").string();
  auto run = [&](const std::string& sources, std::string* log) {
    return RunCommand(
        "cmake -DSOURCES='" + sources + "' -DOUTPUT='" + out + "' -P '" + script + "'", log);
  };
  std::string log;
  ASSERT_EQ(run(a + "|" + b, &log), 0) << log;
  auto list = ReadFileToString(out);
  ASSERT_TRUE(list.ok());
  const auto beta = list->find("{9, \"b.cpp\", &MakeRegisteredEffectBeta}");
  const auto alpha = list->find("{100, \"a.cpp\", &MakeRegisteredEffectAlpha}");
  ASSERT_NE(beta, std::string::npos) << *list;
  ASSERT_NE(alpha, std::string::npos) << *list;
  EXPECT_LT(beta, alpha) << "9 sorts before 100";
  EXPECT_NE(run(a + "|" + c, &log), 0);
  // (CMake wraps its messages: look for the parts.)
  EXPECT_NE(log.find("c.cpp:"), std::string::npos) << log;
  EXPECT_NE(log.find("order key 100 is taken"), std::string::npos) << log;
  EXPECT_NE(run(a + "|" + d, &log), 0);
  EXPECT_NE(log.find("d.cpp:"), std::string::npos) << log;
  EXPECT_NE(log.find("expected one line"), std::string::npos) << log;
}

}  // namespace
}  // namespace soilbin::dem
