#pragma once

#include <array>
#include <cmath>

#include "solver/models/tiltwing_parameters.h"
#include "solver/ocp/autodiff.h"

namespace vertiplan::models {

// Small 3-vector on any scalar (double, Ad1, Ad2): Eigen's fixed-size vectors
// of AutoDiffScalar copy derivative vectors through expression templates in
// ways that are easy to get wrong; plain members are explicit.
template <class S>
struct Vec3 {
  S x, y, z;
};

template <class S>
Vec3<S> operator+(const Vec3<S>& a, const Vec3<S>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class S>
Vec3<S> operator-(const Vec3<S>& a, const Vec3<S>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class S, class K>
Vec3<S> operator*(const K& k, const Vec3<S>& a) {
  const S kk(k);
  return {kk * a.x, kk * a.y, kk * a.z};
}
template <class S>
S Dot(const Vec3<S>& a, const Vec3<S>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class S>
Vec3<S> Cross(const Vec3<S>& a, const Vec3<S>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class S>
Vec3<S> Constant(const std::array<double, 3>& v) {
  return {S(v[0]), S(v[1]), S(v[2])};
}

// Actuator order: the paper's u = [w12, w34, w56, w78, dw, da, de].
inline constexpr int kOmega12 = 0;
inline constexpr int kOmega34 = 1;
inline constexpr int kOmega56 = 2;
inline constexpr int kOmega78 = 3;
inline constexpr int kTilt = 4;
inline constexpr int kAileron = 5;
inline constexpr int kElevator = 6;
inline constexpr int kNumActuators = 7;

// Aerodynamic and propulsive loads (gravity excluded) about the cg, body
// axes, and the propulsion figures the constraints need.
template <class S>
struct TiltwingLoads {
  Vec3<S> force, moment;
  std::array<S, 8> thrust;        // N
  std::array<S, 8> motor_torque;  // Q + I_P wdot, Nm
  std::array<S, 8> motor_power;   // Q_m w, W
  std::array<S, 8> blown_alpha;   // effective angle of attack, rad
  S electric_power;               // W
};

namespace tiltwing_detail {

using std::atan2;
using std::cos;
using std::exp;
using std::sin;
using std::sqrt;

// Beard & McLain sigmoid blend between attached flow and flat plate: C-inf.
template <class S>
void Polar(const TiltwingParameters& p, const S& a, S* cl, S* cd, S* cm) {
  const S e1 = exp(-p.blend_steepness * (a - p.blend_alpha_rad));
  const S e2 = exp(p.blend_steepness * (a + p.blend_alpha_rad));
  const S sigma = (1.0 + e1 + e2) / ((1.0 + e1) * (1.0 + e2));
  const double ar = p.wing_span_m * p.wing_span_m / p.wing_area_m2();
  const S cl_att = p.cl0 + p.cl_alpha * a;
  const S cd_att = p.cd0_wing + cl_att * cl_att / (M_PI * p.oswald * ar);
  const S sa = sin(a), ca = cos(a);
  const S cl_ps = p.cd_max * sa * ca;
  const S cd_ps = p.cd0_wing + p.cd_max * sa * sa;
  const S cm_ps = -0.25 * p.cd_max * sa * sqrt(sa * sa + 0.01);
  *cl = (1.0 - sigma) * cl_att + sigma * cl_ps;
  *cd = (1.0 - sigma) * cd_att + sigma * cd_ps;
  *cm = sigma * cm_ps;
}

// Soft max(v, 0) of width w: C-inf, error w/2 at v = 0.
template <class S>
S SoftPlus(const S& v, double w) {
  return 0.5 * (v + sqrt(v * v + w * w));
}

}  // namespace tiltwing_detail

// Loads for body air velocity V, body rates Om, actuator positions act[7]
// and actuator rates rate[7] (the rates enter the spin-up and gyroscopic
// terms and the motor torque). Smooth in every argument.
template <class S>
void ComputeTiltwingLoads(const TiltwingParameters& p, const Vec3<S>& V,
                          const Vec3<S>& Om, const S* act, const S* rate,
                          TiltwingLoads<S>* out) {
  using namespace tiltwing_detail;
  const double rho = p.air_density_kgpm3;
  const double dp = p.prop_diameter_m;
  const double rp = 0.5 * dp;
  const double area = p.disk_area_m2();
  const double eps = p.speed_epsilon_mps;
  const double ea = p.angle_epsilon_mps;
  const double kt_n = rho * dp * dp * dp * dp * p.ct0 / (4.0 * M_PI * M_PI);
  const double kt_v = rho * dp * dp * p.ct0 / (p.j0 * p.j0);
  const double kp0 = p.solidity * p.blade_cd0 / 8.0 * rho * area;

  const S sw = sin(act[kTilt]), cw = cos(act[kTilt]);
  const Vec3<S> t{cw, S(0.0), -sw};    // thrust / chord axis
  const Vec3<S> n{sw, S(0.0), cw};     // wing normal
  const Vec3<S> dt{-sw, S(0.0), -cw};  // dt / d(tilt)
  const Vec3<S> pivot[2] = {Constant<S>(p.front_pivot_m),
                            Constant<S>(p.rear_pivot_m)};

  Vec3<S> force{S(0.0), S(0.0), S(0.0)};
  Vec3<S> moment{S(0.0), S(0.0), S(0.0)};
  S p_el = S(0.0);
  std::array<S, 8> vi;
  for (int i = 0; i < 8; ++i) {
    const int group = i / 2;
    const int wing = i / 4;
    const S& om = act[group];
    const S& omdot = rate[group];
    const double s = p.spin[group];
    const Vec3<S> r = pivot[wing] +
                      Vec3<S>{S(0.0), S(p.hub_y_m[i % 4]), S(0.0)} +
                      p.hub_offset_m * t;
    const Vec3<S> vloc = V + Cross(Om, r);
    const S vn = Dot(vloc, t);
    const Vec3<S> vp = vloc - vn * t;
    const S thrust = kt_n * om * om - kt_v * vn * vn;
    const S th = SoftPlus(S(thrust / (rho * area)), p.thrust_loading_epsilon);
    vi[i] = -0.5 * vn + sqrt(0.25 * vn * vn + 0.5 * th);
    const S omr = om * rp;
    const S p0 = kp0 * omr * (omr * omr + vn * vn + 4.65 * Dot(vp, vp));
    const S power = thrust * (vn + p.kappa * vi[i]) + p0;
    const S g = 0.5 * vn + 0.5 * sqrt(vn * vn + 2.0 * th) +
                vn * th / (4.0 * (vn * vn + th));
    const Vec3<S> normal = (-p.normal_force_factor * 0.5 * rho * area * g) * vp;
    const double eo = p.omega_epsilon_radps;
    const S torque = power * om / (om * om + eo * eo);
    const Vec3<S> f = thrust * t + normal;
    const double ip = p.prop_inertia_kgm2;
    const Vec3<S> h = (ip * s * om) * t;  // rotor angular momentum
    const Vec3<S> m_i = Cross(r, f) - (s * torque) * t -
                        (ip * s) * (omdot * t + (om * rate[kTilt]) * dt) -
                        Cross(Om, h);
    force = force + f;
    moment = moment + m_i;
    out->thrust[i] = thrust;
    out->motor_torque[i] = torque + ip * omdot;
    out->motor_power[i] = out->motor_torque[i] * om;
    if (p.allow_regeneration) {
      p_el += out->motor_power[i];
    } else {
      p_el += SoftPlus(out->motor_power[i], p.regeneration_smoothing_w);
    }
  }
  out->electric_power = p_el / p.motor_efficiency;

  // Wing strips: 4 blown (behind props) + 2 unblown root strips per wing.
  const double sw_area = p.wing_area_m2();
  for (int wing = 0; wing < 2; ++wing) {
    for (int k = 0; k < 6; ++k) {
      const bool blown = k < 4;
      const double y =
          blown ? p.hub_y_m[k] : (k == 4 ? -1.0 : 1.0) * p.root_strip_y_m;
      const double strip_area = blown
                                    ? p.blown_fraction * sw_area / 4.0
                                    : (1.0 - p.blown_fraction) * sw_area / 2.0;
      const Vec3<S> r = pivot[wing] + Vec3<S>{S(0.0), S(y), S(0.0)};
      const Vec3<S> vloc = V + Cross(Om, r);
      const S u = Dot(vloc, t);
      const S w = Dot(vloc, n);
      const S us = blown ? S(u + p.slipstream_factor * vi[4 * wing + k]) : u;
      const S vs = sqrt(us * us + w * w + eps * eps);
      // atan2 in half-angle form: va + us > 0, so this is smooth everywhere.
      // Its own, larger epsilon bounds the curvature where the flow meets
      // the strip from behind (unblown root strips in vertical descent).
      const S va_strip = sqrt(us * us + w * w + ea * ea);
      S alpha = 2.0 * atan2(w, S(va_strip + us));
      if (blown) {
        const S flap = (wing == 0 ? -act[kElevator] : act[kElevator]) +
                       (y > 0.0 ? act[kAileron] : -act[kAileron]);
        alpha = alpha + p.flap_effectiveness * flap;
        out->blown_alpha[4 * wing + k] = alpha;
      }
      S cl, cd, cm;
      Polar(p, alpha, &cl, &cd, &cm);
      const S q = 0.5 * rho * strip_area * vs;
      const S fx = q * (cl * w - cd * us);
      const S fz = q * (-cl * us - cd * w);
      const Vec3<S> f = fx * t + fz * n;
      force = force + f;
      moment = moment + Cross(r, f) +
               Vec3<S>{S(0.0), q * vs * p.wing_chord_m * cm, S(0.0)};
    }
  }

  // Fuselage drag at the cg and the fin's side force.
  const S va = sqrt(Dot(V, V) + eps * eps);
  const auto& fa = p.fuselage_drag_area_m2;
  force = force + (-0.5 * rho) * Vec3<S>{fa[0] * va * V.x, fa[1] * va * V.y,
                                         fa[2] * va * V.z};
  const Vec3<S> rf = Constant<S>(p.fin_position_m);
  const Vec3<S> vf = V + Cross(Om, rf);
  // |V|^2 sin(b) cos(b) = v_y sqrt(v_x^2 + v_z^2): smooth with eps.
  const S hf = sqrt(vf.x * vf.x + vf.z * vf.z + eps * eps);
  const Vec3<S> ff{
      S(0.0), -0.5 * rho * p.fin_area_m2 * p.fin_cl_alpha * vf.y * hf, S(0.0)};
  force = force + ff;
  moment = moment + Cross(rf, ff);
  out->force = force;
  out->moment = moment;
}

}  // namespace vertiplan::models
