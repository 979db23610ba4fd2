#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "solver/models/tiltwing_loads.h"
#include "solver/models/tiltwing_parameters.h"
#include "solver/ocp/dynamics_model.h"
#include "solver/ocp/reverse_evaluable.h"

namespace vertiplan::models {

// State order: the paper's x = [u, v, w, p, q, r, phi, theta, psi, X, Y, Z]
// (body velocity, body rates, Euler angles, N-frame position) followed by the
// actuator states [w12, w34, w56, w78, dw, da, de], whose rates are the
// controls so that rate limits are box bounds and the spin-up and gyroscopic
// terms are exact.
inline constexpr int kU = 0;
inline constexpr int kV = 1;
inline constexpr int kW = 2;
inline constexpr int kP = 3;
inline constexpr int kQ = 4;
inline constexpr int kR = 5;
inline constexpr int kPhi = 6;
inline constexpr int kTheta = 7;
inline constexpr int kPsi = 8;
inline constexpr int kX = 9;
inline constexpr int kY = 10;
inline constexpr int kZ = 11;
inline constexpr int kActuator0 = 12;  // + actuator index
inline constexpr int kNumTiltwingStates = kActuator0 + kNumActuators;

// 6-DoF tilt-wing eVTOL, eqs. (1)-(9) of the take-off and landing paper with
// the strip / momentum-theory loads of tiltwing_loads.h. No wind (air-relative
// velocity = kinematic), flat non-rotating Earth, constant mass and inertia.
class TiltwingModel final : public ocp::ModelBase<TiltwingModel>,
                            public ocp::ReverseDynamics {
 public:
  explicit TiltwingModel(const TiltwingParameters& params = {});

  std::string_view name() const override { return "tiltwing"; }
  int num_states() const override { return kNumTiltwingStates; }
  int num_controls() const override { return kNumActuators; }
  std::vector<std::string> state_names() const override;
  std::vector<std::string> control_names() const override;
  void JacobianPattern(Eigen::Ref<Eigen::MatrixXi> A,
                       Eigen::Ref<Eigen::MatrixXi> B) const override;

  void EvaluateReverse(const ocp::RevVector& x, const ocp::RevVector& u,
                       const ocp::RevVector& p,
                       ocp::RevVector& xdot) const override {
    Dynamics<ocp::Rev>(x, u, p, xdot);
  }

  const TiltwingParameters& parameters() const { return params_; }

  // Loads at state x (19) with actuator rates u (7).
  template <class S, class X, class U>
  TiltwingLoads<S> Loads(const X& x, const U& u) const {
    S act[kNumActuators], rate[kNumActuators];
    for (int i = 0; i < kNumActuators; ++i) {
      act[i] = S(x[kActuator0 + i]);
      rate[i] = S(u[i]);
    }
    TiltwingLoads<S> loads;
    ComputeTiltwingLoads<S>(params_, Vec3<S>{S(x[kU]), S(x[kV]), S(x[kW])},
                            Vec3<S>{S(x[kP]), S(x[kQ]), S(x[kR])}, act, rate,
                            &loads);
    return loads;
  }

  // Loads(x, u), remembered per thread and scalar type for the last input:
  // the dynamics, the running cost (P_el) and the path rows of one
  // collocation point evaluate the same loads in a row, and on Ad1 / Ad2
  // they are nearly all of the cost. The key is the loads' inputs (values
  // and derivative vectors); the reference stays valid until the next call
  // on this thread with the same scalar type.
  template <class S, class X, class U>
  const TiltwingLoads<S>& SharedLoads(const X& x, const U& u) const;

  template <class S, class X, class U, class P, class O>
  void Dynamics(const X& x, const U& u, const P& /*p*/, O& xdot) const {
    using std::cos;
    using std::sin;
    const TiltwingLoads<S>& loads = SharedLoads<S>(x, u);
    const S uu(x[kU]), vv(x[kV]), ww(x[kW]);
    const S pp(x[kP]), qq(x[kQ]), rr(x[kR]);
    const S sphi = sin(S(x[kPhi])), cphi = cos(S(x[kPhi]));
    const S sth = sin(S(x[kTheta])), cth = cos(S(x[kTheta]));
    const S sps = sin(S(x[kPsi])), cps = cos(S(x[kPsi]));
    const double g = params_.gravity_mps2;
    const double im = 1.0 / params_.mass_kg;
    // (1): Vdot = F/m + g_B - Om x V.
    xdot[kU] = loads.force.x * im - g * sth - (qq * ww - rr * vv);
    xdot[kV] = loads.force.y * im + g * sphi * cth - (rr * uu - pp * ww);
    xdot[kW] = loads.force.z * im + g * cphi * cth - (pp * vv - qq * uu);
    // (2): Omdot = I^-1 (M - Om x I Om).
    const S hx = inertia_(0, 0) * pp + inertia_(0, 2) * rr;
    const S hy = inertia_(1, 1) * qq;
    const S hz = inertia_(2, 0) * pp + inertia_(2, 2) * rr;
    const S mx = loads.moment.x - (qq * hz - rr * hy);
    const S my = loads.moment.y - (rr * hx - pp * hz);
    const S mz = loads.moment.z - (pp * hy - qq * hx);
    xdot[kP] = inv_inertia_(0, 0) * mx + inv_inertia_(0, 2) * mz;
    xdot[kQ] = inv_inertia_(1, 1) * my;
    xdot[kR] = inv_inertia_(2, 0) * mx + inv_inertia_(2, 2) * mz;
    // Euler kinematics (|theta| stays far from 90 deg in every phase).
    const S a = qq * sphi + rr * cphi;
    xdot[kPhi] = pp + a * sth / cth;
    xdot[kTheta] = qq * cphi - rr * sphi;
    xdot[kPsi] = a / cth;
    // (3): position rate in N = M_NB V.
    xdot[kX] = cth * cps * uu + (sphi * sth * cps - cphi * sps) * vv +
               (cphi * sth * cps + sphi * sps) * ww;
    xdot[kY] = cth * sps * uu + (sphi * sth * sps + cphi * cps) * vv +
               (cphi * sth * sps - sphi * cps) * ww;
    xdot[kZ] = -sth * uu + sphi * cth * vv + cphi * cth * ww;
    for (int i = 0; i < kNumActuators; ++i) xdot[kActuator0 + i] = S(u[i]);
  }

 private:
  TiltwingParameters params_;
  // Identifies the parameters for SharedLoads (copies share it, and their
  // parameters).
  std::uint64_t id_ = 0;
  Eigen::Matrix3d inertia_, inv_inertia_;
};

namespace tiltwing_detail {

// Bitwise equality of two scalars, derivatives included (NaN never matches
// itself, which only costs a recomputation).
inline bool SameScalar(double a, double b) { return a == b; }
inline bool SameScalar(const ocp::Rev& a, const ocp::Rev& b) {
  return ocp::rev_detail::Same(a, b);
}
template <class D>
bool SameScalar(const Eigen::AutoDiffScalar<D>& a,
                const Eigen::AutoDiffScalar<D>& b) {
  if (!SameScalar(a.value(), b.value())) return false;
  const auto& da = a.derivatives();
  const auto& db = b.derivatives();
  if (da.size() != db.size()) return false;
  for (Eigen::Index i = 0; i < da.size(); ++i) {
    if (!SameScalar(da[i], db[i])) return false;
  }
  return true;
}

// Inputs of the loads: body velocity and rates, actuator states and rates.
inline constexpr int kLoadsInputs = 6 + 2 * kNumActuators;

template <class S>
struct LoadsCache {
  std::uint64_t owner = 0;  // 0: empty
  std::array<S, kLoadsInputs> key;
  TiltwingLoads<S> loads;
};

}  // namespace tiltwing_detail

template <class S, class X, class U>
const TiltwingLoads<S>& TiltwingModel::SharedLoads(const X& x,
                                                   const U& u) const {
  static thread_local tiltwing_detail::LoadsCache<S> cache;
  std::array<S, tiltwing_detail::kLoadsInputs> key;
  for (int i = 0; i < 6; ++i) key[i] = S(x[i]);
  for (int i = 0; i < kNumActuators; ++i) {
    key[6 + i] = S(x[kActuator0 + i]);
    key[6 + kNumActuators + i] = S(u[i]);
  }
  bool hit = cache.owner == id_;
  for (int i = 0; hit && i < tiltwing_detail::kLoadsInputs; ++i) {
    hit = tiltwing_detail::SameScalar(key[i], cache.key[i]);
  }
  if (!hit) {
    cache.owner = 0;  // stays invalid if the evaluation throws
    cache.loads = Loads<S>(x, u);
    cache.key = key;
    cache.owner = id_;
  }
  return cache.loads;
}

}  // namespace vertiplan::models
