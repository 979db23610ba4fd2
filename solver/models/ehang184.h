#pragma once

#include <string>
#include <vector>

#include "solver/ocp/dynamics_model.h"

namespace vertiplan::models {

// How the fuselage drag acts. The cruise/descent paper writes D = rho V^2 C_D
// S / 2 subtracted from the acceleration whatever the sign of V (eqs. 3, 4,
// 6, 43, 45); kOpposing makes it oppose the velocity (V |V|).
enum class DragLaw { kPaper, kOpposing };

// EHang 184 point mass (Table 1 of the cruise/descent paper).
struct Ehang184Parameters {
  double mass_kg = 240.0;
  double front_area_m2 = 2.11;  // S_x
  double top_area_m2 = 1.47;    // S_z
  double drag_coefficient = 1.0;
  double air_density_kgpm3 = 1.225;
  double gravity_mps2 = 9.81;
  DragLaw drag_law = DragLaw::kPaper;

  // Empty when valid; otherwise "<field> = <value>: <rule>".
  std::string Validate() const;
};

// States (x, z, Vx, Vz); controls (u1, u2) = (T sin(theta), T cos(theta)),
// plus u3 (= T^2 after relaxation, not in the dynamics) when with_u3.
//   xdot = Vx, zdot = Vz, Vxdot = (u1 - Dx)/m, Vzdot = (u2 - Dz)/m - g.
class Ehang184 final : public ocp::ModelBase<Ehang184> {
 public:
  explicit Ehang184(const Ehang184Parameters& params = {},
                    bool with_u3 = false);

  std::string_view name() const override { return "ehang184"; }
  int num_states() const override { return 4; }
  int num_controls() const override { return with_u3_ ? 3 : 2; }
  std::vector<std::string> state_names() const override;
  std::vector<std::string> control_names() const override;
  void Linearize(ocp::ConstVectorRef x, ocp::ConstVectorRef u,
                 ocp::ConstVectorRef p, ocp::VectorRef f, ocp::MatrixRef A,
                 ocp::MatrixRef B) const override;
  void JacobianPattern(Eigen::Ref<Eigen::MatrixXi> A,
                       Eigen::Ref<Eigen::MatrixXi> B) const override;

  const Ehang184Parameters& parameters() const { return params_; }
  bool with_u3() const { return with_u3_; }

  template <class S, class X, class U, class P, class O>
  void Dynamics(const X& x, const U& u, const P& /*p*/, O& xdot) const {
    const S vx = x[2];
    const S vz = x[3];
    xdot[0] = vx;
    xdot[1] = vz;
    xdot[2] = (S(u[0]) - kx_ * Speed2(vx)) * inv_mass_;
    xdot[3] = (S(u[1]) - kz_ * Speed2(vz)) * inv_mass_ - params_.gravity_mps2;
  }

 private:
  // V^2 (paper) or V|V| (opposing drag).
  template <class S>
  S Speed2(const S& v) const {
    if (params_.drag_law == DragLaw::kPaper) return v * v;
    return Value(v) < 0.0 ? S(-(v * v)) : S(v * v);
  }
  static double Value(double v) { return v; }
  static double Value(const ocp::Ad1& v) { return v.value(); }
  static double Value(const ocp::Ad2& v) { return v.value().value(); }

  Ehang184Parameters params_;
  bool with_u3_;
  double inv_mass_;
  double kx_;  // rho C_D S_x / 2
  double kz_;  // rho C_D S_z / 2
};

}  // namespace vertiplan::models
