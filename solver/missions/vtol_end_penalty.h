#pragma once

#include <vector>

#include "solver/missions/vtol_phase.h"
#include "solver/transcription/collocation_functions.h"

namespace vertiplan::missions {

// weight * sum_i (violation_i / scale_i)^2 over the targets, on the final
// state of e = [x0; xf; duration]. C1 (the squared distance to an interval);
// the paper's "end conditions as soft penalties" for a phase solved alone.
class VtolEndPenalty final : public transcription::EndpointFunction {
 public:
  VtolEndPenalty(int num_states, std::vector<VtolEndTarget> targets,
                 double weight)
      : nx_(num_states), targets_(std::move(targets)), weight_(weight) {}
  int num_states() const override { return nx_; }
  double Evaluate(const Eigen::VectorXd& e) const override;
  ocp::Ad1 Evaluate(const ocp::Ad1Vector& e) const override;
  ocp::Ad2 Evaluate(const ocp::Ad2Vector& e) const override;

  // Largest violation / scale at final state xf (0 when all are met).
  double MaxScaledViolation(const Eigen::VectorXd& xf) const;

 private:
  template <class S>
  S Eval(const Eigen::Matrix<S, -1, 1>& e) const;
  int nx_;
  std::vector<VtolEndTarget> targets_;
  double weight_;
};

}  // namespace vertiplan::missions
