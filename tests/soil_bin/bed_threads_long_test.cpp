// The bed stage runs on the bin's `threads` (not the model's own count, which for a model file is
// every core), and the bed it prepares is bit-identical on one and two threads, so the thread
// count stays out of the bed cache key (soil_bin.h, PrepareBed; docs/soil-bin.md).
#include <gtest/gtest.h>

#include "soilbin/core/file_util.h"
#include "soilbin/soil_bin/soil_bin.h"
#include "test_util.h"
#include "tiny_bin.h"

namespace soilbin::soil_bin {
namespace {

// The tiny bin cut to a 160 x 120 mm box with a 50 mm bed (about 650 particles of 12 mm),
// compacted by one press so that all three stages (settle, press, rest) run.
BinSettings SmallBed(int threads) {
  BinSettings s = TinyBin();
  s.length = 0.16;
  s.width = 0.12;
  s.bed_height = 0.05;
  s.settle_time = 0.12;
  s.compact = true;
  s.max_presses = 1;
  s.hold_time = 0.02;
  s.relax_time = 0.04;
  s.num_threads = threads;
  return s;
}

TEST(BedThreadsTest, EveryStageUsesTheBinsThreadsAndTheKeyIgnoresThem) {
  for (int threads : {0, 1, 2}) {
    EXPECT_EQ(BedScenario(SmallBed(threads)).options.num_threads, threads);
  }
  EXPECT_EQ(BedHash(SmallBed(1)), BedHash(SmallBed(2)));
}

TEST(BedThreadsTest, TheBedIsBitIdenticalOnOneAndTwoThreads) {
  testing::ScratchDir dir;
  auto one = PrepareBed(SmallBed(1), dir.path() / "one");
  ASSERT_TRUE(one.ok()) << one.status().ToString();
  auto two = PrepareBed(SmallBed(2), dir.path() / "two");
  ASSERT_TRUE(two.ok()) << two.status().ToString();
  EXPECT_FALSE(one->reused);
  EXPECT_FALSE(two->reused);
  EXPECT_EQ(one->presses, 1);
  EXPECT_GT(one->particles, 300u);
  EXPECT_EQ(one->bed_hash, two->bed_hash);
  EXPECT_EQ(one->steps, two->steps);
  EXPECT_EQ(one->bulk_density, two->bulk_density);
  auto a = ReadFileToString(one->checkpoint), b = ReadFileToString(two->checkpoint);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_TRUE(*a == *b) << "the checkpoints differ";
}

}  // namespace
}  // namespace soilbin::soil_bin
