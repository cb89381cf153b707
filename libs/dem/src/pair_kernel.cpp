// The vectorised pair kernel (pair_kernel.h): contact_law.h's arithmetic, lane by lane, with
// its branches as selects. Every expression below names the line of contact_law.h (or
// effects/rolling_epsd.h) it reproduces; the operand order is the same, so each lane's result is
// the scalar one to the bit.
#include "pair_kernel.h"

#include <cmath>

namespace soilbin::dem::internal {
namespace {

template <bool kEpsd>
[[gnu::always_inline]] inline void Lanes(PairBlock* __restrict b, int begin, int end, double dt) {
  // Every lane is independent; `omp simd` asks for the vector loop whatever the -O2 cost model
  // says (without OpenMP the pragma is ignored and the loop is the scalar law, same bits).
#pragma omp simd
  for (int l = begin; l < end; ++l) {
    const double ri = b->ri[l], rj = b->rj[l], imi = b->imi[l];
    const double vix = b->vix[l], viy = b->viy[l], viz = b->viz[l];
    const double wix = b->wix[l], wiy = b->wiy[l], wiz = b->wiz[l];
    const double dx = b->dx[l], dy = b->dy[l], dz = b->dz[l];
    // ContactInput: dist, m_eff, r_eff; ComputeContactImpl: delta, n.
    const double dist = std::sqrt(b->d2[l]);
    const double cut = ri + rj;
    const double delta = cut - dist;
    const bool act = delta > 0.0;
    const double nx = dx / dist, ny = dy / dist, nz = dz / dist;
    const double m_eff = 1.0 / (imi + b->imj[l]);
    const double r_eff = ri * rj / cut;
    // Lever arms and relative velocity: v_i - v_j - c_i w_i x n - c_j w_j x n.
    const double c_i = ri - 0.5 * delta;
    const double c_j = rj - 0.5 * delta;
    const double wjx = b->wjx[l], wjy = b->wjy[l], wjz = b->wjz[l];
    const double ai_x = wiy * nz - wiz * ny, ai_y = wiz * nx - wix * nz, ai_z = wix * ny - wiy * nx;
    const double aj_x = wjy * nz - wjz * ny, aj_y = wjz * nx - wjx * nz, aj_z = wjx * ny - wjy * nx;
    const double vrx = vix - b->vjx[l] - c_i * ai_x - c_j * aj_x;
    const double vry = viy - b->vjy[l] - c_i * ai_y - c_j * aj_y;
    const double vrz = viz - b->vjz[l] - c_i * ai_z - c_j * aj_z;
    const double vn = vrx * nx + vry * ny + vrz * nz;
    const double vtx = vrx - vn * nx, vty = vry - vn * ny, vtz = vrz - vn * nz;
    // Hertz normal and Mindlin tangential stiffness; the elastic normal force.
    const double sqrt_rd = std::sqrt(r_eff * delta);
    const double sn = 2.0 * b->e_star[l] * sqrt_rd;
    const double fn_elastic = (2.0 / 3.0) * sn * delta;
    const double st = 8.0 * b->g_star[l] * sqrt_rd;
    // Dashpots c sqrt(S m*).
    const double gn = b->damping[l] * std::sqrt(sn * m_eff);
    const double gt = b->damping[l] * std::sqrt(st * m_eff);
    const double fn_damp = -gn * vn;
    const double fn = fn_elastic + fn_damp;
    // The spring rotated into the tangent plane keeping its length: both branches computed and
    // selected. (Each comparison is a statement of its own and the guard of a discarded
    // division is added, not selected: a comparison or division that GCC sees under a condition
    // may trap, so it could not be speculated and the loop would stay scalar. new_len2 >= 0, so
    // the + 0 is exact.)
    const double sx0 = b->sx[l], sy0 = b->sy[l], sz0 = b->sz[l];
    const double fs_len2 = sx0 * sx0 + sy0 * sy0 + sz0 * sz0;
    const double fs_n = sx0 * nx + sy0 * ny + sz0 * nz;
    const double px = sx0 - fs_n * nx, py = sy0 - fs_n * ny, pz = sz0 - fs_n * nz;
    const double new_len2 = px * px + py * py + pz * pz;
    const bool had = fs_len2 > 0.0;
    const bool rescale = new_len2 > 0.0;
    const double len_guard = rescale ? 0.0 : 1.0;
    const double scale = std::sqrt(fs_len2 / (new_len2 + len_guard));
    const double qsx = px * scale, qsy = py * scale, qsz = pz * scale;
    const double rsx = rescale ? qsx : px, rsy = rescale ? qsy : py, rsz = rescale ? qsz : pz;
    double fsx = had ? rsx : sx0;
    double fsy = had ? rsy : sy0;
    double fsz = had ? rsz : sz0;
    // F_s -= S_t dt v_t; F_d = -g_t v_t; F_t = F_s + F_d.
    const double stdt = st * dt;
    fsx = fsx - stdt * vtx;
    fsy = fsy - stdt * vty;
    fsz = fsz - stdt * vtz;
    const double ngt = -gt;
    double ftx = fsx + ngt * vtx, fty = fsy + ngt * vty, ftz = fsz + ngt * vtz;
    // Coulomb: sliding scales the trial force to mu |F_n| and the spring carries it alone.
    const double limit = b->friction[l] * std::fabs(fn);
    const double ft2 = ftx * ftx + fty * fty + ftz * ftz;
    const bool slide = ft2 > limit * limit;  // Then ft2 > 0.
    const double slide_guard = slide ? 0.0 : 1.0;
    const double k_slide = limit / std::sqrt(ft2 + slide_guard);
    const double sfx = ftx * k_slide, sfy = fty * k_slide, sfz = ftz * k_slide;
    ftx = slide ? sfx : ftx;
    fty = slide ? sfy : fty;
    ftz = slide ? sfz : ftz;
    b->sx[l] = slide ? ftx : fsx;
    b->sy[l] = slide ? fty : fsy;
    b->sz[l] = slide ? ftz : fsz;
    // n x F_t; force and torques.
    const double qx = ny * ftz - nz * fty, qy = nz * ftx - nx * ftz, qz = nx * fty - ny * ftx;
    const double nci = -c_i, ncj = -c_j;
    if constexpr (kEpsd) {
      // rolling_epsd::Apply<false>: k_r = f_k mu_r^2 R*^2 F_n / delta; the rolling spring
      // projected into the tangent plane, incremented by -k_r dt w_r and capped at mu_r R* |F_n|.
      const double mu_r = b->mu_r[l];
      const double kn = std::fabs(fn_elastic) / delta;
      const double kr = b->stiffness_factor[l] * mu_r * mu_r * r_eff * r_eff * kn;
      const double ox = wix - wjx, oy = wiy - wjy, oz = wiz - wjz;
      const double o_n = ox * nx + oy * ny + oz * nz;
      const double wrx = ox - o_n * nx, wry = oy - o_n * ny, wrz = oz - o_n * nz;
      double mx = b->mx[l], my = b->my[l], mz = b->mz[l];
      const double m_n = mx * nx + my * ny + mz * nz;
      mx = mx - m_n * nx;
      my = my - m_n * ny;
      mz = mz - m_n * nz;
      const double krdt = kr * dt;
      mx = mx - krdt * wrx;
      my = my - krdt * wry;
      mz = mz - krdt * wrz;
      const double m_max = mu_r * r_eff * std::fabs(fn);
      const double mag2 = mx * mx + my * my + mz * mz;
      const bool cap = mag2 > m_max * m_max;  // Then mag2 > 0.
      const double cap_guard = cap ? 0.0 : 1.0;
      const double k_cap = m_max / std::sqrt(mag2 + cap_guard);
      const double cmx = mx * k_cap, cmy = my * k_cap, cmz = mz * k_cap;
      mx = cap ? cmx : mx;
      my = cap ? cmy : my;
      mz = cap ? cmz : mz;
      b->mx[l] = mx;
      b->my[l] = my;
      b->mz[l] = mz;
      // ContactTerms: torque_i = 0 + M, fn_extra = 0.
      const double tqx = 0.0 + mx, tqy = 0.0 + my, tqz = 0.0 + mz;
      const double fnt = fn + 0.0;
      b->fx[l] = fnt * nx + ftx;
      b->fy[l] = fnt * ny + fty;
      b->fz[l] = fnt * nz + ftz;
      b->tix[l] = nci * qx + tqx;
      b->tiy[l] = nci * qy + tqy;
      b->tiz[l] = nci * qz + tqz;
      b->tjx[l] = ncj * qx - tqx;
      b->tjy[l] = ncj * qy - tqy;
      b->tjz[l] = ncj * qz - tqz;
    } else {
      b->fx[l] = fn * nx + ftx;
      b->fy[l] = fn * ny + fty;
      b->fz[l] = fn * nz + ftz;
      b->tix[l] = nci * qx;
      b->tiy[l] = nci * qy;
      b->tiz[l] = nci * qz;
      b->tjx[l] = ncj * qx;
      b->tjy[l] = ncj * qy;
      b->tjz[l] = ncj * qz;
    }
    b->act[l] = act ? 1 : 0;
  }
}

}  // namespace

// x86-64 with GCC: one clone for AVX2 (4 doubles a lane group) and the SSE2 baseline, chosen
// once by the loader (ifunc). AVX2 alone enables no FMA, and the build contracts nothing
// anyway (ISO C++), so both clones give the same bits.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__linux__)
[[gnu::target_clones("avx2", "default")]]
#endif
void PairKernel(PairBlock* b, int begin, int end, double dt, bool epsd) {
  if (epsd) {
    Lanes<true>(b, begin, end, dt);
  } else {
    Lanes<false>(b, begin, end, dt);
  }
}

}  // namespace soilbin::dem::internal
