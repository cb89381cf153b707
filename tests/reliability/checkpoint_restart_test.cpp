// A restart (Simulation::LoadCheckpoint) from a checkpoint whose scenario hash matches but whose
// bytes are damaged: every index the engine would follow is checked on load, so a bit flip gives
// an error that names the file and the block, never a crash or a read outside an array. The
// sanitizer pass runs this too, so a flip that slipped through to an out-of-bounds access fails
// there even where it does not crash the optimised build.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "../dem/dem_test_util.h"
#include "soilbin/core/file_util.h"
#include "soilbin/dem/geometry.h"
#include "test_util.h"

namespace soilbin::dem {
namespace {

constexpr std::uint64_t kHash = 0x5eed;
constexpr double kLx = testing::kBedLx, kLy = testing::kBedLy;

// 60 spheres settling in an open box onto a mesh plate lying just above the box's floor, so the
// checkpoint holds pair contacts, plane contacts and mesh-triangle candidates.
std::unique_ptr<Simulation> Bed() {
  SimulationOptions o;
  o.time_step = 2e-5;
  o.num_threads = 1;
  o.track_energy = true;
  auto sim = std::make_unique<Simulation>(testing::OneMaterial(2177, 5.63e6, 0.32, 0.3, 0.5), o);
  testing::AddOpenBox(sim.get(), kLx, kLy);
  const double z = 2e-4;
  const Eigen::Vector3d a(-0.01, -0.01, z), b(kLx + 0.01, -0.01, z), c(kLx + 0.01, kLy + 0.01, z),
      d(-0.01, kLy + 0.01, z);
  Geometry plate;
  plate.kind = Geometry::Kind::kMesh;
  plate.name = "plate";
  plate.mesh = std::make_shared<TriangleMesh>(
      TriangleMesh::FromTriangles({{{a, b, c}}, {{a, c, d}}}).value());
  EXPECT_TRUE(sim->AddGeometry(plate).ok());
  testing::FillLattice(sim.get(), kLx, kLy, 60, 2.7e-3, 3.3e-3, 7);
  EXPECT_TRUE(sim->Initialize().ok());
  return sim;
}

// Where each block's payload lies in a checkpoint file (magic, version, hash, then blocks of
// name length, name, byte count, bytes: libs/dem/src/checkpoint.cpp).
struct Span {
  std::size_t offset, bytes;
};
std::map<std::string, Span> Blocks(const std::string& data) {
  std::map<std::string, Span> out;
  std::size_t pos = 28;
  while (pos < data.size()) {
    std::uint32_t len;
    std::uint64_t bytes;
    std::memcpy(&len, data.data() + pos, 4);
    const std::string name = data.substr(pos + 4, len);
    std::memcpy(&bytes, data.data() + pos + 4 + len, 8);
    pos += 12 + len;
    out[name] = {pos, bytes};
    pos += bytes;
  }
  return out;
}

template <typename T>
T Get(const std::string& data, const Span& s, std::size_t k) {
  T v;
  std::memcpy(&v, data.data() + s.offset + k * sizeof(T), sizeof(T));
  return v;
}
template <typename T>
void Put(std::string* data, const Span& s, std::size_t k, T v) {
  std::memcpy(data->data() + s.offset + k * sizeof(T), &v, sizeof(T));
}

class CheckpointRestartTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto a = Bed();
    ASSERT_TRUE(a->Step(600).ok());
    path_ = dir_ / "bed.ckpt";
    SOILBIN_ASSERT_OK(a->SaveCheckpoint(path_, kHash));
    data_ = ReadFileToString(path_).value();
    blocks_ = Blocks(data_);
    // The fixture holds what the checks are about.
    ASSERT_GT(blocks_["nl_j"].bytes, 0u);
    ASSERT_GT(blocks_["tri_entry"].bytes, 0u);
    n_ = blocks_["id"].bytes / 8;
    ASSERT_EQ(n_, 60u);
  }

  // Loads `bytes` (written to a file of its own) into a fresh simulation of the same scenario.
  Status Load(const std::string& bytes, Simulation* sim) {
    const auto p = dir_ / "damaged.ckpt";
    EXPECT_TRUE(WriteFileAtomically(p, bytes).ok());
    return sim->LoadCheckpoint(p, kHash);
  }

  soilbin::testing::ScratchDir dir_;
  std::filesystem::path path_;
  std::string data_;
  std::map<std::string, Span> blocks_;
  std::size_t n_ = 0;
};

TEST_F(CheckpointRestartTest, IntactCheckpointRestartsBitIdentically) {
  auto a = Bed();
  ASSERT_TRUE(a->Step(600).ok());
  ASSERT_TRUE(a->Step(200).ok());
  auto b = Bed();
  SOILBIN_ASSERT_OK(Load(data_, b.get()));
  ASSERT_TRUE(b->Step(200).ok());
  const auto sa = testing::State(*a), sb = testing::State(*b);
  ASSERT_EQ(sa.size(), sb.size());
  EXPECT_EQ(std::memcmp(sa.data(), sb.data(), sa.size() * sizeof(double)), 0);
}

// One wrong index in each block the engine indexes by: a clear error naming the file and the
// block, and the simulation is not stepped on it.
TEST_F(CheckpointRestartTest, EachCorruptIndexIsNamed) {
  // A particle with a geometry contact, for the wall blocks.
  const Span wc = blocks_["wall_count"];
  std::size_t touching = n_;
  for (std::size_t i = 0; i < n_ && touching == n_; ++i)
    if (Get<std::uint8_t>(data_, wc, i) > 0) touching = i;
  ASSERT_LT(touching, n_);
  const std::size_t slot_bytes = blocks_["wall"].bytes / (n_ * 8);
  struct Damage {
    const char* block;
    std::function<void(std::string*)> apply;
  };
  const Damage damages[] = {
      {"nl_j", [&](std::string* d) { Put<std::uint32_t>(d, blocks_["nl_j"], 0, 0xfffffff0u); }},
      {"nl_j",  // In range, but the pair is not one of the half list.
       [&](std::string* d) { Put<std::uint32_t>(d, blocks_["nl_j"], 0, 0u); }},
      {"nl_offset",
       [&](std::string* d) { Put<std::uint32_t>(d, blocks_["nl_offset"], 1, 0xfffffff0u); }},
      {"rev_offset",
       [&](std::string* d) {
         const Span s = blocks_["rev_offset"];
         Put<std::uint32_t>(d, s, 1, Get<std::uint32_t>(*d, s, 1) + 1000);
       }},
      {"rev_pos",
       [&](std::string* d) {
         const Span s = blocks_["rev_pos"];
         Put<std::uint32_t>(d, s, 0, Get<std::uint32_t>(*d, s, 0) ^ 0x40000000u);
       }},
      {"tri_offset",
       [&](std::string* d) { Put<std::uint32_t>(d, blocks_["tri_offset"], 1, 0xfffffff0u); }},
      {"tri_entry",  // Geometry 0 is a plane, not a mesh.
       [&](std::string* d) { Put<std::uint64_t>(d, blocks_["tri_entry"], 0, 0u); }},
      {"tri_entry",  // A triangle the plate does not have.
       [&](std::string* d) {
         const Span s = blocks_["tri_entry"];
         Put<std::uint64_t>(d, s, 0, Get<std::uint64_t>(*d, s, 0) | 0x7fffffffu);
       }},
      {"wall_count", [&](std::string* d) { Put<std::uint8_t>(d, wc, touching, 200); }},
      {"wall",
       [&](std::string* d) {
         const std::size_t at = blocks_["wall"].offset + touching * 8 * slot_bytes;
         const std::uint64_t key = std::uint64_t{1000} << 40;
         std::memcpy(d->data() + at, &key, 8);
       }},
      {"material", [&](std::string* d) { Put<int>(d, blocks_["material"], 3, 7); }},
      {"radius", [&](std::string* d) { Put<double>(d, blocks_["radius"], 5, -1e-3); }},
      {"nl_touch", [&](std::string* d) { Put<std::uint8_t>(d, blocks_["nl_touch"], 0, 9); }},
      {"scalars",  // The step count.
       [&](std::string* d) { Put<double>(d, blocks_["scalars"], 2, 1e300); }},
  };
  for (const Damage& damage : damages) {
    std::string bytes = data_;
    damage.apply(&bytes);
    auto sim = Bed();
    const Status s = Load(bytes, sim.get());
    ASSERT_FALSE(s.ok()) << damage.block;
    EXPECT_NE(s.message().find("damaged.ckpt: corrupt checkpoint: block '" +
                               std::string(damage.block) + "'"),
              std::string::npos)
        << s.message();
  }
}

// Single-bit flips over the index blocks (40 bytes spread over each) and over the whole file
// (every 211th byte): the load either refuses the file with an error naming it, or the restored
// state steps like any state (a non-finite or runaway particle is the engine's own error); the
// sanitizer pass turns any read outside an array into a failure. A flip in the reverse lists is
// always refused: they are derived from the neighbour list, so any change is a contradiction.
// (A flip elsewhere can give another valid state, e.g. a pair moved to the neighbouring owner.)
TEST_F(CheckpointRestartTest, SingleBitFlipsNeverCrash) {
  struct Flip {
    std::size_t at;
    bool must_refuse;
  };
  std::vector<Flip> flips;
  for (const char* b :
       {"nl_offset", "nl_j", "rev_offset", "rev_pos", "tri_offset", "tri_entry", "wall_count"}) {
    const Span s = blocks_[b];
    const bool derived = std::string(b).rfind("rev_", 0) == 0;
    const std::size_t step = std::max<std::size_t>(1, s.bytes / 40);
    for (std::size_t k = 0; k < s.bytes; k += step) flips.push_back({s.offset + k, derived});
  }
  for (std::size_t k = 16; k < data_.size(); k += 211) flips.push_back({k, false});
  int refused = 0, stepped = 0, step_error = 0;
  auto sim = Bed();
  const auto p = dir_ / "damaged.ckpt";
  for (std::size_t t = 0; t < flips.size(); ++t) {
    std::string bytes = data_;
    bytes[flips[t].at] = static_cast<char>(bytes[flips[t].at] ^ (1 << (t % 8)));
    std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
    const Status s = sim->LoadCheckpoint(p, kHash);
    if (!s.ok()) {
      ++refused;
      EXPECT_NE(s.message().find("damaged.ckpt"), std::string::npos) << s.message();
      continue;
    }
    EXPECT_FALSE(flips[t].must_refuse) << "a flip at byte " << flips[t].at << " was accepted";
    (sim->Step(5).ok() ? stepped : step_error)++;
  }
  std::printf("bit flips: %zu (refused on load %d, restarted and stepped %d, engine error %d)\n",
              flips.size(), refused, stepped, step_error);
  EXPECT_EQ(refused + stepped + step_error, static_cast<int>(flips.size()));
}

}  // namespace
}  // namespace soilbin::dem
