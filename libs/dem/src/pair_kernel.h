// The vectorised pair kernel (docs/dem-engine.md "Pair kernel"): the base contact law (Hertz-
// Mindlin no-slip, EDEM damping, incremental tangential spring, Coulomb cap), optionally with
// EPSD rolling resistance, over a block of touching pairs of one owner in structure-of-arrays
// form, the branches of contact_law.h turned into selects so that the compiler emits packed
// SIMD for the loop.
//
// Contract:
// - Bit-identical to ComputeContact<false> (contact_law.h) with rolling_epsd::Apply<false> for
//   every lane: the same IEEE operations in the same order on every pair (no FMA: the build is
//   ISO C++, so -ffp-contract=off; sqrt and division are correctly rounded in packed form too);
//   where contact_law.h branches, both sides are computed and the result selected, and a
//   guarded operand keeps the discarded side finite.
// - Only the energy-free path (track_energy off) of pairs without effects (kEpsd = false) or
//   with rolling_epsd as their one effect (kEpsd = true); every other pair keeps the scalar
//   contact law.
// - The caller gathers each lane's inputs (the separation from the distance test, j's radius,
//   velocities and inverse mass, the pair's model, its spring and EPSD state) and scatters the
//   outputs in list order, so the sums on i and j keep their order (pair_forces.cpp).
// - Lanes with act = 0 (overlap <= 0 after the root, a rounding case of the distance test) do
//   not interact: the caller releases them as the scalar path does; their other outputs are
//   unspecified.
#ifndef SOILBIN_DEM_SRC_PAIR_KERNEL_H_
#define SOILBIN_DEM_SRC_PAIR_KERNEL_H_

#include <cstdint>

namespace soilbin::dem::internal {

// One block of at most kLanes pairs (of one or several owners); every array indexed by lane.
struct alignas(64) PairBlock {
  static constexpr int kLanes = 64;
  // In: separation x_i - x_j and its square (as the distance test computed it), the radii,
  // inverse masses and half-step velocities of i and j.
  alignas(64) double dx[kLanes], dy[kLanes], dz[kLanes], d2[kLanes];
  alignas(64) double ri[kLanes], rj[kLanes], imi[kLanes], imj[kLanes];
  alignas(64) double vix[kLanes], viy[kLanes], viz[kLanes];
  alignas(64) double wix[kLanes], wiy[kLanes], wiz[kLanes];
  alignas(64) double vjx[kLanes], vjy[kLanes], vjz[kLanes];
  alignas(64) double wjx[kLanes], wjy[kLanes], wjz[kLanes];
  // In: the pair's model (PairModel: E*, G*, damping c, mu; EPSD mu_r and stiffness factor).
  alignas(64) double e_star[kLanes], g_star[kLanes], damping[kLanes], friction[kLanes];
  alignas(64) double mu_r[kLanes], stiffness_factor[kLanes];
  // In and out: the tangential spring (ContactState::shear) and the EPSD rolling spring.
  alignas(64) double sx[kLanes], sy[kLanes], sz[kLanes];
  alignas(64) double mx[kLanes], my[kLanes], mz[kLanes];
  // Out: force on i, torques on i and j, and whether the pair interacts (1) or not (0).
  alignas(64) double fx[kLanes], fy[kLanes], fz[kLanes];
  alignas(64) double tix[kLanes], tiy[kLanes], tiz[kLanes];
  alignas(64) double tjx[kLanes], tjy[kLanes], tjz[kLanes];
  alignas(64) std::int64_t act[kLanes];
};

// Lanes [begin, end) of `b`, time step dt (see the contract). Dispatched at run time to the widest
// vector unit the processor has (x86-64: AVX2 or the baseline SSE2; same results on both).
void PairKernel(PairBlock* b, int begin, int end, double dt, bool epsd);

}  // namespace soilbin::dem::internal

#endif  // SOILBIN_DEM_SRC_PAIR_KERNEL_H_
