#include "solver/missions/vtol_constraints.h"

#include <algorithm>
#include <cmath>

namespace vertiplan::missions {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kCommonRows = 3 + 8 + 8 + 8 + 1;

// Soft max(s, 0) of width w: >= max(s, 0), at most w/2 above it.
template <class S>
S Ramp(const S& s, double w) {
  using std::sqrt;
  return 0.5 * (s + sqrt(s * s + w * w));
}

// Sum of ramps through the breakpoints (a_i, slope change k_i) of a
// piecewise-linear floor, evaluated at the smooth |x| + shift.
// The ramps' tails are removed at x = 0 so that the pad itself (h = 0)
// stays admissible.
template <class S>
S Floor(const S& x, const double* a, const double* k, int n, double w,
        double shift) {
  using std::sqrt;
  const S r = sqrt(x * x + w * w) + (shift - w);  // >= |x| + shift - w
  double at_pad = 0.0;
  for (int i = 0; i < n; ++i) at_pad += k[i] * Ramp(shift - a[i], w);
  S out = k[0] * Ramp(S(r - a[0]), w) - at_pad;
  for (int i = 1; i < n; ++i) out = out + k[i] * Ramp(S(r - a[i]), w);
  return out;
}

// N-frame velocity (X, Y, Z rates) from body velocity and Euler angles.
template <class S, class X>
void NedVelocity(const X& x, S* xd, S* yd, S* zd) {
  using std::cos;
  using std::sin;
  namespace m = models;
  const S uu(x[m::kU]), vv(x[m::kV]), ww(x[m::kW]);
  const S sphi = sin(S(x[m::kPhi])), cphi = cos(S(x[m::kPhi]));
  const S sth = sin(S(x[m::kTheta])), cth = cos(S(x[m::kTheta]));
  const S sps = sin(S(x[m::kPsi])), cps = cos(S(x[m::kPsi]));
  *xd = cth * cps * uu + (sphi * sth * cps - cphi * sps) * vv +
        (cphi * sth * cps + sphi * sps) * ww;
  *yd = cth * sps * uu + (sphi * sth * sps + cphi * cps) * vv +
        (cphi * sth * sps - sphi * cps) * ww;
  *zd = -sth * uu + sphi * cth * vv + cphi * cth * ww;
}

}  // namespace

template <class S>
S VtolSurfaceFloor(const VtolProcedureVolume& v, const VtolVolumeShape& sh,
                   const S& x) {
  const double d = v.d_m;
  const double k1 = v.h1_m / sh.step_run_m;
  const double k2 = (v.h2_m - v.h1_m) / d;
  const double a[3] = {d - sh.step_run_m, d, 2.0 * d};
  const double k[3] = {k1, k2 - k1, v.slope - k2};
  const S s = Floor(x, a, k, 3, sh.corner_m, sh.margin_m);
  // Beyond the surfaces' outer edge the floor stays at its height (the
  // soft min lies at most corner/2 below the sharp one: lifted by that).
  return s - Ramp(S(s - (v.outer_h_m + 0.5 * sh.corner_m)), sh.corner_m);
}

template <class S>
S VtolLateralFloor(const VtolProcedureVolume& v, const VtolVolumeShape& sh,
                   const S& y) {
  const double d = v.d_m;
  const double k1 = v.h1_m / sh.step_run_m;
  const double k2 = (v.h2_m - v.h1_m) / (0.5 * d);
  const double k3 = k1;  // a wall at 1.5 D
  const double a[3] = {d - sh.step_run_m, d, 1.5 * d};
  const double k[3] = {k1, k2 - k1, k3 - k2};
  return Floor(y, a, k, 3, sh.corner_m, sh.margin_m);
}

double VtolSurfaceFloorValue(const VtolProcedureVolume& v, double x) {
  return VtolSurfaceFloor<double>(v, VtolVolumeShape{}, x);
}
double VtolLateralFloorValue(const VtolProcedureVolume& v, double y) {
  return VtolLateralFloor<double>(v, VtolVolumeShape{}, y);
}

TiltwingPathConstraint::TiltwingPathConstraint(
    std::shared_ptr<const models::TiltwingModel> model,
    const models::TiltwingLimits& limits, const VtolProcedureVolume& volume,
    const VtolPhaseRows& rows, const VtolRowBackoff& backoff)
    : model_(std::move(model)), limits_(limits), volume_(volume), rows_(rows) {
  std::vector<double> lo, hi;
  auto add = [&](double l, double h) {
    lo.push_back(l);
    hi.push_back(h);
  };
  add(-0.35, 0.35);  // Table 4 load factors
  add(-0.3, 0.3);
  add(0.8, 1.3);
  for (int i = 0; i < 8; ++i) add(limits_.thrust_min_n / 100.0, kInf);
  for (int i = 0; i < 8; ++i) add(-kInf, 1.0);  // torque
  for (int i = 0; i < 8; ++i) add(-kInf, 1.0);  // power per propeller
  add(-kInf, 1.0);                              // total shaft power
  const bool vmin = std::isfinite(rows_.airspeed_min_mps);
  const bool vmax = std::isfinite(rows_.airspeed_max_mps);
  if (vmin || vmax) {
    const double ref = vmax ? rows_.airspeed_max_mps : rows_.airspeed_min_mps;
    add(vmin ? std::pow(rows_.airspeed_min_mps / ref, 2) : -kInf,
        vmax ? std::pow(rows_.airspeed_max_mps / ref, 2) : kInf);
  }
  if (std::isfinite(rows_.climb_gradient_min)) add(0.0, kInf);
  if (std::isfinite(rows_.z_rate_max_mps))
    add(-kInf, rows_.z_rate_max_mps / 10.0);
  if (rows_.surface) add(0.0, kInf);
  if (rows_.lateral) add(0.0, kInf);
  size_ = static_cast<int>(lo.size());
  lower_ = Eigen::Map<Eigen::VectorXd>(lo.data(), size_);
  upper_ = Eigen::Map<Eigen::VectorXd>(hi.data(), size_);
  certified_lower_ = lower_;
  certified_upper_ = upper_;
  lower_.head(3).array() += backoff.load_factor_g;
  upper_.head(3).array() -= backoff.load_factor_g;
  shape_.backoff_m = backoff.volume_m;
  if (std::isfinite(rows_.climb_gradient_min)) {
    int r = kCommonRows;
    if (vmin || vmax) ++r;
    lower_[r] += backoff.climb_gradient_mps / 10.0;
  }
}

std::string TiltwingPathConstraint::RowName(int i) const {
  static const char* kFactor[3] = {"n_x", "n_y", "n_z"};
  if (i < 3) return kFactor[i];
  if (i < 11) return "thrust_" + std::to_string(i - 3);
  if (i < 19) return "torque_" + std::to_string(i - 11);
  if (i < 27) return "power_" + std::to_string(i - 19);
  if (i == 27) return "total_power";
  int r = kCommonRows;
  if (std::isfinite(rows_.airspeed_min_mps) ||
      std::isfinite(rows_.airspeed_max_mps)) {
    if (i == r) return "airspeed";
    ++r;
  }
  if (std::isfinite(rows_.climb_gradient_min)) {
    if (i == r) return "climb_gradient";
    ++r;
  }
  if (std::isfinite(rows_.z_rate_max_mps)) {
    if (i == r) return "vertical_speed";
    ++r;
  }
  if (rows_.surface) {
    if (i == r) return "procedure_surface";
    ++r;
  }
  return "procedure_lateral";
}

template <class S, class X, class U, class G>
void TiltwingPathConstraint::Eval(const X& x, const U& u, G& g,
                                  bool backoff) const {
  using std::sqrt;
  namespace m = models;
  const models::TiltwingLoads<S>& loads = model_->template SharedLoads<S>(x, u);
  const auto& par = model_->parameters();
  const double mg = par.mass_kg * par.gravity_mps2;
  g[0] = loads.force.x / mg;
  g[1] = loads.force.y / mg;
  g[2] = -loads.force.z / mg;
  S total = loads.motor_power[0];
  for (int i = 0; i < 8; ++i) {
    g[3 + i] = loads.thrust[i] / 100.0;
    g[11 + i] = loads.motor_torque[i] / limits_.torque_max_nm;
    g[19 + i] = loads.motor_power[i] / limits_.prop_power_max_w;
    if (i > 0) total = total + loads.motor_power[i];
  }
  g[27] = total / limits_.total_power_max_w;
  int r = kCommonRows;
  const bool vmin = std::isfinite(rows_.airspeed_min_mps);
  const bool vmax = std::isfinite(rows_.airspeed_max_mps);
  if (vmin || vmax) {
    const double ref = vmax ? rows_.airspeed_max_mps : rows_.airspeed_min_mps;
    const S uu(x[m::kU]), vv(x[m::kV]), ww(x[m::kW]);
    g[r++] = (uu * uu + vv * vv + ww * ww) / (ref * ref);
  }
  const bool grad = std::isfinite(rows_.climb_gradient_min);
  const bool zr = std::isfinite(rows_.z_rate_max_mps);
  if (grad || zr) {
    S xd, yd, zd;
    NedVelocity<S>(x, &xd, &yd, &zd);
    // tan(gamma) >= G as -Zdot >= G |V_horizontal| (smooth at hover).
    if (grad) {
      g[r++] =
          (-zd - rows_.climb_gradient_min * sqrt(xd * xd + yd * yd + 1.0)) /
          10.0;
    }
    if (zr) g[r++] = zd / 10.0;
  }
  const S h = -S(x[m::kZ]);
  const double b = backoff ? shape_.backoff_m : 0.0;
  // Returns S, not the expression `S(...) / 10.0`: with AD scalars that
  // expression refers to the temporary S(...), which dies at the return
  // (valgrind: invalid reads here, values depending on freed memory).
  auto clearance = [&](const S& floor) -> S {
    return S(h - floor - b * floor / (floor + volume_.h1_m)) / 10.0;
  };
  if (rows_.surface) {
    g[r++] = clearance(VtolSurfaceFloor<S>(volume_, shape_, S(x[m::kX])));
  }
  if (rows_.lateral) {
    g[r++] = clearance(VtolLateralFloor<S>(volume_, shape_, S(x[m::kY])));
  }
}

void TiltwingPathConstraint::EvaluateCertified(ocp::ConstVectorRef x,
                                               ocp::ConstVectorRef u,
                                               ocp::VectorRef g) const {
  Eval<double>(x, u, g, false);
}

void TiltwingPathConstraint::Evaluate(ocp::ConstVectorRef x,
                                      ocp::ConstVectorRef u,
                                      ocp::ConstVectorRef /*p*/,
                                      ocp::VectorRef g) const {
  Eval<double>(x, u, g);
}
void TiltwingPathConstraint::Evaluate(const ocp::Ad1Vector& x,
                                      const ocp::Ad1Vector& u,
                                      const ocp::Ad1Vector& /*p*/,
                                      ocp::Ad1Vector& g) const {
  Eval<ocp::Ad1>(x, u, g);
}
void TiltwingPathConstraint::Evaluate(const ocp::Ad2Vector& x,
                                      const ocp::Ad2Vector& u,
                                      const ocp::Ad2Vector& /*p*/,
                                      ocp::Ad2Vector& g) const {
  Eval<ocp::Ad2>(x, u, g);
}
void TiltwingPathConstraint::EvaluateReverse(const ocp::RevVector& x,
                                             const ocp::RevVector& u,
                                             const ocp::RevVector& /*p*/,
                                             ocp::RevVector& g) const {
  Eval<ocp::Rev>(x, u, g);
}

template <class S, class X, class U>
S TiltwingElectricPower::Eval(const X& x, const U& u) const {
  S out = model_->template SharedLoads<S>(x, u).electric_power;
  if (rate_weight_w_ > 0.0) {
    for (int i = 0; i < models::kNumActuators; ++i) {
      const S r = S(u[i]) / rate_scale_[i];
      out = out + rate_weight_w_ * (r * r);
    }
  }
  if (body_rate_weight_w_ > 0.0) {
    for (int i = models::kP; i <= models::kR; ++i) {
      const S r = S(x[i]) / 0.2;
      out = out + body_rate_weight_w_ * (r * r);
    }
  }
  return out;
}

double TiltwingElectricPower::Evaluate(ocp::ConstVectorRef x,
                                       ocp::ConstVectorRef u,
                                       ocp::ConstVectorRef /*p*/) const {
  return Eval<double>(x, u);
}
ocp::Ad1 TiltwingElectricPower::Evaluate(const ocp::Ad1Vector& x,
                                         const ocp::Ad1Vector& u,
                                         const ocp::Ad1Vector& /*p*/) const {
  return Eval<ocp::Ad1>(x, u);
}
ocp::Ad2 TiltwingElectricPower::Evaluate(const ocp::Ad2Vector& x,
                                         const ocp::Ad2Vector& u,
                                         const ocp::Ad2Vector& /*p*/) const {
  return Eval<ocp::Ad2>(x, u);
}
ocp::Rev TiltwingElectricPower::EvaluateReverse(
    const ocp::RevVector& x, const ocp::RevVector& u,
    const ocp::RevVector& /*p*/) const {
  return Eval<ocp::Rev>(x, u);
}

template double VtolSurfaceFloor<double>(const VtolProcedureVolume&,
                                         const VtolVolumeShape&, const double&);
template double VtolLateralFloor<double>(const VtolProcedureVolume&,
                                         const VtolVolumeShape&, const double&);

}  // namespace vertiplan::missions
