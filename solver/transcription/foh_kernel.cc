#include "solver/transcription/foh_kernel.h"

#include <utility>

namespace vertiplan::transcription::detail {
namespace {

constexpr int kDyn = Eigen::Dynamic;

// NX, NU: state and control sizes (both fixed, or both dynamic). LEAD: the
// leading columns of A that the Jacobian pattern declares zero (fixed
// kernels only; dynamic kernels read it at run time). Those states do not
// feed back (RCAM: the positions), so their columns of Phi stay unit
// vectors and are not integrated: the packed variational state is
// Z = [x | Phi(:, LEAD:) | Bm | Bp | z], and Y = [y | Yx(:, LEAD:) | Ym | Yp
// | Yz | Yx(:, :LEAD)] for the constraint integrals.
template <int NX, int NU, int LEAD>
class Kernel final : public FohKernel {
  static constexpr bool kFixed = NX != kDyn && NU != kDyn;
  static constexpr int kNa = kFixed ? NX - LEAD : kDyn;
  static constexpr int kNc = kFixed ? 2 + kNa + 2 * NU : kDyn;
  static constexpr int kNv = kFixed ? kNc - 1 : kDyn;
  using MatZ = Eigen::Matrix<double, NX, kNc>;
  using MatY = Eigen::Matrix<double, kDyn, kFixed ? kNc + LEAD : kDyn>;
  using MatA = Eigen::Matrix<double, NX, NX>;
  using MatB = Eigen::Matrix<double, NX, NU>;
  using MatH = Eigen::Matrix<double, kDyn, NX>;
  using VecX = Eigen::Matrix<double, NX, 1>;
  using VecU = Eigen::Matrix<double, NU, 1>;

 public:
  Kernel(const ocp::DynamicsModel& model, Eigen::VectorXd params,
         const ContinuousConstraint* ct, int lead)
      : model_(&model),
        params_(std::move(params)),
        ct_(ct),
        nx_(model.num_states()),
        nu_(model.num_controls()),
        nh_(ct ? ct->size() : 0),
        lead_(kFixed ? LEAD : lead),
        na_(nx_ - lead_),
        nc_(2 + na_ + 2 * nu_) {
    for (auto* m : {&Z_, &Zs_, &K_, &Kacc_}) m->setZero(nx_, nc_);
    for (auto* m : {&Y_, &KY_, &KYacc_}) m->setZero(nh_, nc_ + lead_);
    for (auto* v : {&x_, &xs_, &k_, &kacc_, &f_}) v->setZero(nx_);
    for (auto* v : {&y_, &ys_, &ky_, &kyacc_, &h_, &q_}) v->setZero(nh_);
    uk_.setZero(nu_);
    duk_.setZero(nu_);
    u_.setZero(nu_);
    A_.setZero(nx_, nx_);
    sA_.setZero(nx_, nx_);
    B_.setZero(nx_, nu_);
    H_.setZero(nh_, nx_);
    G_.setZero(nh_, nx_);
  }

  void Discretize(const Eigen::VectorXd& xk, const Eigen::VectorXd& uk,
                  const Eigen::VectorXd& uk1, double s, int substeps,
                  FohInterval* out) override {
    uk_ = uk;
    duk_ = uk1 - uk;
    Z_.setZero();
    Z_.col(0) = xk;
    Z_.middleCols(1, na_).bottomRows(na_).setIdentity();
    if (nh_ > 0) Y_.setZero();
    const double h = 1.0 / substeps;
    // The constraint integrals' derivative depends on Z alone, and is zero
    // at every stage where no row is violated (most of them): such stages
    // add nothing to Y, so their KY is neither cleared nor accumulated.
    bool violated = false;
    auto accumulate = [&](bool stage_violated, double weight) {
      if (!stage_violated) return;
      if (!violated) {
        KYacc_ = weight * KY_;
        violated = true;
      } else {
        KYacc_ += weight * KY_;
      }
    };
    for (int n = 0; n < substeps; ++n) {
      const double t0 = n * h;
      violated = false;
      accumulate(Rhs(t0, s, Z_, K_, KY_), 1.0);
      Kacc_ = K_;
      Zs_ = Z_ + (0.5 * h) * K_;
      accumulate(Rhs(t0 + 0.5 * h, s, Zs_, K_, KY_), 2.0);
      Kacc_ += 2.0 * K_;
      Zs_ = Z_ + (0.5 * h) * K_;
      accumulate(Rhs(t0 + 0.5 * h, s, Zs_, K_, KY_), 2.0);
      Kacc_ += 2.0 * K_;
      Zs_ = Z_ + h * K_;
      accumulate(Rhs(t0 + h, s, Zs_, K_, KY_), 1.0);
      Kacc_ += K_;
      Z_ += (h / 6.0) * Kacc_;
      if (violated) Y_ += (h / 6.0) * KYacc_;
    }
    FohInterval& o = *out;
    o.x_end = Z_.col(0);
    o.A.resize(nx_, nx_);
    o.A.leftCols(lead_).setIdentity();
    o.A.rightCols(na_) = Z_.middleCols(1, na_);
    o.Bm = Z_.middleCols(1 + na_, nu_);
    o.Bp = Z_.middleCols(1 + na_ + nu_, nu_);
    o.z = Z_.col(nc_ - 1);
    o.w = o.x_end;
    o.w.noalias() -= o.A * xk;
    o.w.noalias() -= o.Bm * uk;
    o.w.noalias() -= o.Bp * uk1;
    o.w -= s * o.z;
    if (nh_ == 0) {
      // Empty, but sized consistently with nh = 0.
      o.y_end.resize(0);
      o.Ac.resize(0, nx_);
      o.Bcm.resize(0, nu_);
      o.Bcp.resize(0, nu_);
      o.zc.resize(0);
      o.wc.resize(0);
      return;
    }
    o.y_end = Y_.col(0);
    o.Ac.resize(nh_, nx_);
    o.Ac.leftCols(lead_) = Y_.rightCols(lead_);
    o.Ac.rightCols(na_) = Y_.middleCols(1, na_);
    o.Bcm = Y_.middleCols(1 + na_, nu_);
    o.Bcp = Y_.middleCols(1 + na_ + nu_, nu_);
    o.zc = Y_.col(nc_ - 1);
    o.wc = o.y_end;
    o.wc.noalias() -= o.Ac * xk;
    o.wc.noalias() -= o.Bcm * uk;
    o.wc.noalias() -= o.Bcp * uk1;
    o.wc -= s * o.zc;
  }

  void Propagate(const Eigen::VectorXd& xk, const Eigen::VectorXd& uk,
                 const Eigen::VectorXd& uk1, double s, int substeps,
                 Eigen::VectorXd* x_end, Eigen::VectorXd* y_end) override {
    uk_ = uk;
    duk_ = uk1 - uk;
    x_ = xk;
    if (nh_ > 0) y_.setZero();
    const double h = 1.0 / substeps;
    for (int n = 0; n < substeps; ++n) {
      const double t0 = n * h;
      Flow(t0, s, x_, k_, ky_);
      kacc_ = k_;
      xs_ = x_ + (0.5 * h) * k_;
      if (nh_ > 0) kyacc_ = ky_;
      Flow(t0 + 0.5 * h, s, xs_, k_, ky_);
      kacc_ += 2.0 * k_;
      xs_ = x_ + (0.5 * h) * k_;
      if (nh_ > 0) kyacc_ += 2.0 * ky_;
      Flow(t0 + 0.5 * h, s, xs_, k_, ky_);
      kacc_ += 2.0 * k_;
      xs_ = x_ + h * k_;
      if (nh_ > 0) kyacc_ += 2.0 * ky_;
      Flow(t0 + h, s, xs_, k_, ky_);
      kacc_ += k_;
      x_ += (h / 6.0) * kacc_;
      if (nh_ > 0) {
        kyacc_ += ky_;
        y_ += (h / 6.0) * kyacc_;
      }
    }
    *x_end = x_;
    if (y_end && nh_ > 0) *y_end = y_;
  }

 private:
  // q = max(h, 0)^2 at x and, when some row is violated (the return value),
  // the gradient rows G; the Jacobian of h is evaluated only then.
  template <class V>
  bool Violation(const V& x) {
    ct_->Value(x, h_);
    bool any = false;
    for (int i = 0; i < nh_; ++i) {
      const double m = h_[i] > 0.0 ? h_[i] : 0.0;
      q_[i] = m * m;
      any = any || m > 0.0;
    }
    if (!any) return false;
    ct_->Evaluate(x, h_, H_);
    for (int i = 0; i < nh_; ++i) {
      const double m = h_[i] > 0.0 ? h_[i] : 0.0;
      G_.row(i) = (2.0 * m) * H_.row(i);
    }
    return true;
  }

  // Derivative of the packed variational state into dZ and, when a
  // constraint row is violated (the return value), of Y into dY.
  bool Rhs(double tau, double s, const MatZ& Z, MatZ& dZ, MatY& dY) {
    u_ = uk_ + tau * duk_;
    model_->Linearize(Z.col(0), u_, params_, f_, A_, B_);
    if constexpr (kFixed) {
      // Coefficient-based product: at these sizes it beats the blocked
      // GEMM path that a plain product takes.
      sA_.template rightCols<kNa>() = s * A_.template rightCols<kNa>();
      dZ.template rightCols<kNv>().noalias() =
          sA_.template rightCols<kNa>().lazyProduct(
              Z.template rightCols<kNv>().template bottomRows<kNa>());
      dZ.template middleCols<NU>(1 + kNa) += (s * (1.0 - tau)) * B_;
      dZ.template middleCols<NU>(1 + kNa + NU) += (s * tau) * B_;
    } else {
      const int nv = nc_ - 1;
      dZ.rightCols(nv).noalias() =
          s * A_.rightCols(na_) * Z.rightCols(nv).bottomRows(na_);
      dZ.middleCols(1 + na_, nu_) += (s * (1.0 - tau)) * B_;
      dZ.middleCols(1 + na_ + nu_, nu_) += (s * tau) * B_;
    }
    dZ.col(nc_ - 1) += f_;
    dZ.col(0) = s * f_;
    if (nh_ == 0) return false;
    // Rows with no violation have q = 0 and G = 0: their derivative is
    // zero, and most rows are inactive most of the time.
    if (!Violation(Z.col(0))) return false;
    dY.setZero();
    for (int i = 0; i < nh_; ++i) {
      if (q_[i] == 0.0) continue;
      dY(i, 0) = s * q_[i];
      dY.row(i).segment(1, nc_ - 1).noalias() =
          s * G_.row(i) * Z.rightCols(nc_ - 1);
      // Through the unit columns of Phi: d Yx(:, j) = s G e_j for j < LEAD.
      dY.row(i).tail(lead_) = s * G_.row(i).head(lead_);
      dY(i, nc_ - 1) += q_[i];
    }
    return true;
  }

  // The flow alone.
  void Flow(double tau, double s, const VecX& x, VecX& dx,
            Eigen::VectorXd& dy) {
    u_ = uk_ + tau * duk_;
    model_->Evaluate(x, u_, params_, f_);
    dx = s * f_;
    if (nh_ == 0) return;
    ct_->Value(x, h_);
    for (int i = 0; i < nh_; ++i) {
      const double m = h_[i] > 0.0 ? h_[i] : 0.0;
      dy[i] = s * (m * m);
    }
  }

  const ocp::DynamicsModel* model_;
  Eigen::VectorXd params_;
  const ContinuousConstraint* ct_;
  int nx_, nu_, nh_, lead_, na_, nc_;
  MatZ Z_, Zs_, K_, Kacc_;
  MatY Y_, KY_, KYacc_;
  VecX x_, xs_, k_, kacc_, f_;
  Eigen::VectorXd y_, ys_, ky_, kyacc_, h_, q_;
  VecU uk_, duk_, u_;
  MatA A_, sA_;
  MatB B_;
  MatH H_, G_;
};

// Leading columns of A that are structurally zero.
int LeadingZeroColumns(const ocp::DynamicsModel& model) {
  const int nx = model.num_states(), nu = model.num_controls();
  Eigen::MatrixXi pa = Eigen::MatrixXi::Ones(nx, nx),
                  pb = Eigen::MatrixXi::Ones(nx, nu);
  model.JacobianPattern(pa, pb);
  int lead = 0;
  while (lead < nx && (pa.col(lead).array() == 0).all()) ++lead;
  return lead;
}

}  // namespace

std::unique_ptr<FohKernel> MakeFohKernel(const ocp::DynamicsModel& model,
                                         Eigen::VectorXd parameters,
                                         const ContinuousConstraint* continuous,
                                         bool allow_fixed, bool* fixed) {
  const int lead = LeadingZeroColumns(model);
  *fixed = false;
  if (allow_fixed && model.num_states() == 13 && model.num_controls() == 4) {
    *fixed = true;
    if (lead >= 3) {
      return std::make_unique<Kernel<13, 4, 3>>(model, std::move(parameters),
                                                continuous, 3);
    }
    return std::make_unique<Kernel<13, 4, 0>>(model, std::move(parameters),
                                              continuous, 0);
  }
  // The eVTOL point mass (x, z, Vx, Vz; positions do not feed back).
  if (allow_fixed && model.num_states() == 4 && lead == 2) {
    if (model.num_controls() == 2) {
      *fixed = true;
      return std::make_unique<Kernel<4, 2, 2>>(model, std::move(parameters),
                                               continuous, 2);
    }
    if (model.num_controls() == 3) {
      *fixed = true;
      return std::make_unique<Kernel<4, 3, 2>>(model, std::move(parameters),
                                               continuous, 2);
    }
  }
  return std::make_unique<Kernel<kDyn, kDyn, kDyn>>(
      model, std::move(parameters), continuous, lead);
}

}  // namespace vertiplan::transcription::detail
