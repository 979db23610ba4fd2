#pragma once

#include <limits>
#include <memory>
#include <string>

#include "solver/missions/vtol_procedure.h"
#include "solver/models/tiltwing.h"
#include "solver/ocp/path_constraint.h"
#include "solver/ocp/reverse_evaluable.h"
#include "solver/ocp/running_cost.h"

namespace vertiplan::missions {

// Which phase-specific rows a VTOL phase carries besides the common ones
// (load factors of Table 4, Table 6 per propeller and in total, T >= T_min).
// NaN / false: row absent.
struct VtolPhaseRows {
  double airspeed_min_mps = std::numeric_limits<double>::quiet_NaN();
  double airspeed_max_mps = std::numeric_limits<double>::quiet_NaN();
  double climb_gradient_min = std::numeric_limits<double>::quiet_NaN();
  // Upper bound on dZ/dt (N frame, down positive): 0 = "w_c < 0" (climb),
  // +4 = sink rate at most 4 m/s.
  double z_rate_max_mps = std::numeric_limits<double>::quiet_NaN();
  bool surface = false;  // procedure volume / OFV and departure/approach
                         // surface in (x, h)
  bool lateral = false;  // procedure volume half-width in (y, h)
};

// The MOC-2 volume as smooth lower bounds on the height: h >= S(|x|) with
// S = 0 up to D, h1 at D, h2 at 2D, then the surface slope, capped at its
// outer edge; likewise h >= S_y(|y|) with h2 at 1.5 D. The corners are
// rounded by `corner_m` and the curves shifted so that they lie on or
// above the sharp ones (conservative) within `margin_m`.
struct VtolVolumeShape {
  double corner_m = 0.4;
  double margin_m = 1.2;
  double step_run_m = 0.3;  // the step 0 -> h1 at D is a ramp of this run
  // The NLP's volume rows ask for h - F >= b F / (F + h1) (F the floor: no
  // back-off on the pad, b/2 at h1, nearly b on the surfaces) at the
  // collocation points, so that the flown path between them keeps
  // h - F >= 0, which the certificate checks: on the 3.4:1 wall between D
  // and 2D a few decimetres in x are a metre in h.
  double backoff_m = 1.0;
};
template <class S>
S VtolSurfaceFloor(const VtolProcedureVolume& v, const VtolVolumeShape& sh,
                   const S& x);
template <class S>
S VtolLateralFloor(const VtolProcedureVolume& v, const VtolVolumeShape& sh,
                   const S& y);
// Same on double, for reports and certificates.
double VtolSurfaceFloorValue(const VtolProcedureVolume& v, double x);
double VtolLateralFloorValue(const VtolProcedureVolume& v, double y);

// How far the NLP keeps rows inside their bounds at the collocation points,
// so that the flown path between the points keeps the sharp bounds the
// certificate checks.
struct VtolRowBackoff {
  double load_factor_g = 0.0;       // n_x, n_y, n_z rows
  double climb_gradient_mps = 0.0;  // climb-gradient row, as climb rate
  double volume_m = 1.0;            // VtolVolumeShape::backoff_m
  // Fraction of each Table 5 rate bound (the controls' box bounds) kept
  // inside it at the collocation points: the Hermite-Simpson control
  // interpolant overshoots between a node and the midpoint (a refined
  // landing's elevator rate by 0.0094 of its bound).
  double rate_fraction = 0.0;
};

// All path rows of one tilt-wing phase, normalised to O(1):
// [n_x, n_y, n_z, T_i/100 (8), Q_m,i/Q_max (8), P_i/P_max (8),
//  sum P_i/P_tot,max, optional rows of VtolPhaseRows].
class TiltwingPathConstraint final : public ocp::NonconvexPathConstraint,
                                     public ocp::ReversePathConstraint {
 public:
  TiltwingPathConstraint(std::shared_ptr<const models::TiltwingModel> model,
                         const models::TiltwingLimits& limits,
                         const VtolProcedureVolume& volume,
                         const VtolPhaseRows& rows,
                         const VtolRowBackoff& backoff = {});
  std::string_view name() const override { return "tiltwing_path"; }
  int size() const override { return size_; }
  Eigen::VectorXd lower() const override { return lower_; }
  Eigen::VectorXd upper() const override { return upper_; }
  void Evaluate(ocp::ConstVectorRef x, ocp::ConstVectorRef u,
                ocp::ConstVectorRef p, ocp::VectorRef g) const override;
  void Evaluate(const ocp::Ad1Vector& x, const ocp::Ad1Vector& u,
                const ocp::Ad1Vector& p, ocp::Ad1Vector& g) const override;
  void Evaluate(const ocp::Ad2Vector& x, const ocp::Ad2Vector& u,
                const ocp::Ad2Vector& p, ocp::Ad2Vector& g) const override;
  void EvaluateReverse(const ocp::RevVector& x, const ocp::RevVector& u,
                       const ocp::RevVector& p,
                       ocp::RevVector& g) const override;

  // Name of row i (for certificates).
  std::string RowName(int i) const;
  // The rows without the volume back-off (what the certificate checks).
  void EvaluateCertified(ocp::ConstVectorRef x, ocp::ConstVectorRef u,
                         ocp::VectorRef g) const;
  // Bounds the certificate checks: lower()/upper() without the back-off
  // (VtolRowBackoff; a refined landing overshot n_z by 0.012 between the
  // collocation points without it).
  const Eigen::VectorXd& certified_lower() const { return certified_lower_; }
  const Eigen::VectorXd& certified_upper() const { return certified_upper_; }

 private:
  template <class S, class X, class U, class G>
  void Eval(const X& x, const U& u, G& g, bool backoff = true) const;

  std::shared_ptr<const models::TiltwingModel> model_;
  models::TiltwingLimits limits_;
  VtolProcedureVolume volume_;
  VtolVolumeShape shape_;
  VtolPhaseRows rows_;
  int size_ = 0;
  Eigen::VectorXd lower_, upper_;
  Eigen::VectorXd certified_lower_, certified_upper_;
};

// Running cost: the electric power P_el (W), so the phase cost is the
// electric energy in J, plus rate_weight_w * sum_i (rate_i / rate_scale_i)^2
// on the actuator rates (the controls). Without that term a coarse
// Hermite-Simpson mesh lets the rates alternate between mesh points and
// midpoints (the rotor spin-up torque and I_P dw/dt in P_el are linear in
// them), which the quadrature rewards and no flight reproduces. Likewise
// body_rate_weight_w * sum (p, q, r / 0.2 rad/s)^2: the lateral states cost
// next to no energy, and on a coarse mesh they otherwise swing between the
// Table 4 bounds from node to node.
class TiltwingElectricPower final : public ocp::RunningCost,
                                    public ocp::ReverseRunningCost {
 public:
  explicit TiltwingElectricPower(
      std::shared_ptr<const models::TiltwingModel> model,
      double rate_weight_w = 0.0, Eigen::VectorXd rate_scale = {},
      double body_rate_weight_w = 0.0)
      : model_(std::move(model)),
        rate_weight_w_(rate_weight_w),
        rate_scale_(std::move(rate_scale)),
        body_rate_weight_w_(body_rate_weight_w) {}
  double Evaluate(ocp::ConstVectorRef x, ocp::ConstVectorRef u,
                  ocp::ConstVectorRef p) const override;
  ocp::Ad1 Evaluate(const ocp::Ad1Vector& x, const ocp::Ad1Vector& u,
                    const ocp::Ad1Vector& p) const override;
  ocp::Ad2 Evaluate(const ocp::Ad2Vector& x, const ocp::Ad2Vector& u,
                    const ocp::Ad2Vector& p) const override;
  ocp::Rev EvaluateReverse(const ocp::RevVector& x, const ocp::RevVector& u,
                           const ocp::RevVector& p) const override;

 private:
  template <class S, class X, class U>
  S Eval(const X& x, const U& u) const;
  std::shared_ptr<const models::TiltwingModel> model_;
  double rate_weight_w_;
  Eigen::VectorXd rate_scale_;
  double body_rate_weight_w_;
};

}  // namespace vertiplan::missions
