#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "solver/transcription/collocation_mesh.h"
#include "solver/transcription/collocation_problem.h"
#include "solver/transcription/collocation_scheme.h"
#include "solver/transcription/collocation_solution.h"

namespace vertiplan::transcription {

// Direct collocation of a multi-phase problem on a mesh: the NLP
//   min J(v)  s.t.  g_l <= g(v) <= g_u,  v_l <= v <= v_u
// with its exact sparse Jacobian and the exact sparse (lower-triangle) Hessian
// of the Lagrangian. Per-node derivatives come from forward-mode AD (Ad1, Ad2);
// their sparsity is probed once in Setup at random points, the NLP sparsity is
// assembled once from it and reused by every evaluation.
//
// Variables, phase after phase: [duration, z_0, z_1, ...] with z_j = [x_j; u_j]
// on each grid point j. Constraints, phase after phase: defects (interval by
// interval, block by block, nx rows each), path constraints (point by point);
// then the state linkages, then the duration rows.
class Collocation {
 public:
  // How HessianValues gets each point's second derivatives. kNestedAd: Ad2,
  // exact. kDifferencedGradient: forward differences of the exact (Ad1)
  // gradient of the point's Lagrangian term: one Ad1 evaluation per
  // variable of the point, each carrying derivatives only for the lower
  // triangle (n (n + 1) / 2 directions in all; symmetry gives the rest), for
  // models whose Ad2 evaluation costs far more (relative error about 1e-7).
  // Models must size their constants' derivatives from the inputs'.
  enum class HessianMode { kNestedAd, kDifferencedGradient };
  void set_hessian_mode(HessianMode mode) { hessian_mode_ = mode; }
  HessianMode hessian_mode() const { return hessian_mode_; }
  // Whatever the mode: exact second derivatives by forward-over-reverse
  // where a phase's node functions can be taped (NodeFunctions::
  // WeightedHessian: one recording per point and one tangent sweep per
  // four Hessian columns, cheaper than either mode above); the mode
  // elsewhere.
  void set_reverse_hessian(bool on) { reverse_hessian_ = on; }
  bool reverse_hessian() const { return reverse_hessian_; }

  // The problem must outlive this object.
  std::string Setup(const CollocationProblem& problem,
                    const std::vector<PhaseMesh>& meshes,
                    CollocationScheme scheme);

  CollocationScheme scheme() const { return scheme_; }
  const std::vector<PhaseMesh>& meshes() const { return meshes_; }
  int num_variables() const { return num_vars_; }
  int num_constraints() const { return num_cons_; }
  int jacobian_nnz() const { return static_cast<int>(jac_rows_.size()); }
  int hessian_nnz() const { return static_cast<int>(hess_rows_.size()); }
  int num_points(int p) const { return layout_[p].points; }
  int duration_index(int p) const { return layout_[p].var0; }
  int point_index(int p, int j) const {
    return layout_[p].var0 + 1 + j * layout_[p].nz;
  }
  int defect_row(int p, int k, int block) const;
  int path_row(int p, int j) const {
    return layout_[p].path0 + j * layout_[p].ng;
  }
  int linkage_row(int l) const {
    return link_row_[l];
  }  // first row of linkage l
  int duration_row(int r) const { return dur0_ + r; }
  // Grid positions of phase p in [0, 1].
  const std::vector<double>& tau(int p) const { return layout_[p].tau; }

  void Bounds(Eigen::VectorXd& v_lower, Eigen::VectorXd& v_upper,
              Eigen::VectorXd& g_lower, Eigen::VectorXd& g_upper) const;
  // Typical magnitudes of each variable and each constraint, and of the
  // objective.
  void Scales(Eigen::VectorXd& v_scale, Eigen::VectorXd& g_scale) const;

  double Objective(const double* v);
  void Gradient(const double* v, double* grad);
  void Constraints(const double* v, double* g);
  void JacobianStructure(int* rows, int* cols) const;
  void JacobianValues(const double* v, double* values);
  void HessianStructure(int* rows, int* cols) const;
  void HessianValues(const double* v, double obj_factor, const double* lambda,
                     double* values);

  // Guess given per phase as a function of s in [0, 1] and a duration.
  using GuessFunction =
      std::function<void(int phase, double s, Eigen::Ref<Eigen::VectorXd> x,
                         Eigen::Ref<Eigen::VectorXd> u)>;
  Eigen::VectorXd Pack(const std::vector<double>& durations,
                       const GuessFunction& guess) const;
  Eigen::VectorXd Pack(const CollocationSolution& solution) const;
  CollocationSolution Unpack(const double* v) const;

 private:
  struct PhaseLayout {
    int nx = 0, nu = 0, nz = 0, ng = 0, nf = 0;
    int intervals = 0, points = 0;
    int var0 = 0, defect0 = 0, path0 = 0;
    std::vector<double> tau;
    std::vector<double>
        weight;  // quadrature weight of each point (times duration = dt)
    // Per point: defect rows (first row of the nx block) and coefficient
    // h*beta.
    std::vector<std::vector<std::pair<int, double>>> node_terms;
    std::vector<std::vector<int>>
        jac_by_output;  // z columns each output depends on
    std::vector<std::pair<int, int>>
        hess_pattern;                // (a, b), a >= b, union over outputs
    std::vector<int> cross_pattern;  // z columns of f and L
    std::vector<int> hess_columns;   // z columns in hess_pattern
    // Cache of node values F (nf x points) and Jacobians (nf x nz*points).
    Eigen::MatrixXd F, J;
    Eigen::VectorXd z, out;       // scratch of the double evaluations
    ocp::Ad1Vector ad_z, ad_out;  // scratch of the differenced Hessian
  };

  template <class Sink>
  void WalkJacobian(Sink&& sink) const;
  template <class Sink>
  void WalkHessian(const double* v, double obj_factor, const double* lambda,
                   bool compute, Sink&& sink);
  void EnsureValues(const double* v);
  void EnsureJacobians(const double* v);
  void ProbeSparsity(PhaseLayout& lay, const NodeFunctions& fn) const;
  // hz_ = sum_k w_k d2 out_k / dz2 at point j of a phase, by differences.
  void DifferencedHessian(PhaseLayout& lay, const NodeFunctions& fn,
                          const double* z, int j,
                          const Eigen::Ref<const Eigen::VectorXd>& w);

  const CollocationProblem* problem_ = nullptr;
  std::vector<PhaseMesh> meshes_;
  CollocationScheme scheme_ = CollocationScheme::kHermiteSimpson;
  HessianMode hessian_mode_ = HessianMode::kNestedAd;
  bool reverse_hessian_ = false;
  std::vector<PhaseLayout> layout_;
  int num_vars_ = 0, num_cons_ = 0, dur0_ = 0;
  std::vector<int> link_row_;
  std::vector<int> jac_rows_, jac_cols_, jac_pos_;
  std::vector<int> hess_rows_, hess_cols_, hess_pos_;
  Eigen::VectorXd cached_v_;
  bool values_valid_ = false, jac_valid_ = false;
  // Scratch, sized in Setup.
  Eigen::VectorXd weights_, cross_weights_;
  Eigen::MatrixXd hz_, hk_;
  Eigen::VectorXd g0_, ga_;
};

}  // namespace vertiplan::transcription
