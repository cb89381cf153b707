// The base contact law (Hertz-Mindlin no-slip with restitution-based damping and the Coulomb
// limit) and the hook that runs a pair's effects. Internal to libs/dem; header-only so that the
// pair and geometry loops inline it.
//
// Equations (EDEM, "Hertz-Mindlin (no slip)"), with delta the overlap, R*, m*, E*, G* effective:
//   S_n = 2 E* sqrt(R* delta),  F_n = 4/3 E* sqrt(R*) delta^3/2 = 2/3 S_n delta,
//   F_n^d = -c sqrt(S_n m*) v_n,
//   S_t = 8 G* sqrt(R* delta),  F_s <- R F_s - S_t v_t dt,  F_t^d = -c sqrt(S_t m*) v_t,
//   F_t = F_s + F_t^d,  |F_t| <= mu |F_n + F_n^d|,
// F_s the incremental tangential spring force (R rotates last step's force into the current
// tangent plane keeping its length); while sliding F_t = mu |F_n| along the trial force and the
// spring carries it alone (F_s = F_t, no dashpot).
// Energy (only with track_energy; docs/dem-engine.md "Energy ledger"): stored normal
// 2/5 F_n delta, stored tangential |F_s|^2 / (2 S_t); over a step the dashpots dissipate
// -1/2 (F_d^old + F_d^new) . v dt and the spring-slider loses -1/2 (R F_s^old + F_s^new) . v_t dt
// minus the change of its stored energy (Coulomb slip plus the Mindlin stiffness change under a
// held force), v the half-step relative velocity at the contact point: the trapezoidal work that
// the velocity-Verlet update gives the particles, so the ledger closes to the integration error
// of the elastic normal force, O(dt^2).
#ifndef SOILBIN_DEM_SRC_CONTACT_LAW_H_
#define SOILBIN_DEM_SRC_CONTACT_LAW_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstring>

#include "effects/rolling_epsd.h"
#include "soilbin/dem/effect.h"
#include "soilbin/dem/material.h"

namespace soilbin::dem::internal {

// Persistent per-contact history of the base law: the tangential spring force (N). The effects'
// state (EffectInfo::state_size doubles per effect) lives in a separate array sized by the table
// (ContactReach::eff_stride, engine_common.h), so pairs without effects carry 24 bytes of history.
struct ContactState {
  double shear[3];
  void Clear() { std::memset(this, 0, sizeof(*this)); }
};

// Kinematic input of one contact. For geometry, r_j = 0 and v_j is the surface velocity there.
struct ContactInput {
  Eigen::Vector3d d;  // x_i - (x_j or closest surface point) (m).
  double dist;        // |d| (m), > 0.
  double r_i, r_j;
  double m_eff, r_eff;
  Eigen::Vector3d v_i, v_j, w_i, w_j;  // Half-step velocities (what the forces see).
  double dt;
};

// Energy-accounting history of one contact (only with track_energy): what the trapezoidal work
// of the next step needs from this one.
struct ContactEnergyState {
  double fn_damp;     // Normal dashpot force (N, along n).
  double ft_damp[3];  // Tangential dashpot force (N).
  double e_tang;      // Energy in the tangential spring (J).
  double f[3];        // Total force on i (N); geometry contacts only (work done by geometry).
  // Per effect of the pair: the normal force (N, along n) and torque on i (N m) it added.
  double effect[kMaxEffectsPerPair][4];
  void Clear() { std::memset(this, 0, sizeof(*this)); }
};

struct ContactEnergyOut {
  double stored_normal = 0, stored_tangential = 0;
  double damping_loss = 0, friction_loss = 0;             // J dissipated during this step.
  double effect_work[kMaxEffectsPerPair] = {0, 0, 0, 0};  // J done on the effect this step.
  double effect_stored[kMaxEffectsPerPair] = {0, 0, 0, 0};
};

struct ContactOut {
  Eigen::Vector3d force_i;   // On i (j gets -force_i).
  Eigen::Vector3d torque_i;  // On i.
  Eigen::Vector3d torque_j;  // On j.
};

// Returns false when the bodies do not interact (the caller clears the history); otherwise fills
// `out`. `effect_state` holds the pair's effect state (PairModel::effects[k].state_offset indexes
// it; unused when pm.num_effects == 0). kEffects = false is the path for pairs without effects
// (pm.num_effects == 0): the same arithmetic with the effect hooks compiled out, so such a pair
// pays nothing for the catalogue.
template <bool kEnergy, bool kEffects>
[[gnu::always_inline]] inline bool ComputeContactImpl(const ContactInput& in, const PairModel& pm,
                                                      ContactState* state, double* effect_state,
                                                      ContactEnergyState* es, ContactOut* out,
                                                      ContactEnergyOut* energy) {
  const int num_effects = kEffects ? pm.num_effects : 0;
  const bool has_normal_law = kEffects && pm.has_normal_law;
  const double delta = in.r_i + in.r_j - in.dist;
  if (delta <= 0.0 && num_effects == 0) return false;
  const Eigen::Vector3d n = in.d / in.dist;
  ContactFrame frame;
  bool any_range = false;
  if (num_effects > 0) {
    frame.n = n;
    frame.overlap = delta;
    frame.r_i = in.r_i;
    frame.r_j = in.r_j;
    frame.r_eff = in.r_eff;
    frame.m_eff = in.m_eff;
    frame.e_star = pm.e_star;
    frame.g_star = pm.g_star;
    frame.dt = in.dt;
    if (delta <= 0.0) {
      for (int k = 0; k < num_effects; ++k) {
        const EffectBinding& b = pm.effects[k];
        if (delta > -b.effect->InteractionRange(b.params.data(), frame)) any_range = true;
      }
      if (!any_range) return false;
    }
  }
  const bool touching = delta > 0.0;
  // Lever arms from each centre to the contact point, and the relative velocity there.
  const double c_i = in.r_i - (in.r_j > 0 ? 0.5 : 1.0) * (touching ? delta : 0.0);
  const double c_j = in.r_j > 0 ? in.r_j - 0.5 * (touching ? delta : 0.0) : 0.0;
  const Eigen::Vector3d v_rel = in.v_i - in.v_j - c_i * in.w_i.cross(n) - c_j * in.w_j.cross(n);
  const double vn = v_rel.dot(n);
  const Eigen::Vector3d vt = v_rel - vn * n;

  ContactTerms terms;
  terms.torque_i.setZero();
  if (touching) {
    const double sqrt_rd = std::sqrt(in.r_eff * delta);
    terms.sn = 2.0 * pm.e_star * sqrt_rd;
    terms.fn_elastic = (2.0 / 3.0) * terms.sn * delta;
    terms.st = 8.0 * pm.g_star * sqrt_rd;
    terms.stored_normal = 0.4 * terms.fn_elastic * delta;
  }
  EffectEnergy eff_energy[kMaxEffectsPerPair];
  if (num_effects > 0) {
    // The ledger books work from forces (trapezoidal), so effects see the half-step velocity the
    // base law's forces see, whether or not the energy is tracked.
    frame.vn = vn;
    frame.omega_rel = in.w_i - in.w_j;
    if (has_normal_law && touching) {
      const EffectBinding& b = pm.effects[0];  // Normal laws are bound first.
      b.effect->Apply(frame, b.params.data(), effect_state + b.state_offset, &terms,
                      &eff_energy[0]);
    }
    if constexpr (kEnergy) {
      if (has_normal_law) {
        // The normal law's work: trapezoidal, like every force (see the top of this file).
        const double f_new = touching ? terms.fn_elastic : 0.0;
        energy->effect_work[0] = -0.5 * in.dt * (es->effect[0][0] + f_new) * vn;
        es->effect[0][0] = f_new;
      }
    }
  }
  Eigen::Vector3d ft = Eigen::Vector3d::Zero();
  double fn = 0.0;
  if (touching) {
    // Dashpots c sqrt(S m*). (Sharing sqrt(sqrt(R* delta) m*) between the two, with c sqrt(2 E*)
    // and c sqrt(8 G*) precomputed per pair, saves a root but changes results in the last bits;
    // kept bit-identical to the reference arithmetic, see docs/dem-speed.md, round of 2026-12-14.)
    const double gn = pm.damping * std::sqrt(terms.sn * in.m_eff);
    const double gt = pm.damping * std::sqrt(terms.st * in.m_eff);
    const double fn_damp = -gn * vn;
    fn = terms.fn_elastic + fn_damp;
    // Incremental tangential spring: last step's spring force, rotated into the current tangent
    // plane keeping its length, plus the current stiffness times this step's tangential
    // displacement: F_s <- R F_s - S_t v_t dt.
    Eigen::Vector3d fs(state->shear[0], state->shear[1], state->shear[2]);
    const double fs_len2 = fs.squaredNorm();
    if (fs_len2 > 0.0) {
      fs -= fs.dot(n) * n;
      const double new_len2 = fs.squaredNorm();
      if (new_len2 > 0.0) fs *= std::sqrt(fs_len2 / new_len2);
    }
    const Eigen::Vector3d fs_before = fs;
    fs -= (terms.st * in.dt) * vt;
    Eigen::Vector3d fd = -gt * vt;
    ft = fs + fd;
    const double limit = pm.friction * std::fabs(fn);
    const double ft2 = ft.squaredNorm();
    if (ft2 > limit * limit) {
      // Sliding: the friction force mu |F_n| along the trial force, carried by the spring alone.
      ft *= limit / std::sqrt(ft2);
      fs = ft;
      fd.setZero();
    }
    state->shear[0] = fs.x();
    state->shear[1] = fs.y();
    state->shear[2] = fs.z();
    if constexpr (kEnergy) {
      // Work over the step with the trapezoidal rule on the half-step velocity, the work the
      // velocity-Verlet update gives the particles (simulation.h). Dashpots: dissipated.
      // Spring and slider: what goes in minus what the spring stores is lost to friction (the
      // Coulomb slip, and the change of the Mindlin stiffness under a held force).
      const double e_tang = terms.st > 0.0 ? 0.5 * fs.squaredNorm() / terms.st : 0.0;
      const Eigen::Vector3d fd_prev(es->ft_damp[0], es->ft_damp[1], es->ft_damp[2]);
      energy->stored_normal = terms.stored_normal;
      energy->stored_tangential = e_tang;
      energy->damping_loss = -0.5 * in.dt * ((es->fn_damp + fn_damp) * vn + (fd_prev + fd).dot(vt));
      energy->friction_loss = -0.5 * in.dt * (fs_before + fs).dot(vt) - (e_tang - es->e_tang);
      es->fn_damp = fn_damp;
      es->ft_damp[0] = fd.x();
      es->ft_damp[1] = fd.y();
      es->ft_damp[2] = fd.z();
      es->e_tang = e_tang;
    }
  } else {
    state->shear[0] = state->shear[1] = state->shear[2] = 0.0;
    if constexpr (kEnergy) {
      // Not touching but within an effect's range: a contact that just separated releases what
      // its spring held; the dashpots' last forces act over the first half of the step.
      const Eigen::Vector3d fd_prev(es->ft_damp[0], es->ft_damp[1], es->ft_damp[2]);
      energy->damping_loss = -0.5 * in.dt * (es->fn_damp * vn + fd_prev.dot(vt));
      energy->friction_loss = es->e_tang;
      es->fn_damp = 0.0;
      es->ft_damp[0] = es->ft_damp[1] = es->ft_damp[2] = 0.0;
      es->e_tang = 0.0;
    }
  }
  if (num_effects > 0) {
    for (int k = has_normal_law ? 1 : 0; k < num_effects; ++k) {
      const EffectBinding& b = pm.effects[k];
      terms.coulomb_normal = std::fabs(fn);
      const double fn_before = terms.fn_extra;
      const Eigen::Vector3d t_before = terms.torque_i;
      if (b.kernel == EffectKernel::kRollingEpsd) {
        rolling_epsd::Apply<kEnergy>(frame, b.params.data(), effect_state + b.state_offset, &terms,
                                     &eff_energy[k]);
      } else {
        b.effect->Apply(frame, b.params.data(), effect_state + b.state_offset, &terms,
                        &eff_energy[k]);
      }
      if constexpr (kEnergy) {
        // The work done on the effect by the particles, from the force and torque it added:
        // trapezoidal over the step, with the half-step normal and angular relative velocity.
        const double df = terms.fn_extra - fn_before;
        const Eigen::Vector3d dm = terms.torque_i - t_before;
        double* h = es->effect[k];
        energy->effect_work[k] =
            -0.5 * in.dt *
            ((h[0] + df) * vn +
             Eigen::Vector3d(h[1] + dm.x(), h[2] + dm.y(), h[3] + dm.z()).dot(frame.omega_rel));
        h[0] = df;
        h[1] = dm.x();
        h[2] = dm.y();
        h[3] = dm.z();
      }
    }
    if constexpr (kEnergy) {
      for (int k = 0; k < num_effects; ++k) energy->effect_stored[k] = eff_energy[k].stored;
      if (has_normal_law) energy->stored_normal = 0.0;  // Reported by the effect instead.
    }
  }
  const Eigen::Vector3d nxft = n.cross(ft);
  if constexpr (kEffects) {
    out->force_i = (fn + terms.fn_extra) * n + ft;
    out->torque_i = -c_i * nxft + terms.torque_i;
    out->torque_j = -c_j * nxft - terms.torque_i;
  } else {
    out->force_i = fn * n + ft;
    out->torque_i = -c_i * nxft;
    out->torque_j = -c_j * nxft;
  }
  return true;
}

template <bool kEnergy>
[[gnu::always_inline]] inline bool ComputeContact(const ContactInput& in, const PairModel& pm,
                                                  ContactState* state, double* effect_state,
                                                  ContactEnergyState* es, ContactOut* out,
                                                  ContactEnergyOut* energy) {
  if (pm.num_effects == 0) {
    return ComputeContactImpl<kEnergy, false>(in, pm, state, effect_state, es, out, energy);
  }
  return ComputeContactImpl<kEnergy, true>(in, pm, state, effect_state, es, out, energy);
}

}  // namespace soilbin::dem::internal

#endif  // SOILBIN_DEM_SRC_CONTACT_LAW_H_
