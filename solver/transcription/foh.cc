#include "solver/transcription/foh.h"

#include <utility>

#include "solver/transcription/foh_kernel.h"

namespace vertiplan::transcription {

StateBoxConstraint::StateBoxConstraint(std::vector<int> index,
                                       Eigen::VectorXd lower,
                                       Eigen::VectorXd upper,
                                       Eigen::VectorXd scale)
    : index_(std::move(index)),
      lower_(std::move(lower)),
      upper_(std::move(upper)) {
  inv_scale_ = scale.size() == 0
                   ? Eigen::VectorXd::Ones(static_cast<int>(index_.size()))
                   : Eigen::VectorXd(scale.cwiseInverse());
}

void StateBoxConstraint::Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x,
                                  Eigen::Ref<Eigen::VectorXd> h,
                                  Eigen::Ref<Eigen::MatrixXd> H) const {
  H.setZero();
  for (size_t i = 0; i < index_.size(); ++i) {
    const int j = index_[i];
    const double c = inv_scale_[i];
    h[2 * i] = (lower_[i] - x[j]) * c + margin_;
    h[2 * i + 1] = (x[j] - upper_[i]) * c + margin_;
    H(2 * i, j) = -c;
    H(2 * i + 1, j) = c;
  }
}

void StateBoxConstraint::Value(const Eigen::Ref<const Eigen::VectorXd>& x,
                               Eigen::Ref<Eigen::VectorXd> h) const {
  for (size_t i = 0; i < index_.size(); ++i) {
    const int j = index_[i];
    const double c = inv_scale_[i];
    h[2 * i] = (lower_[i] - x[j]) * c + margin_;
    h[2 * i + 1] = (x[j] - upper_[i]) * c + margin_;
  }
}

FohDiscretizer::FohDiscretizer(const ocp::DynamicsModel& model,
                               Eigen::VectorXd parameters, int substeps,
                               const ContinuousConstraint* continuous,
                               FohStorage storage)
    : nx_(model.num_states()),
      nu_(model.num_controls()),
      nh_(continuous ? continuous->size() : 0),
      substeps_(substeps < 1 ? 1 : substeps) {
  kernel_ = detail::MakeFohKernel(model, std::move(parameters), continuous,
                                  storage == FohStorage::kAuto, &fixed_);
}

FohDiscretizer::~FohDiscretizer() = default;
FohDiscretizer::FohDiscretizer(FohDiscretizer&&) noexcept = default;
FohDiscretizer& FohDiscretizer::operator=(FohDiscretizer&&) noexcept = default;

void FohDiscretizer::Discretize(const Eigen::VectorXd& xk,
                                const Eigen::VectorXd& uk,
                                const Eigen::VectorXd& uk1, double s,
                                FohInterval* out) {
  kernel_->Discretize(xk, uk, uk1, s, substeps_, out);
}

void FohDiscretizer::Propagate(const Eigen::VectorXd& xk,
                               const Eigen::VectorXd& uk,
                               const Eigen::VectorXd& uk1, double s,
                               Eigen::VectorXd* x_end, Eigen::VectorXd* y_end) {
  kernel_->Propagate(xk, uk, uk1, s, substeps_, x_end, y_end);
}

}  // namespace vertiplan::transcription
