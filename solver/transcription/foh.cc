#include "solver/transcription/foh.h"

#include <utility>

namespace vertiplan::transcription {

StateBoxConstraint::StateBoxConstraint(std::vector<int> index,
                                       Eigen::VectorXd lower,
                                       Eigen::VectorXd upper)
    : index_(std::move(index)),
      lower_(std::move(lower)),
      upper_(std::move(upper)) {}

void StateBoxConstraint::Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x,
                                  Eigen::Ref<Eigen::VectorXd> h,
                                  Eigen::Ref<Eigen::MatrixXd> H) const {
  H.setZero();
  for (size_t i = 0; i < index_.size(); ++i) {
    const int j = index_[i];
    h[2 * i] = lower_[i] - x[j];
    h[2 * i + 1] = x[j] - upper_[i];
    H(2 * i, j) = -1.0;
    H(2 * i + 1, j) = 1.0;
  }
}

FohDiscretizer::FohDiscretizer(const ocp::DynamicsModel& model,
                               Eigen::VectorXd parameters, int substeps,
                               const ContinuousConstraint* continuous)
    : model_(&model),
      params_(std::move(parameters)),
      substeps_(substeps < 1 ? 1 : substeps),
      ct_(continuous),
      nx_(model.num_states()),
      nu_(model.num_controls()),
      nh_(continuous ? continuous->size() : 0) {
  cols_ = 1 + nx_ + 2 * nu_ + 1;
  for (auto* m : {&Z_, &Zs_, &K_, &Kacc_}) m->setZero(nx_, cols_);
  for (auto* m : {&Y_, &Ys_, &KY_, &KYacc_}) m->setZero(nh_, cols_);
  u_.setZero(nu_);
  f_.setZero(nx_);
  h_.setZero(nh_);
  q_.setZero(nh_);
  Am_.setZero(nx_, nx_);
  Bm_.setZero(nx_, nu_);
  H_.setZero(nh_, nx_);
  G_.setZero(nh_, nx_);
}

// Derivative of the packed state. Without the variational part only column 0
// (and of Y) is meaningful.
void FohDiscretizer::Rhs(double tau, double s, const Eigen::MatrixXd& Z,
                         const Eigen::MatrixXd& Y, bool variational,
                         Eigen::MatrixXd& dZ, Eigen::MatrixXd& dY) {
  u_ = (1.0 - tau) * (*uk_) + tau * (*uk1_);
  const auto x = Z.col(0);
  if (variational) {
    model_->Linearize(x, u_, params_, f_, Am_, Bm_);
    const int nv = cols_ - 1;
    dZ.rightCols(nv).noalias() = s * Am_ * Z.rightCols(nv);
    dZ.middleCols(1 + nx_, nu_) += (s * (1.0 - tau)) * Bm_;
    dZ.middleCols(1 + nx_ + nu_, nu_) += (s * tau) * Bm_;
    dZ.col(cols_ - 1) += f_;
  } else {
    model_->Evaluate(x, u_, params_, f_);
  }
  dZ.col(0) = s * f_;
  if (nh_ == 0) return;
  ct_->Evaluate(x, h_, H_);
  for (int i = 0; i < nh_; ++i) {
    const double m = h_[i] > 0.0 ? h_[i] : 0.0;
    q_[i] = m * m;
    G_.row(i) = (2.0 * m) * H_.row(i);
  }
  dY.col(0) = s * q_;
  if (variational) {
    const int nv = cols_ - 1;
    dY.rightCols(nv).noalias() = s * G_ * Z.rightCols(nv);
    dY.col(cols_ - 1) += q_;
  }
}

void FohDiscretizer::Discretize(const Eigen::VectorXd& xk,
                                const Eigen::VectorXd& uk,
                                const Eigen::VectorXd& uk1, double s,
                                FohInterval* out) {
  uk_ = &uk;
  uk1_ = &uk1;
  Z_.setZero();
  Z_.col(0) = xk;
  Z_.middleCols(1, nx_).setIdentity();
  Y_.setZero();
  const double h = 1.0 / substeps_;
  for (int n = 0; n < substeps_; ++n) {
    const double t0 = n * h;
    Rhs(t0, s, Z_, Y_, true, K_, KY_);
    Kacc_ = K_;
    KYacc_ = KY_;
    Zs_ = Z_ + (0.5 * h) * K_;
    Ys_ = Y_ + (0.5 * h) * KY_;
    Rhs(t0 + 0.5 * h, s, Zs_, Ys_, true, K_, KY_);
    Kacc_ += 2.0 * K_;
    KYacc_ += 2.0 * KY_;
    Zs_ = Z_ + (0.5 * h) * K_;
    Ys_ = Y_ + (0.5 * h) * KY_;
    Rhs(t0 + 0.5 * h, s, Zs_, Ys_, true, K_, KY_);
    Kacc_ += 2.0 * K_;
    KYacc_ += 2.0 * KY_;
    Zs_ = Z_ + h * K_;
    Ys_ = Y_ + h * KY_;
    Rhs(t0 + h, s, Zs_, Ys_, true, K_, KY_);
    Kacc_ += K_;
    KYacc_ += KY_;
    Z_ += (h / 6.0) * Kacc_;
    Y_ += (h / 6.0) * KYacc_;
  }
  FohInterval& o = *out;
  o.x_end = Z_.col(0);
  o.A = Z_.middleCols(1, nx_);
  o.Bm = Z_.middleCols(1 + nx_, nu_);
  o.Bp = Z_.middleCols(1 + nx_ + nu_, nu_);
  o.z = Z_.col(cols_ - 1);
  o.w = o.x_end;
  o.w.noalias() -= o.A * xk;
  o.w.noalias() -= o.Bm * uk;
  o.w.noalias() -= o.Bp * uk1;
  o.w -= s * o.z;
  o.y_end = Y_.col(0);
  o.Ac = Y_.middleCols(1, nx_);
  o.Bcm = Y_.middleCols(1 + nx_, nu_);
  o.Bcp = Y_.middleCols(1 + nx_ + nu_, nu_);
  o.zc = Y_.col(cols_ - 1);
  o.wc = o.y_end;
  o.wc.noalias() -= o.Ac * xk;
  o.wc.noalias() -= o.Bcm * uk;
  o.wc.noalias() -= o.Bcp * uk1;
  o.wc -= s * o.zc;
}

void FohDiscretizer::Propagate(const Eigen::VectorXd& xk,
                               const Eigen::VectorXd& uk,
                               const Eigen::VectorXd& uk1, double s,
                               Eigen::VectorXd* x_end, Eigen::VectorXd* y_end) {
  uk_ = &uk;
  uk1_ = &uk1;
  // Only column 0 is used; the packed matrices keep the code single-path.
  Z_.col(0) = xk;
  Y_.col(0).setZero();
  const double h = 1.0 / substeps_;
  for (int n = 0; n < substeps_; ++n) {
    const double t0 = n * h;
    Rhs(t0, s, Z_, Y_, false, K_, KY_);
    Kacc_.col(0) = K_.col(0);
    KYacc_.col(0) = KY_.col(0);
    Zs_.col(0) = Z_.col(0) + (0.5 * h) * K_.col(0);
    Ys_.col(0) = Y_.col(0) + (0.5 * h) * KY_.col(0);
    Rhs(t0 + 0.5 * h, s, Zs_, Ys_, false, K_, KY_);
    Kacc_.col(0) += 2.0 * K_.col(0);
    KYacc_.col(0) += 2.0 * KY_.col(0);
    Zs_.col(0) = Z_.col(0) + (0.5 * h) * K_.col(0);
    Ys_.col(0) = Y_.col(0) + (0.5 * h) * KY_.col(0);
    Rhs(t0 + 0.5 * h, s, Zs_, Ys_, false, K_, KY_);
    Kacc_.col(0) += 2.0 * K_.col(0);
    KYacc_.col(0) += 2.0 * KY_.col(0);
    Zs_.col(0) = Z_.col(0) + h * K_.col(0);
    Ys_.col(0) = Y_.col(0) + h * KY_.col(0);
    Rhs(t0 + h, s, Zs_, Ys_, false, K_, KY_);
    Kacc_.col(0) += K_.col(0);
    KYacc_.col(0) += KY_.col(0);
    Z_.col(0) += (h / 6.0) * Kacc_.col(0);
    Y_.col(0) += (h / 6.0) * KYacc_.col(0);
  }
  *x_end = Z_.col(0);
  if (y_end && nh_ > 0) *y_end = Y_.col(0);
}

}  // namespace vertiplan::transcription
