#pragma once

#include <Eigen/Dense>
#include <string>
#include <string_view>
#include <vector>

#include "solver/ocp/multi_phase_problem.h"
#include "solver/ocp/trajectory.h"
#include "solver/transcription/entry_sink.h"
#include "solver/transcription/mesh.h"
#include "solver/transcription/variable_layout.h"

namespace vertiplan::transcription {

// A problem plus a mesh as decision variables (states and controls at the
// nodes, one duration per phase; physical time t = t0 + sigma tau) and
// dynamics defects per node interval, d = 0 when the dynamics hold. Controls
// are piecewise linear between nodes. The cost integral uses the trapezoid
// rule on the nodes. The problem must outlive the transcription.
class Transcription {
 public:
  Transcription(const ocp::MultiPhaseProblem& problem, const Mesh& mesh);
  virtual ~Transcription() = default;

  virtual std::string_view name() const = 0;
  // Empty when problem and mesh agree; otherwise the rule broken.
  std::string Validate() const;

  const ocp::MultiPhaseProblem& problem() const { return *problem_; }
  const Mesh& mesh() const { return mesh_; }
  const VariableLayout& layout() const { return layout_; }
  int num_variables() const { return layout_.size(); }
  int num_defects() const { return num_defects_; }
  // First row of the nx defects of interval i (1..N-1) of phase p.
  int defect_row(int p, int i) const {
    return defect_offset_[p] + (i - 1) * layout_.nx(p);
  }
  // Characteristic magnitude of every variable (from the phase scales).
  const Eigen::VectorXd& variable_scale() const { return scale_; }
  // Trapezoid quadrature weights on tau in [0, 1] of phase p.
  const Eigen::VectorXd& weights(int p) const { return weights_[p]; }

  // Evaluates and caches what the linearised defects need at z.
  virtual void Linearize(const Eigen::VectorXd& z) = 0;
  // The defects linearised about the cached point zbar, as rows
  // row_offset + defect_row(p, i) + j: emits the coefficients (fixed order
  // and pattern, zeros included) and writes rhs so that sum coeff * z = rhs
  // is the linearised d = 0.
  virtual void EmitLinearizedDefects(const Eigen::VectorXd& zbar,
                                     int row_offset, EntrySink& sink,
                                     Eigen::Ref<Eigen::VectorXd> rhs) const = 0;
  // Nonlinear defects at z (size num_defects()).
  virtual void Defects(const Eigen::VectorXd& z,
                       Eigen::Ref<Eigen::VectorXd> d) const = 0;

  // Continuous-time path constraint rows (one per interval, 0 if the
  // transcription has none): linearised  sum coeff * z <= rhs  (emitted as
  // for the defects, rows row_offset + path_row(p, i)), and the nonlinear
  // row values (<= 0 when satisfied) at z.
  virtual int num_path_rows() const { return 0; }
  virtual void EmitLinearizedPathRows(const Eigen::VectorXd& zbar,
                                      int row_offset, EntrySink& sink,
                                      Eigen::Ref<Eigen::VectorXd> rhs) const {}
  virtual void PathRows(const Eigen::VectorXd& z,
                        Eigen::Ref<Eigen::VectorXd> g) const {}
  // Defects(z, d) and PathRows(z, g) in one call (a shooting
  // transcription propagates once for both).
  virtual void DefectsAndPathRows(const Eigen::VectorXd& z,
                                  Eigen::Ref<Eigen::VectorXd> d,
                                  Eigen::Ref<Eigen::VectorXd> g) const {
    Defects(z, d);
    if (num_path_rows() > 0) PathRows(z, g);
  }

  // A candidate's DefectsAndPathRows(z, d, g), with its linearisation held
  // back: AcceptCandidate() then makes z the cached point, as Linearize(z)
  // would, and until then the Emit* functions use the previous one. A
  // shooting transcription gets both from one propagation, so that an
  // accepted candidate is not propagated twice. The default evaluates now
  // and linearises on acceptance.
  virtual void EvaluateCandidate(const Eigen::VectorXd& z,
                                 Eigen::Ref<Eigen::VectorXd> d,
                                 Eigen::Ref<Eigen::VectorXd> g) {
    DefectsAndPathRows(z, d, g);
    candidate_ = z;
  }
  virtual void AcceptCandidate() { Linearize(candidate_); }
  // Integral over tau in [0, 1] of the running cost of phase p (0 without).
  double RunningIntegral(const Eigen::VectorXd& z, int p) const;
  // Cost = sum_p sigma_p * RunningIntegral(p) + Mayer terms.
  double Cost(const Eigen::VectorXd& z) const;

  ocp::Trajectory ToTrajectory(const Eigen::VectorXd& z) const;
  // Samples a trajectory (any mesh) at this mesh; durations are taken over.
  Eigen::VectorXd FromTrajectory(const ocp::Trajectory& trajectory) const;

 protected:
  const ocp::MultiPhaseProblem* problem_;
  Mesh mesh_;
  VariableLayout layout_;
  int num_defects_ = 0;
  std::vector<int> defect_offset_;
  Eigen::VectorXd scale_;
  std::vector<Eigen::VectorXd> weights_;
  std::vector<Eigen::MatrixXi> pattern_A_, pattern_B_;

 private:
  Eigen::VectorXd candidate_;  // EvaluateCandidate()'s point (default)
};

}  // namespace vertiplan::transcription
