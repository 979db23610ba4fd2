#include "solver/models/rcam.h"

#include <sstream>
#include <unsupported/Eigen/AutoDiff>

namespace vertiplan::models {
namespace {

constexpr int kNx = RcamIndex::kNumStates;
constexpr int kNu = RcamIndex::kNumControls;
// Positions do not enter the dynamics (constant wind, constant density), so
// they carry no derivative direction: 10 state + 4 control directions.
constexpr int kNpos = 3;
constexpr int kNdir = kNx - kNpos + kNu;
using FixedDer = Eigen::Matrix<double, kNdir, 1>;
using FixedAd = Eigen::AutoDiffScalar<FixedDer>;

std::string Check(const char* field, double v, bool ok, const char* rule) {
  if (ok) return "";
  std::ostringstream os;
  os << field << " = " << v << ": " << rule;
  return os.str();
}

}  // namespace

std::string RcamParameters::Validate() const {
  for (auto [f, v] : {std::pair{"mass_kg", mass_kg},
                      {"gravity_mps2", gravity_mps2},
                      {"air_density_kgpm3", air_density_kgpm3},
                      {"chord_m", chord_m},
                      {"tail_arm_m", tail_arm_m},
                      {"wing_area_m2", wing_area_m2},
                      {"tail_area_m2", tail_area_m2},
                      {"jx", jx},
                      {"jy", jy},
                      {"jz", jz},
                      {"engine_time_constant_s", engine_time_constant_s}}) {
    if (auto s =
            Check(f, v, std::isfinite(v) && v > 0.0, "must be finite and > 0");
        !s.empty()) {
      return s;
    }
  }
  if (auto s = Check("jxz", jxz, std::isfinite(jxz) && jxz * jxz < jx * jz,
                     "need jxz^2 < jx jz (positive definite inertia)");
      !s.empty()) {
    return s;
  }
  if (!wind_ned_mps.allFinite()) return "wind_ned_mps: must be finite";
  if (!cg_m.allFinite() || !ac_m.allFinite() || !engine_m.allFinite()) {
    return "cg_m/ac_m/engine_m: must be finite";
  }
  return "";
}

Rcam::Rcam(const RcamParameters& params) : params_(params) {
  const RcamParameters& c = params_;
  const double ratio = c.tail_area_m2 / c.wing_area_m2;
  const double volume = ratio * c.tail_arm_m / c.chord_m;
  tail_lift_ = c.cl_alpha_tail * ratio;
  cm_alpha_ = c.cm_alpha * volume;
  cm_q_ = c.cm_q * volume * c.tail_arm_m / c.chord_m;
  cm_de_ = c.cm_de * volume;
  arm_ = c.cg_m - c.ac_m;
  engine_arm_ = c.cg_m - c.engine_m;
  Eigen::Matrix3d J;
  J << c.jx, 0.0, -c.jxz, 0.0, c.jy, 0.0, -c.jxz, 0.0, c.jz;
  jinv_ = (c.mass_kg * J).inverse();
}

std::vector<std::string> Rcam::state_names() const {
  return {"pN",    "pE",  "pD", "u", "v", "w",     "phi",
          "theta", "psi", "p",  "q", "r", "deltaT"};
}

std::vector<std::string> Rcam::control_names() const {
  return {"deltaA", "deltaE", "deltaR", "etaT"};
}

void Rcam::Linearize(ocp::ConstVectorRef x, ocp::ConstVectorRef u,
                     ocp::ConstVectorRef p, ocp::VectorRef f, ocp::MatrixRef A,
                     ocp::MatrixRef B) const {
  Eigen::Matrix<FixedAd, kNx, 1> xa, out;
  Eigen::Matrix<FixedAd, kNu, 1> ua;
  for (int i = 0; i < kNpos; ++i) xa[i] = FixedAd(x[i], FixedDer::Zero());
  for (int i = kNpos; i < kNx; ++i) {
    xa[i] = FixedAd(x[i], FixedDer::Unit(i - kNpos));
  }
  for (int i = 0; i < kNu; ++i) {
    ua[i] = FixedAd(u[i], FixedDer::Unit(kNx - kNpos + i));
  }
  Dynamics<FixedAd>(xa, ua, p, out);
  for (int r = 0; r < kNx; ++r) {
    f[r] = out[r].value();
    const FixedDer& d = out[r].derivatives();
    A.row(r).head<kNpos>().setZero();
    A.row(r).tail<kNx - kNpos>() = d.head<kNx - kNpos>().transpose();
    B.row(r) = d.tail<kNu>().transpose();
  }
}

void Rcam::JacobianPattern(Eigen::Ref<Eigen::MatrixXi> A,
                           Eigen::Ref<Eigen::MatrixXi> B) const {
  using I = RcamIndex;
  A.setZero();
  B.setZero();
  // Positions depend on attitude and airspeed only.
  for (int r = I::kPn; r <= I::kPd; ++r) {
    for (int c = I::kU; c <= I::kPsi; ++c) A(r, c) = 1;
  }
  // Velocities and rates: airspeed, roll/pitch, rates, throttle.
  for (int r = I::kU; r <= I::kW; ++r) {
    for (int c = I::kU; c <= I::kTheta; ++c) A(r, c) = 1;
    for (int c = I::kP; c <= I::kDeltaT; ++c) A(r, c) = 1;
    for (int c = 0; c < kNu - 1; ++c) B(r, c) = 1;
  }
  for (int r = I::kP; r <= I::kR; ++r) {
    for (int c = I::kU; c <= I::kW; ++c) A(r, c) = 1;
    for (int c = I::kP; c <= I::kDeltaT; ++c) A(r, c) = 1;
    for (int c = 0; c < kNu - 1; ++c) B(r, c) = 1;
  }
  for (int r = I::kPhi; r <= I::kPsi; ++r) {
    for (int c = I::kPhi; c <= I::kTheta; ++c) A(r, c) = 1;
    for (int c = I::kP; c <= I::kR; ++c) A(r, c) = 1;
  }
  A(I::kDeltaT, I::kDeltaT) = 1;
  B(I::kDeltaT, I::kThrottleCmd) = 1;
}

RcamAirData AirData(const Eigen::Ref<const Eigen::VectorXd>& x) {
  RcamAirData a;
  const double u = x[RcamIndex::kU], v = x[RcamIndex::kV], w = x[RcamIndex::kW];
  a.airspeed = std::sqrt(u * u + v * v + w * w);
  a.alpha = std::atan2(w, u);
  a.beta = a.airspeed > 0.0 ? std::asin(v / a.airspeed) : 0.0;
  return a;
}

}  // namespace vertiplan::models
