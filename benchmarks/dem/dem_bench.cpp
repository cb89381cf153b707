// Throughput of the DEM core on a small bed of the shared benchmark's material (README of
// ../shared/bench: d uniform in [2.7, 3.3] mm, 2177 kg/m3, G = 5.63 MPa, nu = 0.32, e = 0.1,
// mu = 0.21, dt = 2e-5 s, skin 1 mm) in a 60 x 60 mm open box: 4,000 spheres poured from a
// lattice and settled once (a checkpoint every case starts from), then timed for a fixed number
// of steps. Reported: particle-steps/s (the figure LIGGGHTS is compared on), bytes per
// particle, and neighbour pairs and touching contacts per particle.
//
//   dem_bench                            all cases
//   dem_bench --benchmark_filter=Hertz   one workload
// Cases: Hertz-Mindlin and + EPSD rolling resistance, energy ledger off and on, 1 and 2 threads.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "soilbin/core/check.h"
#include "soilbin/dem/simulation.h"

namespace soilbin::dem {
namespace {

constexpr double kLx = 0.06, kLy = 0.06;
constexpr int kParticles = 4000;
constexpr int kSettleSteps = 4000;

MaterialTable Table(bool epsd) {
  MaterialTable t;
  Material m;
  m.name = "m";
  m.density = 2177;
  m.shear_modulus = 5.63e6;
  m.poisson_ratio = 0.32;
  const int a = t.AddMaterial(m).value();
  PairProperties p;
  p.restitution = 0.1;
  p.friction = 0.21;
  p.rolling_friction = 0.41;
  if (epsd) p.effects.push_back(EffectSetting{"rolling_epsd", {}});
  SOILBIN_CHECK(t.SetPair(a, a, p).ok());
  SOILBIN_CHECK(t.Finalize(DampingCalibration::kEdem).ok());
  return t;
}

std::unique_ptr<Simulation> Build(bool epsd, bool energy, int threads) {
  SimulationOptions o;
  o.time_step = 2e-5;
  o.skin = 1e-3;
  o.num_threads = threads;
  o.min_particles_per_thread = 1;
  o.track_energy = energy;
  o.domain_min = Eigen::Vector3d(-0.01, -0.01, -0.01);
  o.domain_max = Eigen::Vector3d(kLx + 0.01, kLy + 0.01, 0.2);
  auto sim = std::make_unique<Simulation>(Table(epsd), o);
  const std::pair<Eigen::Vector3d, Eigen::Vector3d> walls[] = {{{0, 0, 0}, {0, 0, 1}},
                                                               {{0, 0, 0}, {1, 0, 0}},
                                                               {{kLx, 0, 0}, {-1, 0, 0}},
                                                               {{0, 0, 0}, {0, 1, 0}},
                                                               {{0, kLy, 0}, {0, -1, 0}}};
  for (const auto& [pt, nrm] : walls) {
    Geometry g;
    g.name = "wall";
    g.point = pt;
    g.normal = nrm;
    SOILBIN_CHECK(sim->AddGeometry(g).ok());
  }
  // A loose lattice with deterministic radii, falling at 0.3 m/s.
  const double a = 3.3e-3 * 1.05;
  const int nx = static_cast<int>(kLx / a), ny = static_cast<int>(kLy / a);
  std::uint64_t s = 12345;
  for (int k = 0; k < kParticles; ++k) {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    const double u = static_cast<double>(s >> 11) * 0x1.0p-53;
    const int layer = k / (nx * ny), r = k % (nx * ny);
    ParticleSpec p;
    p.radius = 0.5 * (2.7e-3 + 0.6e-3 * u);
    p.position = Eigen::Vector3d(a * (r % nx + 0.5) + 1e-4 * (u - 0.5), a * (r / nx + 0.5),
                                 a * (layer + 0.5));
    p.velocity = Eigen::Vector3d(0, 0, -0.3);
    SOILBIN_CHECK(sim->AddParticle(p).ok());
  }
  SOILBIN_CHECK(sim->Initialize().ok());
  return sim;
}

// The settled bed, one checkpoint per workload (built on first use).
struct Beds {
  std::map<int, std::filesystem::path> paths;
  ~Beds() {
    for (const auto& [key, path] : paths) std::filesystem::remove(path);
  }
};

const std::filesystem::path& SettledBed(bool epsd, bool energy) {
  static Beds store;
  auto& beds = store.paths;
  const int key = (epsd ? 1 : 0) + (energy ? 2 : 0);
  auto it = beds.find(key);
  if (it != beds.end()) return it->second;
  auto sim = Build(epsd, energy, 0);
  SOILBIN_CHECK(sim->Step(kSettleSteps).ok());
  const auto path =
      std::filesystem::temp_directory_path() /
      ("soilbin-dem-bench-" + std::to_string(::getpid()) + "-" + std::to_string(key) + ".ckpt");
  SOILBIN_CHECK(sim->SaveCheckpoint(path, 1).ok());
  return beds.emplace(key, path).first->second;
}

void BM_Bed(benchmark::State& state, bool epsd, bool energy) {
  const int threads = static_cast<int>(state.range(0));
  const auto& bed = SettledBed(epsd, energy);
  auto sim = Build(epsd, energy, threads);
  SOILBIN_CHECK(sim->LoadCheckpoint(bed, 1).ok());
  constexpr int kSteps = 50;
  for (auto _ : state) {
    const Status st = sim->Step(kSteps);
    if (!st.ok()) {
      state.SkipWithError(st.ToString().c_str());
      break;
    }
  }
  const double n = static_cast<double>(sim->particles().size());
  state.counters["particle_steps/s"] = benchmark::Counter(
      n * kSteps * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["bytes/particle"] = sim->BytesPerParticle();
  state.counters["pairs/particle"] = static_cast<double>(sim->stats().neighbor_pairs) / n;
  state.counters["contacts/particle"] = static_cast<double>(sim->stats().touching_pairs) / n;
  state.counters["threads"] = threads;
}

BENCHMARK_CAPTURE(BM_Bed, Hertz, false, false)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Bed, HertzEnergy, false, true)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Bed, Epsd, true, false)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Bed, EpsdEnergy, true, true)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace soilbin::dem

BENCHMARK_MAIN();
