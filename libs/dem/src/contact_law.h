// The base contact law (Hertz-Mindlin no-slip with restitution-based damping and the Coulomb
// limit) and the hook that runs a pair's effects. Internal to libs/dem; header-only so that the
// pair and geometry loops inline it.
//
// Equations (EDEM, "Hertz-Mindlin (no slip)"), with delta the overlap, R*, m*, E*, G* effective:
//   S_n = 2 E* sqrt(R* delta),  F_n = 4/3 E* sqrt(R*) delta^3/2 = 2/3 S_n delta,
//   F_n^d = -c sqrt(S_n m*) v_n,
//   S_t = 8 G* sqrt(R* delta),  F_t = -S_t xi - c sqrt(S_t m*) v_t,  |F_t| <= mu |F_n + F_n^d|,
// xi the tangential displacement accumulated while in contact (rotated into the tangent plane
// each step, keeping its length); while sliding F_t = mu |F_n| along the trial force and the
// spring is reset to carry it alone (xi = -F_t / S_t).
// Energy: stored normal 2/5 F_n delta, stored tangential 1/2 S_t |xi|^2, damping power
// c sqrt(S_n m*) v_n^2 (+ c sqrt(S_t m*) |v_t|^2 while sticking); while sliding, the friction
// loss is the tangential work -F_t.v_t dt minus the change of the spring's energy. (The Mindlin
// spring's stiffness changes with the overlap, so 1/2 S_t |xi|^2 is not an exact potential; the
// balance closes to about 1 % in a settling bed.)
#ifndef SOILBIN_DEM_SRC_CONTACT_LAW_H_
#define SOILBIN_DEM_SRC_CONTACT_LAW_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstring>

#include "soilbin/dem/effect.h"
#include "soilbin/dem/material.h"

namespace soilbin::dem::internal {

// Persistent per-contact history.
struct ContactState {
  double shear[3];
  double effect[kMaxEffectState];
  void Clear() { std::memset(this, 0, sizeof(*this)); }
};

// Kinematic input of one contact. For geometry, r_j = 0 and v_j is the surface velocity there.
struct ContactInput {
  Eigen::Vector3d d;  // x_i - (x_j or closest surface point) (m).
  double dist;        // |d| (m), > 0.
  double r_i, r_j;
  double m_eff, r_eff;
  Eigen::Vector3d v_i, v_j, w_i, w_j;  // Half-step velocities (what the forces see).
  // Energy accounting only: the velocity change from the half step to the full step, predicted
  // from the previous accelerations, so that power is F . v(t) (second order) rather than
  // F . v(t - dt/2), which over-counts damping by O(dt F / m v).
  Eigen::Vector3d dv_i, dv_j, dw_i, dw_j;
  double dt;
};

struct ContactEnergyOut {
  double stored_normal = 0, stored_tangential = 0;
  double damping_power = 0, friction_loss = 0;
  double effect_power[kMaxEffectsPerPair] = {0, 0, 0, 0};
  double effect_stored[kMaxEffectsPerPair] = {0, 0, 0, 0};
};

struct ContactOut {
  Eigen::Vector3d force_i;   // On i (j gets -force_i).
  Eigen::Vector3d torque_i;  // On i.
  Eigen::Vector3d torque_j;  // On j.
};

// Returns false (and clears `state`) when the bodies do not interact; otherwise fills `out`.
template <bool kEnergy>
inline bool ComputeContact(const ContactInput& in, const PairModel& pm, ContactState* state,
                           ContactOut* out, ContactEnergyOut* energy) {
  const double delta = in.r_i + in.r_j - in.dist;
  if (delta <= 0.0 && pm.num_effects == 0) return false;
  const Eigen::Vector3d n = in.d / in.dist;
  ContactFrame frame;
  bool any_range = false;
  if (pm.num_effects > 0) {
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
      for (int k = 0; k < pm.num_effects; ++k) {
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
  double vn_full = vn;
  Eigen::Vector3d vt_full = vt;
  if constexpr (kEnergy) {
    const Eigen::Vector3d v_full =
        v_rel + in.dv_i - in.dv_j - c_i * in.dw_i.cross(n) - c_j * in.dw_j.cross(n);
    vn_full = v_full.dot(n);
    vt_full = v_full - vn_full * n;
  }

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
  if (pm.num_effects > 0) {
    frame.vn = vn_full;
    frame.vn_step = vn;
    frame.omega_rel = in.w_i - in.w_j;
    if (pm.has_normal_law && touching) {
      const EffectBinding& b = pm.effects[0];  // Normal laws are bound first.
      b.effect->Apply(frame, b.params.data(), state->effect + b.state_offset, &terms,
                      &eff_energy[0]);
    }
  }
  Eigen::Vector3d ft = Eigen::Vector3d::Zero();
  double fn = 0.0;
  if (touching) {
    const double gn = pm.damping * std::sqrt(terms.sn * in.m_eff);
    const double gt = pm.damping * std::sqrt(terms.st * in.m_eff);
    const double fn_damp = -gn * vn;
    fn = terms.fn_elastic + fn_damp;
    // Tangential spring: rotate into the current tangent plane keeping its length, then add.
    Eigen::Vector3d xi(state->shear[0], state->shear[1], state->shear[2]);
    const double xi_len2 = xi.squaredNorm();
    if (xi_len2 > 0.0) {
      xi -= xi.dot(n) * n;
      const double new_len2 = xi.squaredNorm();
      if (new_len2 > 0.0) xi *= std::sqrt(xi_len2 / new_len2);
    }
    const double stored_before = 0.5 * terms.st * xi.squaredNorm();
    xi += vt * in.dt;
    ft = -terms.st * xi - gt * vt;
    const double limit = pm.friction * std::fabs(fn);
    const double ft2 = ft.squaredNorm();
    bool sliding = false;
    if (ft2 > limit * limit) {
      sliding = true;
      ft *= limit / std::sqrt(ft2);
      // While sliding the spring carries the whole friction force (no dashpot).
      xi = terms.st > 0 ? Eigen::Vector3d(-ft / terms.st) : Eigen::Vector3d::Zero();
    }
    state->shear[0] = xi.x();
    state->shear[1] = xi.y();
    state->shear[2] = xi.z();
    if constexpr (kEnergy) {
      energy->stored_normal = terms.stored_normal;
      energy->stored_tangential = 0.5 * terms.st * xi.squaredNorm();
      // While sticking the dashpots dissipate; while sliding, all tangential work not stored in
      // the spring is lost to friction.
      energy->damping_power = gn * vn * vn_full + (sliding ? 0.0 : gt * vt.dot(vt_full));
      energy->friction_loss =
          sliding ? -ft.dot(vt_full) * in.dt - (energy->stored_tangential - stored_before) : 0.0;
    }
  } else {
    state->shear[0] = state->shear[1] = state->shear[2] = 0.0;
  }
  if (pm.num_effects > 0) {
    for (int k = pm.has_normal_law ? 1 : 0; k < pm.num_effects; ++k) {
      const EffectBinding& b = pm.effects[k];
      terms.coulomb_normal = std::fabs(fn);
      b.effect->Apply(frame, b.params.data(), state->effect + b.state_offset, &terms,
                      &eff_energy[k]);
    }
    if constexpr (kEnergy) {
      for (int k = 0; k < pm.num_effects; ++k) {
        energy->effect_power[k] = eff_energy[k].power_in;
        energy->effect_stored[k] = eff_energy[k].stored;
      }
      if (pm.has_normal_law) energy->stored_normal = 0.0;  // Reported by the effect instead.
    }
  }
  out->force_i = (fn + terms.fn_extra) * n + ft;
  const Eigen::Vector3d nxft = n.cross(ft);
  out->torque_i = -c_i * nxft + terms.torque_i;
  out->torque_j = -c_j * nxft - terms.torque_i;
  return true;
}

}  // namespace soilbin::dem::internal

#endif  // SOILBIN_DEM_SRC_CONTACT_LAW_H_
