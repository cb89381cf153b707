// The LIGGGHTS deck of the virtual soil bin (soil_bin/liggghts_deck.h). Fast: what the export
// refuses, before any file is read, and the rupture read from a run's files. Long
// (liggghts_cross_engine_long_test.cpp): the deck run by LIGGGHTS against the bundled engine on the
// tiny bin.
#include "soilbin/soil_bin/liggghts_deck.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "soilbin/core/file_util.h"
#include "soilbin/soil_bin/bin_analysis.h"
#include "test_util.h"
#include "tiny_bin.h"

namespace soilbin::soil_bin {
namespace {

dem::PairProperties* SoilSoil(BinSettings* s) {
  for (auto& p : s->physics.pairs) {
    if (p.a == s->soil_material && p.b == s->soil_material) return &p.properties;
  }
  return nullptr;
}

std::string Refusal(const BinSettings& s) {
  testing::ScratchDir dir;
  BedSummary bed;
  bed.checkpoint = dir / "no_bed.ckpt";  // Never read: the refusal comes first.
  auto deck = WriteLiggghtsDeck(s, bed, {450, 60}, Variant(), dir / "deck");
  EXPECT_FALSE(deck.ok());
  EXPECT_FALSE(std::filesystem::exists(dir / "deck" / "in.soil_bin"));
  return deck.ok() ? "" : deck.status().message();
}

TEST(LiggghtsDeckTest, AnEffectWithoutALiggghtsEquivalentIsRefusedByName) {
  BinSettings s = TinyBin();
  ASSERT_NE(SoilSoil(&s), nullptr);
  SoilSoil(&s)->effects.push_back({"linear_cohesion", {{"energy_density", 1e5}}});
  const std::string m = Refusal(s);
  EXPECT_NE(m.find("pair soil-soil: the effect 'linear_cohesion' has no LIGGGHTS equivalent"),
            std::string::npos)
      << m;
}

TEST(LiggghtsDeckTest, WhatLiggghtsCannotRunIsRefused) {
  BinSettings low = TinyBin();
  SoilSoil(&low)->restitution = 0.02;
  EXPECT_NE(Refusal(low).find("restitution 0.02 is at or below LIGGGHTS' limit of 0.05"),
            std::string::npos);
  BinSettings exact = TinyBin();
  exact.physics.options.damping = dem::DampingCalibration::kExact;
  EXPECT_NE(Refusal(exact).find("damping: edem"), std::string::npos);
  BinSettings soft = TinyBin();
  for (auto& e : SoilSoil(&soft)->effects) {
    if (e.name == "rolling_epsd") e.given.push_back({"stiffness_factor", 0.5});
  }
  EXPECT_NE(Refusal(soft).find("below the 1 that LIGGGHTS' epsd3 accepts"), std::string::npos);
  // A half bin against the mirror plane, or frozen soil, has no counterpart in the full-box deck.
  BinSettings half = TinyBin();
  half.mirror_plane = true;
  EXPECT_NE(Refusal(half).find("bin.mirror_plane"), std::string::npos) << Refusal(half);
  BinSettings zone = TinyBin();
  zone.active_zone = true;
  EXPECT_NE(Refusal(zone).find("active_zone"), std::string::npos) << Refusal(zone);
}

// The rupture of a LIGGGHTS run, from bed.data and the end dump, without LIGGGHTS: a synthetic
// bed of the tiny bin (a square packing of one particle diameter over the measuring slice) with a
// trench dug along the centre line (those particles moved 0.1 m forward, out of the slice, or lost
// by LIGGGHTS). The analysis finds the trench, and a lost particle counts as a loosened one.
struct SyntheticRun {
  std::string bed, end_moved, end_lost;
  double trench_width = 0.06, trench_bottom = 0.045;  // m
};

SyntheticRun MakeSyntheticRun(const BinSettings& s) {
  SyntheticRun r;
  std::string atoms, moved, lost;
  int id = 0;
  const double d = s.particle_diameter;
  const double x = s.SectionX();
  for (double y = 0.5 * d; y < s.width; y += d) {
    for (double z = 0.5 * d; z < 0.08; z += d) {
      ++id;
      atoms += fmt::format("{} 1 {} 1500 {} {} {}\n", id, d, x, y, z);
      const bool dug = std::abs(y - 0.5 * s.width) < 0.5 * r.trench_width && z > r.trench_bottom;
      const std::string row = fmt::format("{} {} {} {} {}\n", id, 0.5 * d, dug ? x + 0.1 : x, y, z);
      moved += row;
      if (!dug) lost += row;
    }
  }
  r.bed = fmt::format("test bed\n\n{} atoms\n2 atom types\n\nAtoms\n\n{}", id, atoms);
  const std::string head =
      "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS ff ff "
      "ff\n0 1\n0 1\n0 1\nITEM: ATOMS id radius x y z\n";
  r.end_moved = fmt::format(fmt::runtime(head), id) + moved;
  r.end_lost = fmt::format(fmt::runtime(head), id) + lost;
  return r;
}

TEST(LiggghtsDeckTest, TheRuptureOfARunIsReadFromItsBedAndItsEndDump) {
  BinSettings s = TinyBin();
  testing::ScratchDir dir;
  const SyntheticRun run = MakeSyntheticRun(s);
  LiggghtsDeck deck;
  deck.bed = dir / "bed.data";
  deck.particles_end = dir / "particles_end.txt";
  ASSERT_TRUE(WriteFileAtomically(deck.bed, run.bed).ok());
  std::vector<BinRupture> found;
  for (const std::string* end : {&run.end_moved, &run.end_lost}) {
    ASSERT_TRUE(WriteFileAtomically(deck.particles_end, *end).ok());
    auto motion = ReadLiggghtsMotion(deck);
    ASSERT_TRUE(motion.ok()) << motion.status().ToString();
    found.push_back(AnalyzeBinRupture(s, *motion));
    const BinRupture& r = found.back();
    ASSERT_TRUE(r.found) << r.reason;
    EXPECT_GT(r.section_particles, 0);
    // The trench: about 60 mm wide, 35 mm below the surface (to a particle diameter).
    EXPECT_NEAR(r.width_mm, 1e3 * run.trench_width, 1e3 * 2 * s.particle_diameter);
    EXPECT_GT(r.rupture_mm2, 0.5 * 1e6 * run.trench_width * (0.08 - run.trench_bottom));
    EXPECT_LT(r.rupture_mm2, 2.0 * 1e6 * run.trench_width * (0.08 - run.trench_bottom));
  }
  // A particle LIGGGHTS lost is loosened exactly like one that moved out of the slice.
  EXPECT_EQ(found[0].rupture_mm2, found[1].rupture_mm2);
  EXPECT_EQ(found[0].loosened_particles, found[1].loosened_particles);

  // Bad files are errors naming the file and line.
  ASSERT_TRUE(
      WriteFileAtomically(deck.particles_end, "ITEM: ATOMS id radius x y z\n1 0.006 0.1 0.1\n")
          .ok());
  auto bad = ReadLiggghtsMotion(deck);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("particles_end.txt:2"), std::string::npos)
      << bad.status().message();
  ASSERT_TRUE(WriteFileAtomically(deck.particles_end, "ITEM: ATOMS id x y z\n").ok());
  EXPECT_FALSE(ReadLiggghtsMotion(deck).ok());
}

}  // namespace
}  // namespace soilbin::soil_bin
