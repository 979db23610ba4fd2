#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "solver/ocp/dynamics_model.h"

namespace vertiplan::transcription {

// Inequalities h(x) <= 0 to hold on the whole interval, not only at nodes.
// Their violation enters the discretisation as the integral of
// max(h(x), 0)^2 (eqs. 39-40 of the landing paper), integrated beside the
// dynamics so that it has the same variational (sensitivity) linearisation.
class ContinuousConstraint {
 public:
  virtual ~ContinuousConstraint() = default;
  virtual int size() const = 0;
  // h (size()) and its Jacobian H (size() x nx), both pre-sized.
  virtual void Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x,
                        Eigen::Ref<Eigen::VectorXd> h,
                        Eigen::Ref<Eigen::MatrixXd> H) const = 0;
  // h alone (the flow needs no Jacobian).
  virtual void Value(const Eigen::Ref<const Eigen::VectorXd>& x,
                     Eigen::Ref<Eigen::VectorXd> h) const = 0;
};

// lower_i <= x[index_i] <= upper_i as 2 rows per entry: (lower - x) / scale,
// (x - upper) / scale (scale: all ones when empty). An infinite bound gives
// a row that never becomes positive.
class StateBoxConstraint final : public ContinuousConstraint {
 public:
  StateBoxConstraint(std::vector<int> index, Eigen::VectorXd lower,
                     Eigen::VectorXd upper, Eigen::VectorXd scale = {});
  int size() const override { return 2 * static_cast<int>(index_.size()); }
  void Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x,
                Eigen::Ref<Eigen::VectorXd> h,
                Eigen::Ref<Eigen::MatrixXd> H) const override;
  void Value(const Eigen::Ref<const Eigen::VectorXd>& x,
             Eigen::Ref<Eigen::VectorXd> h) const override;
  // Added to every row: states within `margin` (scaled) of a bound already
  // count as violating (the eVTOL SCP's rows need a gradient on a bound).
  void set_margin(double margin) { margin_ = margin; }

 private:
  std::vector<int> index_;
  Eigen::VectorXd lower_, upper_, inv_scale_;
  double margin_ = 0.0;
};

// One subinterval's first-order-hold discretisation about a reference
// (xbar_k, ubar_k, ubar_k+1, sbar_k), eq. (31):
//   x_k+1 ~ A x_k + Bm u_k + Bp u_k+1 + z s_k + w,
// and of the continuous-time constraint integrals, eq. (41):
//   y ~ Ac x_k + Bcm u_k + Bcp u_k+1 + zc s_k + wc.
struct FohInterval {
  Eigen::MatrixXd A, Bm, Bp;
  Eigen::VectorXd z, w;
  Eigen::VectorXd x_end;  // the reference propagated to tau = 1
  Eigen::MatrixXd Ac, Bcm, Bcp;
  Eigen::VectorXd zc, wc;
  Eigen::VectorXd y_end;  // integral of max(h, 0)^2 along the reference
};

// Which storage the propagation kernel uses. kAuto: fixed-size Eigen
// matrices when (nx, nu) is a compiled-in size (13, 4: RCAM), otherwise
// dynamic; kDynamic: always dynamic (the generic path, kept as the
// benchmark's baseline and for any model size).
enum class FohStorage { kAuto, kDynamic };

namespace detail {
class FohKernel;
}  // namespace detail

// Exact (up to the integrator) FOH discretisation of xdot = f(x, u, p) on a
// subinterval of length s in normalised time tau in [0, 1] (time-interval
// dilation, eqs. 28-29): u(tau) = (1 - tau) u_k + tau u_k+1,
// dx/dtau = s f. The variational equations
//   dPhi/dtau = s A Phi,  dBm/dtau = s (A Bm + B (1 - tau)),
//   dBp/dtau = s (A Bp + B tau),  dz/dtau = s A z + f
// are integrated together with the state by classical Runge-Kutta with a
// fixed number of substeps. Columns of A that the model's Jacobian pattern
// declares zero (RCAM: the positions) are skipped in the products.
// Workspaces are sized at construction; Discretize and Propagate do not
// allocate once *out / *x_end are sized. One object per thread.
class FohDiscretizer {
 public:
  FohDiscretizer(const ocp::DynamicsModel& model, Eigen::VectorXd parameters,
                 int substeps, const ContinuousConstraint* continuous = nullptr,
                 FohStorage storage = FohStorage::kAuto);
  ~FohDiscretizer();
  FohDiscretizer(FohDiscretizer&&) noexcept;
  FohDiscretizer& operator=(FohDiscretizer&&) noexcept;

  int nx() const { return nx_; }
  int nu() const { return nu_; }
  int nh() const { return nh_; }
  int substeps() const { return substeps_; }
  void set_substeps(int n) { substeps_ = n < 1 ? 1 : n; }
  // True when the fixed-size kernel is in use.
  bool fixed_size() const { return fixed_; }

  // Sizes *out on first use; later calls reuse its storage.
  void Discretize(const Eigen::VectorXd& xk, const Eigen::VectorXd& uk,
                  const Eigen::VectorXd& uk1, double s, FohInterval* out);
  // The nonlinear flow only: x(1) and (if nh > 0 and y != nullptr) the
  // constraint-violation integrals.
  void Propagate(const Eigen::VectorXd& xk, const Eigen::VectorXd& uk,
                 const Eigen::VectorXd& uk1, double s, Eigen::VectorXd* x_end,
                 Eigen::VectorXd* y_end = nullptr);

 private:
  int nx_, nu_, nh_, substeps_;
  bool fixed_ = false;
  std::unique_ptr<detail::FohKernel> kernel_;
};

}  // namespace vertiplan::transcription
