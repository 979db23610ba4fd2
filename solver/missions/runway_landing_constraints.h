#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "solver/models/rcam.h"
#include "solver/ocp/path_constraint.h"

namespace vertiplan::missions {

// Runway alignment cone (17) about the touchdown point at the origin:
//   -pE + pN tan(lat_max) <= 0,  pE - pN tan(lat_min) <= 0,
//   -pD + pN tan(ver_max) <= 0,  pD - pN tan(ver_min) <= 0.
struct AlignmentCone {
  double lat_min_rad = -2.0 * M_PI / 180.0, lat_max_rad = 2.0 * M_PI / 180.0;
  double ver_min_rad = 3.0 * M_PI / 180.0, ver_max_rad = 5.0 * M_PI / 180.0;
  double trigger_altitude_m = 500.0;  // h_c

  // c(p) (4 values); <= 0 inside.
  template <class S, class X>
  void Evaluate(const X& x, S* c) const {
    using I = models::RcamIndex;
    const S pn = x[I::kPn], pe = x[I::kPe], pd = x[I::kPd];
    c[0] = -pe + pn * std::tan(lat_max_rad);
    c[1] = pe - pn * std::tan(lat_min_rad);
    c[2] = -pd + pn * std::tan(ver_max_rad);
    c[3] = pd - pn * std::tan(ver_min_rad);
  }
};

// The state-triggered form (20): g = -min(-pD - h_c, 0) c(p) <= 0.
// trigger_gradient = true linearises g itself, (36). false: below the
// trigger, the cone c(p) <= 0 itself (g divided by its positive trigger
// factor, so the linearisation loses the term through which a violated
// cone is "satisfied" by climbing back above h_c).
class StateTriggeredAlignment final : public ocp::NonconvexPathConstraint {
 public:
  explicit StateTriggeredAlignment(const AlignmentCone& cone,
                                   bool trigger_gradient = true)
      : cone_(cone), trigger_gradient_(trigger_gradient) {}
  std::string_view name() const override { return "alignment_stc"; }
  int size() const override { return 4; }
  Eigen::VectorXd lower() const override {
    return Eigen::VectorXd::Constant(4,
                                     -std::numeric_limits<double>::infinity());
  }
  Eigen::VectorXd upper() const override { return Eigen::VectorXd::Zero(4); }
  void Evaluate(ocp::ConstVectorRef x, ocp::ConstVectorRef, ocp::ConstVectorRef,
                ocp::VectorRef g) const override {
    Eval<double>(x, g);
  }
  void Evaluate(const ocp::Ad1Vector& x, const ocp::Ad1Vector&,
                const ocp::Ad1Vector&, ocp::Ad1Vector& g) const override {
    Eval<ocp::Ad1>(x, g);
  }
  void Evaluate(const ocp::Ad2Vector& x, const ocp::Ad2Vector&,
                const ocp::Ad2Vector&, ocp::Ad2Vector& g) const override {
    Eval<ocp::Ad2>(x, g);
  }

 private:
  template <class S, class X, class G>
  void Eval(const X& x, G& g) const {
    S c[4];
    cone_.Evaluate<S>(x, c);
    const S h = S(-x[models::RcamIndex::kPd]) - cone_.trigger_altitude_m;
    // -min(h, 0): positive below the trigger altitude, zero above.
    const bool below = Value(h) < 0.0;
    for (int i = 0; i < 4; ++i) {
      if (!below) {
        g[i] = S(0.0 * c[i]);
      } else {
        g[i] = trigger_gradient_ ? S(-h * c[i]) : c[i];
      }
    }
  }
  static double Value(double v) { return v; }
  static double Value(const ocp::Ad1& v) { return v.value(); }
  static double Value(const ocp::Ad2& v) { return v.value().value(); }
  AlignmentCone cone_;
  bool trigger_gradient_;
};

// Ellipsoidal keep-out zone (21): ||H (p - r)||_2 >= 1; a vertical cylinder
// of radius R is H = diag(1/R, 1/R, 0).
class ObstacleConstraint final : public ocp::NonconvexPathConstraint {
 public:
  ObstacleConstraint(std::string name, const Eigen::Matrix3d& H,
                     const Eigen::Vector3d& center)
      : name_(std::move(name)), H_(H), r_(center) {}
  std::string_view name() const override { return name_; }
  int size() const override { return 1; }
  Eigen::VectorXd lower() const override { return Eigen::VectorXd::Ones(1); }
  Eigen::VectorXd upper() const override {
    return Eigen::VectorXd::Constant(1,
                                     std::numeric_limits<double>::infinity());
  }
  void Evaluate(ocp::ConstVectorRef x, ocp::ConstVectorRef, ocp::ConstVectorRef,
                ocp::VectorRef g) const override {
    Eval<double>(x, g);
  }
  void Evaluate(const ocp::Ad1Vector& x, const ocp::Ad1Vector&,
                const ocp::Ad1Vector&, ocp::Ad1Vector& g) const override {
    Eval<ocp::Ad1>(x, g);
  }
  void Evaluate(const ocp::Ad2Vector& x, const ocp::Ad2Vector&,
                const ocp::Ad2Vector&, ocp::Ad2Vector& g) const override {
    Eval<ocp::Ad2>(x, g);
  }
  const Eigen::Matrix3d& shape() const { return H_; }
  const Eigen::Vector3d& center() const { return r_; }

 private:
  template <class S, class X, class G>
  void Eval(const X& x, G& g) const {
    using std::sqrt;
    S d[3];
    for (int i = 0; i < 3; ++i) d[i] = S(x[i]) - r_[i];
    S n2 = S(0.0);
    for (int i = 0; i < 3; ++i) {
      S hi = S(0.0);
      for (int j = 0; j < 3; ++j) hi += H_(i, j) * d[j];
      n2 += hi * hi;
    }
    g[0] = sqrt(n2);
  }
  std::string name_;
  Eigen::Matrix3d H_;
  Eigen::Vector3d r_;
};

}  // namespace vertiplan::missions
