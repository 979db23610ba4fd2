#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <unsupported/Eigen/AutoDiff>

namespace vertiplan::ocp {

// Forward-mode scalars. Models write their equations once, as templates on the
// scalar, and instantiate them for these: Ad1 gives exact first derivatives,
// Ad2 (Ad1 nested) exact second derivatives for the NLP Hessian.
//
// The derivative vectors have a run-time size (the number of seeded inputs,
// as with VectorXd) but fixed-capacity storage inside the scalar, so the
// arithmetic never touches the heap: with VectorXd every operation allocated
// (about 1.7e3 allocations per tilt-wing Jacobian, 2.8e5 per Hessian; see
// bench/autodiff). Copies move only the seeded part.
//
// kAdMaxDerivatives bounds the number of inputs of one derivative
// evaluation: a collocation point (states + controls, 26 for the tilt-wing)
// or a Mayer term (2 nx + 1 = 39). Seeding more is a programming error that
// Eigen only checks in debug builds; call CheckAdCapacity where the count
// comes from data.
inline constexpr int kAdMaxDerivatives = 48;

using Ad1Derivatives =
    Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kAdMaxDerivatives, 1>;
using Ad1 = Eigen::AutoDiffScalar<Ad1Derivatives>;
using Ad1Vector = Eigen::Matrix<Ad1, Eigen::Dynamic, 1>;
using Ad2Derivatives =
    Eigen::Matrix<Ad1, Eigen::Dynamic, 1, 0, kAdMaxDerivatives, 1>;
using Ad2 = Eigen::AutoDiffScalar<Ad2Derivatives>;
using Ad2Vector = Eigen::Matrix<Ad2, Eigen::Dynamic, 1>;

// True when n inputs fit the derivative vectors.
constexpr bool CheckAdCapacity(int n) {
  return n >= 0 && n <= kAdMaxDerivatives;
}

}  // namespace vertiplan::ocp

// Eigen's atan2 for AutoDiffScalar builds its result on a VectorXd (one heap
// allocation per call, whatever the operands' storage). These exact-type
// overloads are preferred to its template and keep Ad1 / Ad2 heap-free; an
// operand without derivatives (a constant) counts as zero.
namespace Eigen {
inline vertiplan::ocp::Ad1 atan2(const vertiplan::ocp::Ad1& a,
                                 const vertiplan::ocp::Ad1& b);
inline vertiplan::ocp::Ad2 atan2(const vertiplan::ocp::Ad2& a,
                                 const vertiplan::ocp::Ad2& b);
}  // namespace Eigen

namespace vertiplan::ocp::detail {

template <class Ad>
Ad AdAtan2(const Ad& a, const Ad& b) {
  using std::atan2;
  using Value = typename Ad::Scalar;  // double for Ad1, Ad1 for Ad2
  Ad r;
  r.value() = atan2(a.value(), b.value());
  const Value h = a.value() * a.value() + b.value() * b.value();
  const auto& da = a.derivatives();
  const auto& db = b.derivatives();
  const Eigen::Index n = std::max(da.size(), db.size());
  r.derivatives().resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (i < da.size() && i < db.size()) {
      r.derivatives()[i] = (da[i] * b.value() - a.value() * db[i]) / h;
    } else if (i < da.size()) {
      r.derivatives()[i] = da[i] * b.value() / h;
    } else {
      r.derivatives()[i] = -(a.value() * db[i]) / h;
    }
  }
  return r;
}

}  // namespace vertiplan::ocp::detail

namespace Eigen {
inline vertiplan::ocp::Ad1 atan2(const vertiplan::ocp::Ad1& a,
                                 const vertiplan::ocp::Ad1& b) {
  return vertiplan::ocp::detail::AdAtan2(a, b);
}
inline vertiplan::ocp::Ad2 atan2(const vertiplan::ocp::Ad2& a,
                                 const vertiplan::ocp::Ad2& b) {
  return vertiplan::ocp::detail::AdAtan2(a, b);
}
}  // namespace Eigen
