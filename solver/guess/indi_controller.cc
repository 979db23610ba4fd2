#include "solver/guess/indi_controller.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "solver/models/tiltwing_trim.h"

namespace vertiplan::guess {

using models::kActuator0;
using models::kNumActuators;
using Act = std::array<double, kNumActuators>;

namespace {

double Wrap(double a) { return std::remainder(a, 2.0 * M_PI); }

// M_NB (body -> N) for Euler angles (3-2-1).
Eigen::Matrix3d BodyToNav(double phi, double theta, double psi) {
  const double sf = std::sin(phi), cf = std::cos(phi);
  const double st = std::sin(theta), ct = std::cos(theta);
  const double sp = std::sin(psi), cp = std::cos(psi);
  Eigen::Matrix3d m;
  m << ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp,  //
      ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp,   //
      -st, sf * ct, cf * ct;
  return m;
}

Eigen::Matrix3d Yaw(double psi) {
  Eigen::Matrix3d m;
  m << std::cos(psi), -std::sin(psi), 0, std::sin(psi), std::cos(psi), 0, 0, 0,
      1;
  return m;
}

// Body rates from Euler-angle rates.
Eigen::Vector3d EulerRatesToBody(double phi, double theta,
                                 const Eigen::Vector3d& d) {
  const double sf = std::sin(phi), cf = std::cos(phi);
  const double st = std::sin(theta), ct = std::cos(theta);
  return {d[0] - st * d[2], cf * d[1] + sf * ct * d[2],
          -sf * d[1] + cf * ct * d[2]};
}

std::string NonNegative(const char* f, double v, bool strict) {
  if (std::isfinite(v) && (strict ? v > 0.0 : v >= 0.0)) return "";
  std::ostringstream os;
  os << f << " = " << v << (strict ? ": must be > 0" : ": must be >= 0");
  return os.str();
}

// Weighted least squares with box constraints:
//   min |Wv (B du - dnu)|^2 + gamma |Wu (du - up)|^2,  lo <= du <= hi,
// by the active-set method on the stacked problem (Haerkegaard 2002). The
// secondary term makes the problem strictly convex, so each free-set solve
// is well posed and the iteration terminates at the unique optimum.
// Returns false when the iteration limit was reached first.
template <int M, int N>
bool WlsAllocate(const Eigen::Matrix<double, M, N>& b,
                 const Eigen::Matrix<double, M, 1>& dnu,
                 const Eigen::Matrix<double, M, 1>& wv,
                 const Eigen::Matrix<double, N, 1>& wu, double gamma,
                 const Eigen::Matrix<double, N, 1>& up,
                 const Eigen::Matrix<double, N, 1>& lo,
                 const Eigen::Matrix<double, N, 1>& hi, int max_iter,
                 Eigen::Matrix<double, N, 1>* du) {
  using VecN = Eigen::Matrix<double, N, 1>;
  Eigen::Matrix<double, M + N, N> a;
  Eigen::Matrix<double, M + N, 1> d;
  const double sg = std::sqrt(gamma);
  a.template topRows<M>() = wv.asDiagonal() * b;
  a.template bottomRows<N>() = (sg * wu).asDiagonal();
  d.template head<M>() = wv.cwiseProduct(dnu);
  d.template tail<N>() = sg * wu.cwiseProduct(up);
  const Eigen::Matrix<double, N, N> h = a.transpose() * a;
  VecN x = up.cwiseMax(lo).cwiseMin(hi);
  // Active set: -1 at the lower bound, +1 at the upper, 0 free.
  std::array<int, N> w{};
  for (int i = 0; i < N; ++i) {
    if (lo[i] >= hi[i] || x[i] <= lo[i]) w[i] = -1;
    if (lo[i] < hi[i] && x[i] >= hi[i]) w[i] = 1;
  }
  for (int it = 0; it < max_iter; ++it) {
    const VecN g = a.transpose() * (d - a * x);  // -gradient / 2
    Eigen::Matrix<double, N, N> hf = h;
    VecN gf = g;
    for (int i = 0; i < N; ++i) {
      if (w[i] == 0) continue;
      hf.row(i).setZero();
      hf.col(i).setZero();
      hf(i, i) = 1.0;
      gf[i] = 0.0;
    }
    const VecN p = hf.ldlt().solve(gf);
    double step = 1.0;
    int blocking = -1;
    for (int i = 0; i < N; ++i) {
      if (w[i] != 0) continue;
      if (x[i] + p[i] > hi[i] + 1e-12 && p[i] > 0) {
        const double s = (hi[i] - x[i]) / p[i];
        if (s < step) step = s, blocking = i;
      } else if (x[i] + p[i] < lo[i] - 1e-12 && p[i] < 0) {
        const double s = (lo[i] - x[i]) / p[i];
        if (s < step) step = s, blocking = i;
      }
    }
    x += std::max(step, 0.0) * p;
    if (blocking >= 0) {
      w[blocking] = p[blocking] > 0 ? 1 : -1;
      x[blocking] = p[blocking] > 0 ? hi[blocking] : lo[blocking];
      continue;
    }
    // Optimal on this set: release the bound whose multiplier has the wrong
    // sign (the objective decreases moving off it), if any.
    const VecN gn = a.transpose() * (d - a * x);
    int release = -1;
    double worst = 1e-12;
    for (int i = 0; i < N; ++i) {
      if (w[i] == 0 || lo[i] >= hi[i]) continue;
      const double v = w[i] < 0 ? gn[i] : -gn[i];  // > 0: wants to move in
      if (v > worst) worst = v, release = i;
    }
    if (release < 0) {
      *du = x;
      return true;
    }
    w[release] = 0;
  }
  *du = x;
  return false;
}

}  // namespace

std::string IndiOptions::Validate() const {
  for (auto [f, v] : {std::pair{"dt_s", dt_s},
                      {"tau_velocity_hover_s", tau_velocity_hover_s},
                      {"tau_velocity_wing_s", tau_velocity_wing_s},
                      {"accel_limit_mps2", accel_limit_mps2},
                      {"jerk_limit_mps3", jerk_limit_mps3},
                      {"attitude_omega_n", attitude_omega_n},
                      {"attitude_zeta", attitude_zeta},
                      {"attitude_rate_limit", attitude_rate_limit},
                      {"yaw_rate_tau_s", yaw_rate_tau_s},
                      {"roll_limit_rad", roll_limit_rad},
                      {"filter_omega", filter_omega},
                      {"filter_zeta", filter_zeta},
                      {"tau_motor_s", tau_motor_s},
                      {"tau_tilt_s", tau_tilt_s},
                      {"tau_flap_s", tau_flap_s}}) {
    if (auto s = NonNegative(f, v, true); !s.empty()) return s;
  }
  for (int i = 0; i < 3; ++i) {
    if (!(k_velocity[i] > 0 && k_attitude[i] > 0 && k_rate[i] > 0)) {
      return "k_velocity/k_attitude/k_rate: gains must be > 0";
    }
  }
  if (auto s = NonNegative("k_integral_ratio", k_integral_ratio, false);
      !s.empty())
    return s;
  if (auto s = NonNegative("null_space_gain", null_space_gain, false);
      !s.empty())
    return s;
  if (allocation_passes < 1) return "allocation_passes: must be >= 1";
  if (wls_max_iterations < 1) return "wls_max_iterations: must be >= 1";
  for (double w : channel_weight) {
    if (!(w > 0 && std::isfinite(w))) {
      return "channel_weight: every weight must be finite and > 0";
    }
  }
  if (auto s = NonNegative("secondary_weight", secondary_weight, true);
      !s.empty())
    return s;
  if (auto s = NonNegative("conversion_tilt_rate", conversion_tilt_rate, true);
      !s.empty())
    return s;
  if (auto s = NonNegative("tilt_penalty", tilt_penalty, true); !s.empty())
    return s;
  if (auto s = NonNegative("flap_range_rad", flap_range_rad, true); !s.empty())
    return s;
  // The discrete second-order filter and the actuator lags need dt small.
  if (dt_s > 0.5 * std::min({tau_motor_s, tau_tilt_s, tau_flap_s})) {
    return "dt_s: must be <= half the smallest actuator time constant";
  }
  return limits.Validate();
}

TrimSchedule::TrimSchedule(const models::TiltwingModel& model) {
  using models::TrimMode;
  const double deg = M_PI / 180.0;
  std::array<double, 3> z = {90 * deg, 232.0, 218.0};
  // The thrust-borne branch reaches 36 m/s at theta = 0 (tilt 27 deg, high
  // power); the wing-borne one starts at 38. Between 34 and 36 m/s both
  // exist (and a path of trims joins them at constant speed, through
  // differential thrust and elevator), so the conversion prefers the
  // thrust-borne trims up to 36 and the wing-borne ones from 38.
  for (double v :
       {0.0, 2.0, 5.0, 8.0, 11.0, 15.0, 20.0, 25.0, 30.0, 32.0, 34.0, 36.0}) {
    if (v == 2.0) z[0] = 85 * deg;
    const models::TiltwingTrim t =
        models::TrimTiltwing(model, v, TrimMode::kDifferentialThrust, z);
    if (!t.converged) continue;
    z = {t.actuators[models::kTilt], t.actuators[0], t.actuators[2]};
    speed_.push_back(v);
    act_.push_back(t.actuators);
  }
  std::vector<std::pair<double, Act>> wing;
  z = {8 * deg, 170.0, 0.0};
  for (double v : {46.0, 44.0, 42.0, 40.0, 38.0}) {
    const models::TiltwingTrim t =
        models::TrimTiltwing(model, v, TrimMode::kElevator, z);
    if (!t.converged) continue;
    z = {t.actuators[models::kTilt], t.actuators[0],
         t.actuators[models::kElevator]};
    wing.emplace_back(v, t.actuators);
  }
  z = {8 * deg, 170.0, 0.0};
  for (double v : {50.0, 55.0, 60.0}) {
    const models::TiltwingTrim t =
        models::TrimTiltwing(model, v, TrimMode::kElevator, z);
    if (!t.converged) continue;
    z = {t.actuators[models::kTilt], t.actuators[0],
         t.actuators[models::kElevator]};
    wing.emplace_back(v, t.actuators);
  }
  std::sort(wing.begin(), wing.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [v, a] : wing) {
    a[models::kElevator] = 0.0;  // the schedule prefers neutral flaps
    speed_.push_back(v);
    act_.push_back(a);
  }
}

Act TrimSchedule::At(double v) const {
  if (speed_.empty()) return Act{};
  if (v <= speed_.front()) return act_.front();
  if (v >= speed_.back()) return act_.back();
  const auto it = std::upper_bound(speed_.begin(), speed_.end(), v);
  const size_t k = static_cast<size_t>(it - speed_.begin()) - 1;
  const double s = (v - speed_[k]) / (speed_[k + 1] - speed_[k]);
  Act out;
  for (int i = 0; i < kNumActuators; ++i) {
    out[i] = (1 - s) * act_[k][i] + s * act_[k + 1][i];
  }
  return out;
}

IndiController::IndiController(const models::TiltwingModel& model,
                               const IndiOptions& options)
    : model_(model), opt_(options), trim_(model) {
  Reset(Eigen::VectorXd::Zero(models::kNumTiltwingStates));
}

void IndiController::Reset(const Eigen::VectorXd& x) {
  const Eigen::Matrix3d mnb =
      BodyToNav(x[models::kPhi], x[models::kTheta], x[models::kPsi]);
  v_ref_ = Yaw(x[models::kPsi]).transpose() * mnb * x.segment<3>(models::kU);
  a_ref_.setZero();
  v_int_.setZero();
  phi_ref_ = x[models::kPhi];
  theta_ref_ = x[models::kTheta];
  psi_ref_ = x[models::kPsi];
  phi_dot_ref_ = theta_dot_ref_ = psi_dot_ref_ = 0.0;
  f_val_.setZero();
  f_dot_.setZero();
  f_val_.tail<kNumActuators>() = x.segment<kNumActuators>(kActuator0);
  f_val_[1] = -model_.parameters().gravity_mps2;
  filter_initialised_ = false;
  saturated_steps_ = 0;
}

Eigen::Matrix<double, 5, kNumActuators> IndiController::Effectiveness(
    const Eigen::VectorXd& x) const {
  const Eigen::VectorXd rates = Eigen::VectorXd::Zero(kNumActuators);
  const auto& p = model_.parameters();
  Eigen::Matrix3d inertia;
  inertia << p.ixx, 0, -p.ixz, 0, p.iyy, 0, -p.ixz, 0, p.izz;
  const Eigen::Matrix3d inv = inertia.inverse();
  auto outputs = [&](const Eigen::VectorXd& xx) {
    const models::TiltwingLoads<double> l = model_.Loads<double>(xx, rates);
    const Eigen::Vector3d wdot =
        inv * Eigen::Vector3d(l.moment.x, l.moment.y, l.moment.z);
    Eigen::Matrix<double, 5, 1> y;
    y << l.force.x / p.mass_kg, l.force.z / p.mass_kg, wdot;
    return y;
  };
  const Eigen::Matrix<double, 5, 1> y0 = outputs(x);
  Eigen::Matrix<double, 5, kNumActuators> b;
  for (int i = 0; i < kNumActuators; ++i) {
    Eigen::VectorXd xp = x;
    const double h = i < 4 ? 0.5 : 1e-3;
    xp[kActuator0 + i] += h;
    b.col(i) = (outputs(xp) - y0) / h;
  }
  return b;
}

Act IndiController::Step(const Eigen::VectorXd& x,
                         const Eigen::Matrix<double, 5, 1>& y0,
                         const PilotCommand& cmd) {
  const double dt = opt_.dt_s;
  const double g = model_.parameters().gravity_mps2;
  const double phi = x[models::kPhi], theta = x[models::kTheta],
               psi = x[models::kPsi];
  const Eigen::Matrix3d mnb = BodyToNav(phi, theta, psi);
  const Eigen::Vector3d vb = x.segment<3>(models::kU);
  const Eigen::Vector3d vc = Yaw(psi).transpose() * mnb * vb;
  const double airspeed = vb.norm();

  // Velocity reference model: first order toward the command, acceleration
  // limited, with a lag on the acceleration that bounds the jerk.
  const double tau =
      airspeed < 20.0 ? opt_.tau_velocity_hover_s : opt_.tau_velocity_wing_s;
  const Eigen::Vector3d vcmd(cmd.u_c, cmd.v_c, cmd.w_c);
  const double tau_a = std::max(
      dt, opt_.accel_limit_mps2 / std::max(opt_.jerk_limit_mps3, 1e-6) / 4.0);
  for (int i = 0; i < 3; ++i) {
    const double a_des =
        std::clamp((vcmd[i] - v_ref_[i]) / tau, -opt_.accel_limit_mps2,
                   opt_.accel_limit_mps2);
    a_ref_[i] += (a_des - a_ref_[i]) * dt / tau_a;
    v_ref_[i] += a_ref_[i] * dt;
  }
  // Velocity error controller -> specific-force command.
  const Eigen::Vector3d e = v_ref_ - vc;
  v_int_ += e * dt;
  Eigen::Vector3d a_c;
  for (int i = 0; i < 3; ++i) {
    a_c[i] = a_ref_[i] + opt_.k_velocity[i] * e[i] +
             opt_.k_integral_ratio * opt_.k_velocity[i] * v_int_[i];
  }
  const Eigen::Vector3d f_c = a_c - Eigen::Vector3d(0, 0, g);
  // Bank: in thrust-borne flight it makes the lateral specific force; in
  // wing-borne flight it turns the velocity, so it follows the commanded
  // turn rate (coordinated turn, V psi_dot = g tan(phi)) instead. Blended
  // with airspeed: a lateral-velocity loop in the heading frame would feed
  // back positively through the turn in wing-borne flight.
  const double coord =
      std::clamp((airspeed - opt_.coordination_start_mps) /
                     (opt_.coordination_full_mps - opt_.coordination_start_mps),
                 0.0, 1.0);
  const double phi_hover = std::atan2(f_c.y(), -f_c.z());
  const double phi_wing = std::atan(airspeed * cmd.yaw_rate / g);
  const double phi_cmd =
      std::clamp((1.0 - coord) * phi_hover + coord * phi_wing,
                 -opt_.roll_limit_rad, opt_.roll_limit_rad);
  const Eigen::Vector3d f_b = mnb.transpose() * Yaw(psi) * f_c;

  // Attitude reference models (second order, rate limited) and heading.
  const double wn = opt_.attitude_omega_n, z = opt_.attitude_zeta;
  auto second_order = [&](double target, double* ref, double* rate) {
    const double acc = wn * wn * (target - *ref) - 2 * z * wn * *rate;
    *rate = std::clamp(*rate + acc * dt, -opt_.attitude_rate_limit,
                       opt_.attitude_rate_limit);
    *ref += *rate * dt;
    return acc;
  };
  const double phi_acc = second_order(phi_cmd, &phi_ref_, &phi_dot_ref_);
  const double theta_acc =
      second_order(cmd.theta_rad, &theta_ref_, &theta_dot_ref_);
  const double psi_acc = (cmd.yaw_rate - psi_dot_ref_) / opt_.yaw_rate_tau_s;
  psi_dot_ref_ += psi_acc * dt;
  psi_ref_ += psi_dot_ref_ * dt;

  const Eigen::Vector3d euler_dot_cmd(
      phi_dot_ref_ + opt_.k_attitude[0] * (phi_ref_ - phi),
      theta_dot_ref_ + opt_.k_attitude[1] * (theta_ref_ - theta),
      psi_dot_ref_ + opt_.k_attitude[2] * Wrap(psi_ref_ - psi));
  const Eigen::Vector3d om_cmd = EulerRatesToBody(phi, theta, euler_dot_cmd);
  const Eigen::Vector3d om_ff = EulerRatesToBody(
      phi, theta, Eigen::Vector3d(phi_acc, theta_acc, psi_acc));
  const Eigen::Vector3d om = x.segment<3>(models::kP);
  Eigen::Matrix<double, 5, 1> nu;
  nu << f_b.x(), f_b.z(), 0, 0, 0;
  for (int i = 0; i < 3; ++i) {
    nu[2 + i] = om_ff[i] + opt_.k_rate[i] * (om_cmd[i] - om[i]);
  }

  // Measurement and actuator positions through the same filter H(s).
  Eigen::Matrix<double, 12, 1> raw;
  raw << y0, x.segment<kNumActuators>(kActuator0);
  if (!opt_.filter_measurements || !filter_initialised_) {
    f_val_ = raw;
    f_dot_.setZero();
    filter_initialised_ = true;
  } else {
    const int sub = 4;
    const double h = dt / sub;
    const double wf = opt_.filter_omega, zf = opt_.filter_zeta;
    for (int k = 0; k < sub; ++k) {
      const Eigen::Matrix<double, 12, 1> acc =
          wf * wf * (raw - f_val_) - 2 * zf * wf * f_dot_;
      f_dot_ += acc * h;
      f_val_ += f_dot_ * h;
    }
  }
  const Eigen::Matrix<double, 5, 1> y0f = f_val_.head<5>();
  const Eigen::Matrix<double, kNumActuators, 1> u0 =
      f_val_.tail<kNumActuators>();
  Eigen::VectorXd xf = x;
  xf.segment<kNumActuators>(kActuator0) = u0;
  const Eigen::Matrix<double, 5, kNumActuators> b = Effectiveness(xf);
  const Eigen::Matrix<double, 5, 1> dnu = nu - y0f;

  // Limits: positions, and the increment that drives the first-order
  // actuator at its rate limit.
  const auto& lim = opt_.limits;
  Eigen::Matrix<double, kNumActuators, 1> umin, umax, rate, tau_act, winv;
  for (int i = 0; i < 4; ++i) {
    umin[i] = 0.0;
    umax[i] = lim.omega_max_radps;
    rate[i] = lim.omega_rate_max;
    tau_act[i] = opt_.tau_motor_s;
    winv[i] = 300.0 * 300.0;
  }
  umin[models::kTilt] = 0.0;
  umax[models::kTilt] = lim.tilt_max_rad;
  rate[models::kTilt] = lim.tilt_rate_max;
  tau_act[models::kTilt] = opt_.tau_tilt_s;
  winv[models::kTilt] = 1.57 * 1.57 / opt_.tilt_penalty;
  for (int i : {models::kAileron, models::kElevator}) {
    umin[i] = -lim.flap_max_rad;
    umax[i] = lim.flap_max_rad;
    rate[i] = lim.flap_rate_max;
    tau_act[i] = opt_.tau_flap_s;
    winv[i] = opt_.flap_range_rad * opt_.flap_range_rad;
  }
  // Rotor floor: keep every group's thrust above the T_min path constraint
  // (plus a margin) at the current axial inflow, out of windmilling.
  {
    const auto& p = model_.parameters();
    const double d = p.prop_diameter_m, rho = p.air_density_kgpm3;
    const double kn = rho * d * d * d * d * p.ct0 / (4.0 * M_PI * M_PI);
    const double kv = rho * d * d * p.ct0 / (p.j0 * p.j0);
    const double tilt = u0[models::kTilt];
    const double vn = vb.x() * std::cos(tilt) - vb.z() * std::sin(tilt);
    const double floor_w = std::sqrt(
        (lim.thrust_min_n + opt_.thrust_margin_n + kv * vn * vn) / kn);
    for (int i = 0; i < 4; ++i) umin[i] = std::min(floor_w, umax[i]);
  }
  Eigen::Matrix<double, kNumActuators, 1> lo, hi;
  for (int i = 0; i < kNumActuators; ++i) {
    lo[i] = std::max(umin[i], u0[i] - rate[i] * tau_act[i]) - u0[i];
    hi[i] = std::min(umax[i], u0[i] + rate[i] * tau_act[i]) - u0[i];
  }
  const Act pref = trim_.At(airspeed);
  if (cmd.tilt_on_schedule || std::isfinite(cmd.tilt_target_rad)) {
    // Scheduled tilt: the command that makes the first-order actuator move
    // at the conversion rate toward the target.
    const int t = models::kTilt;
    const double target = std::clamp(
        cmd.tilt_on_schedule ? pref[t] : cmd.tilt_target_rad, umin[t], umax[t]);
    const double step =
        std::clamp(target - u0[t], -opt_.conversion_tilt_rate * tau_act[t],
                   opt_.conversion_tilt_rate * tau_act[t]);
    lo[t] = hi[t] = std::clamp(step, lo[t], hi[t]);
  }
  Eigen::Matrix<double, kNumActuators, 1> n_pull;
  for (int i = 0; i < kNumActuators; ++i) {
    n_pull[i] = opt_.null_space_gain * (pref[i] - u0[i]);
  }

  Eigen::Matrix<double, kNumActuators, 1> du =
      Eigen::Matrix<double, 7, 1>::Zero();
  std::array<bool, kNumActuators> fixed{};
  const bool wls =
      opt_.allocation == IndiOptions::Allocation::kWeightedLeastSquares;
  if (wls) {
    Eigen::Matrix<double, 5, 1> wv;
    for (int i = 0; i < 5; ++i) wv[i] = opt_.channel_weight[i];
    const Eigen::Matrix<double, kNumActuators, 1> wu =
        winv.cwiseSqrt().cwiseInverse();
    WlsAllocate<5, kNumActuators>(b, dnu, wv, wu, opt_.secondary_weight, n_pull,
                                  lo, hi, opt_.wls_max_iterations, &du);
  }
  // Redistributed weighted pseudo-inverse: clip, freeze, re-solve.
  for (int pass = 0; !wls && pass < opt_.allocation_passes; ++pass) {
    Eigen::Matrix<double, 5, 1> rhs = dnu;
    Eigen::Matrix<double, 5, kNumActuators> bf = b;
    Eigen::Matrix<double, kNumActuators, 1> wf = winv;
    Eigen::Matrix<double, kNumActuators, 1> nf = n_pull;
    int free_count = 0;
    for (int i = 0; i < kNumActuators; ++i) {
      if (fixed[i]) {
        rhs -= b.col(i) * du[i];
        bf.col(i).setZero();
        wf[i] = 0.0;
        nf[i] = 0.0;
      } else {
        ++free_count;
      }
    }
    if (free_count == 0) break;
    const Eigen::Matrix<double, 5, 5> m =
        bf * wf.asDiagonal() * bf.transpose() +
        1e-9 * Eigen::Matrix<double, 5, 5>::Identity();
    const Eigen::Matrix<double, 5, 1> lam = m.ldlt().solve(rhs - bf * nf);
    const Eigen::Matrix<double, kNumActuators, 1> d =
        wf.asDiagonal() * bf.transpose() * lam + nf;
    bool clipped = false;
    for (int i = 0; i < kNumActuators; ++i) {
      if (fixed[i]) continue;
      du[i] = d[i];
      if (d[i] < lo[i] || d[i] > hi[i]) {
        du[i] = std::clamp(d[i], lo[i], hi[i]);
        fixed[i] = true;
        clipped = true;
      }
    }
    if (!clipped) break;
  }
  for (int i = 0; i < kNumActuators; ++i)
    du[i] = std::clamp(du[i], lo[i], hi[i]);
  if ((b * du - dnu).norm() > 1e-3 * (1.0 + dnu.norm())) ++saturated_steps_;

  // Torque / power guard: scales the collective part of the rotor
  // increments only, so the differential part (attitude) is kept.
  Act out;
  const Eigen::VectorXd zero_rates = Eigen::VectorXd::Zero(kNumActuators);
  const double mean_du = 0.25 * (du[0] + du[1] + du[2] + du[3]);
  double scale = 1.0;
  for (int it = 0; it < 6; ++it) {
    Eigen::VectorXd xc = xf;
    for (int i = 0; i < kNumActuators; ++i) {
      const double d =
          i < 4 ? du[i] - mean_du + (mean_du > 0 ? scale : 1.0) * mean_du
                : du[i];
      out[i] = u0[i] + d;
      xc[kActuator0 + i] = out[i];
    }
    const models::TiltwingLoads<double> l =
        model_.Loads<double>(xc, zero_rates);
    double total = 0.0, worst_q = 0.0, worst_p = 0.0;
    for (int i = 0; i < 8; ++i) {
      total += l.motor_power[i];
      worst_q = std::max(worst_q, l.motor_torque[i]);
      worst_p = std::max(worst_p, l.motor_power[i]);
    }
    if (worst_q <= lim.torque_max_nm && worst_p <= lim.prop_power_max_w &&
        total <= lim.total_power_max_w) {
      break;
    }
    scale *= 0.5;
    if (it == 5) {
      for (int i = 0; i < 4; ++i) out[i] -= std::max(0.0, mean_du) * scale;
    }
  }
  for (int i = 0; i < kNumActuators; ++i) {
    out[i] = std::clamp(out[i], umin[i], umax[i]);
  }
  return out;
}

}  // namespace vertiplan::guess
