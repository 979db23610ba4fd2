#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <string>
#include <vector>

#include "solver/ocp/dynamics_model.h"

namespace vertiplan::models {

// How the aerodynamic force coefficients are rotated into body axes.
// kWind: the landing paper's form, the full wind-to-body rotation by alpha and
// beta. kStability: GARTEUR RCAM's form, a rotation by alpha only (C_Y acts
// along y_b). Both agree when beta = 0.
enum class RcamForceAxes { kWind, kStability };

// GARTEUR RCAM in the landing paper's variant: linear wing-body lift, both
// engines combined (F_e = 2 delta_T m g), first-order engine lag, constant
// wind. Angles in rad; delta_T is thrust / (m g) per engine, not a 0..1
// fraction. Defaults are the decoded constants of the reference note.
struct RcamParameters {
  double mass_kg = 120000.0;
  double gravity_mps2 = 9.81;
  double air_density_kgpm3 = 1.225;
  double chord_m = 6.6;         // c-bar, the only reference length
  double tail_arm_m = 24.8;     // l_t
  double wing_area_m2 = 260.0;  // S
  double tail_area_m2 = 64.0;   // S_t
  // Inertia tensor entries / m (kg m^2 / kg): J = m [[jx,0,-jxz],[0,jy,0],
  // [-jxz,0,jz]] with the tensor entry -2.0923 m, i.e. jxz = +2.0923.
  double jx = 40.07, jy = 64.0, jz = 99.92, jxz = 2.0923;
  // Positions in the measurement frame F_M (x aft, z up), metres.
  Eigen::Vector3d cg_m{0.23 * 6.6, 0.0, 0.10 * 6.6};
  Eigen::Vector3d ac_m{0.12 * 6.6, 0.0, 0.0};
  Eigen::Vector3d engine_m{0.0, 0.0, -1.9};  // combined thrust line
  // Lift.
  double cl_alpha = 5.5;                     // C_L_alpha, wing-body
  double alpha0_rad = -11.5 * M_PI / 180.0;  // zero-lift angle
  double cl_alpha_tail = 3.1;                // on S_t
  double cl_qv = 1.3;                        // multiplies q l_t / V
  double downwash_slope = 0.25;              // eps = slope (alpha - alpha0)
  // Drag CD = cd0 + cd2 (cd_alpha alpha + cd1)^2, side force.
  double cd0 = 0.13, cd1 = 0.654, cd2 = 0.07, cd_alpha = 5.5;
  double cy_beta = -1.6, cy_dr = 0.24;
  // Moments about the aerodynamic centre; rates scaled by c-bar / V.
  double cl_beta = -1.4, cl_p = -11.0, cl_r = 5.0, cl_da = -0.6, cl_dr = 0.22;
  // Raw multipliers; the tail-volume factors S_t l_t/(S c) and
  // S_t l_t^2/(S c^2) are applied in the model.
  double cm0 = -0.59, cm_alpha = -3.1, cm_q = -4.03, cm_de = -3.1;
  double cn_beta = 1.0, cn_alpha_beta = -180.0 / (15.0 * M_PI), cn_p = 1.7,
         cn_r = -11.5, cn_dr = -0.63;
  double engine_time_constant_s = 1.5;  // tau_T
  Eigen::Vector3d wind_ned_mps = Eigen::Vector3d::Zero();
  RcamForceAxes force_axes = RcamForceAxes::kWind;
  bool engine_moment = true;  // thrust line 2.56 m below the CG

  // Empty when valid; otherwise "<field> = <value>: <rule>".
  std::string Validate() const;
};

// State and control indices.
struct RcamIndex {
  enum State {
    kPn,
    kPe,
    kPd,
    kU,
    kV,
    kW,
    kPhi,
    kTheta,
    kPsi,
    kP,
    kQ,
    kR,
    kDeltaT,
    kNumStates
  };
  enum Control { kAileron, kElevator, kRudder, kThrottleCmd, kNumControls };
};

// 13 states [p_NED (m), v_b airspeed (m/s), (phi, theta, psi) (rad),
// (p, q, r) (rad/s), delta_T]; 4 controls [delta_A, delta_E, delta_R, eta_T].
class Rcam final : public ocp::ModelBase<Rcam> {
 public:
  explicit Rcam(const RcamParameters& params = {});

  std::string_view name() const override { return "rcam"; }
  int num_states() const override { return RcamIndex::kNumStates; }
  int num_controls() const override { return RcamIndex::kNumControls; }
  std::vector<std::string> state_names() const override;
  std::vector<std::string> control_names() const override;
  // Exact Jacobians by fixed-size forward AD (no allocation).
  void Linearize(ocp::ConstVectorRef x, ocp::ConstVectorRef u,
                 ocp::ConstVectorRef p, ocp::VectorRef f, ocp::MatrixRef A,
                 ocp::MatrixRef B) const override;
  void JacobianPattern(Eigen::Ref<Eigen::MatrixXi> A,
                       Eigen::Ref<Eigen::MatrixXi> B) const override;

  const RcamParameters& parameters() const { return params_; }

  template <class S, class X, class U, class P, class O>
  void Dynamics(const X& x, const U& uc, const P& /*p*/, O& xdot) const {
    using std::asin;
    using std::atan2;
    using std::cos;
    using std::sin;
    using std::sqrt;
    using std::tan;
    const RcamParameters& c = params_;
    const S u = x[RcamIndex::kU], v = x[RcamIndex::kV], w = x[RcamIndex::kW];
    const S phi = x[RcamIndex::kPhi], th = x[RcamIndex::kTheta],
            psi = x[RcamIndex::kPsi];
    const S p = x[RcamIndex::kP], q = x[RcamIndex::kQ], r = x[RcamIndex::kR];
    const S dt = x[RcamIndex::kDeltaT];
    const S da = uc[RcamIndex::kAileron], de = uc[RcamIndex::kElevator],
            dr = uc[RcamIndex::kRudder], eta = uc[RcamIndex::kThrottleCmd];

    // Air data.
    const S V2 = u * u + v * v + w * w;
    const S V = sqrt(V2);
    const S alpha = atan2(w, u);
    const S beta = asin(S(v / V));
    const S qbar = 0.5 * c.air_density_kgpm3 * V2;
    const S cbar_v = c.chord_m / V;

    // Force coefficients.
    const S eps = c.downwash_slope * (alpha - c.alpha0_rad);
    const S alpha_t = alpha - eps + de + c.cl_qv * q * c.tail_arm_m / V;
    const S CL = c.cl_alpha * (alpha - c.alpha0_rad) + tail_lift_ * alpha_t;
    const S cdarg = c.cd_alpha * alpha + c.cd1;
    const S CD = c.cd0 + c.cd2 * cdarg * cdarg;
    const S CY = c.cy_beta * beta + c.cy_dr * dr;
    const S L = qbar * c.wing_area_m2 * CL;
    const S D = qbar * c.wing_area_m2 * CD;
    const S Y = qbar * c.wing_area_m2 * CY;
    const S ca = cos(alpha), sa = sin(alpha);
    S Fx, Fy, Fz;
    if (c.force_axes == RcamForceAxes::kWind) {
      const S cb = cos(beta), sb = sin(beta);
      Fx = L * sa - D * ca * cb - Y * ca * sb;
      Fy = -D * sb + Y * cb;
      Fz = -L * ca - D * sa * cb - Y * sa * sb;
    } else {
      Fx = -D * ca + L * sa;
      Fy = Y;
      Fz = -D * sa - L * ca;
    }

    // Moments about the AC, then transferred to the CG (F x (r_cg - r_ac),
    // the sign Lum's published trim and linear model pin down).
    const S Cl = c.cl_beta * beta + cbar_v * (c.cl_p * p + c.cl_r * r) +
                 c.cl_da * da + c.cl_dr * dr;
    const S Cm =
        c.cm0 + cm_alpha_ * (alpha - eps) + cm_q_ * cbar_v * q + cm_de_ * de;
    const S Cn = (c.cn_beta + c.cn_alpha_beta * alpha) * beta +
                 cbar_v * (c.cn_p * p + c.cn_r * r) + c.cn_dr * dr;
    const S qsc = qbar * c.wing_area_m2 * c.chord_m;
    const double dx = arm_[0], dy = arm_[1], dz = arm_[2];
    S Mx = qsc * Cl + (Fy * dz - Fz * dy);
    S My = qsc * Cm + (Fz * dx - Fx * dz);
    S Mz = qsc * Cn + (Fx * dy - Fy * dx);

    // Engines (combined) and their moment (p_cg - p_T) x F_e.
    const S thrust = 2.0 * c.mass_kg * c.gravity_mps2 * dt;
    if (c.engine_moment) {
      My = My + engine_arm_[2] * thrust;
      Mz = Mz - engine_arm_[1] * thrust;
    }

    // Gravity in body axes.
    const S cph = cos(phi), sph = sin(phi), cth = cos(th), sth = sin(th);
    const S cps = cos(psi), sps = sin(psi);
    const double g = c.gravity_mps2;
    const double im = 1.0 / c.mass_kg;
    xdot[RcamIndex::kU] = (Fx + thrust) * im - g * sth - (q * w - r * v);
    xdot[RcamIndex::kV] = Fy * im + g * cth * sph - (r * u - p * w);
    xdot[RcamIndex::kW] = Fz * im + g * cth * cph - (p * v - q * u);

    // Rotational dynamics: J wdot = M - w x J w.
    const double Jx = c.mass_kg * c.jx, Jy = c.mass_kg * c.jy,
                 Jz = c.mass_kg * c.jz, Jxz = c.mass_kg * c.jxz;
    const S hx = Jx * p - Jxz * r, hy = Jy * q, hz = Jz * r - Jxz * p;
    const S tx = Mx - (q * hz - r * hy);
    const S ty = My - (r * hx - p * hz);
    const S tz = Mz - (p * hy - q * hx);
    xdot[RcamIndex::kP] = jinv_(0, 0) * tx + jinv_(0, 2) * tz;
    xdot[RcamIndex::kQ] = jinv_(1, 1) * ty;
    xdot[RcamIndex::kR] = jinv_(2, 0) * tx + jinv_(2, 2) * tz;

    // Euler-angle kinematics.
    const S tth = sth / cth;
    xdot[RcamIndex::kPhi] = p + (sph * q + cph * r) * tth;
    xdot[RcamIndex::kTheta] = cph * q - sph * r;
    xdot[RcamIndex::kPsi] = (sph * q + cph * r) / cth;

    // Navigation: pdot = R_B^I v + wind, R_B^I = (R_phi R_theta R_psi)'.
    const S r11 = cth * cps, r12 = sph * sth * cps - cph * sps,
            r13 = cph * sth * cps + sph * sps;
    const S r21 = cth * sps, r22 = sph * sth * sps + cph * cps,
            r23 = cph * sth * sps - sph * cps;
    const S r31 = -sth, r32 = sph * cth, r33 = cph * cth;
    xdot[RcamIndex::kPn] = r11 * u + r12 * v + r13 * w + c.wind_ned_mps[0];
    xdot[RcamIndex::kPe] = r21 * u + r22 * v + r23 * w + c.wind_ned_mps[1];
    xdot[RcamIndex::kPd] = r31 * u + r32 * v + r33 * w + c.wind_ned_mps[2];

    xdot[RcamIndex::kDeltaT] = (eta - dt) / c.engine_time_constant_s;
  }

 private:
  RcamParameters params_;
  double tail_lift_;                // C_L_alpha_t S_t / S
  double cm_alpha_, cm_q_, cm_de_;  // with tail-volume factors
  Eigen::Vector3d arm_;             // r_cg - r_ac, F_M numbers as they are
  Eigen::Vector3d engine_arm_;      // p_cg - p_T, F_M
  Eigen::Matrix3d jinv_;
};

// Air data of a state: airspeed V, angle of attack alpha, sideslip beta.
struct RcamAirData {
  double airspeed = 0.0, alpha = 0.0, beta = 0.0;
};
RcamAirData AirData(const Eigen::Ref<const Eigen::VectorXd>& x);

}  // namespace vertiplan::models
