#include "solver/transcription/transcription.h"

namespace vertiplan::transcription {

Transcription::Transcription(const ocp::MultiPhaseProblem& problem,
                             const Mesh& mesh)
    : problem_(&problem), mesh_(mesh), layout_(problem, mesh) {
  const int np = problem.num_phases();
  scale_ = Eigen::VectorXd::Ones(layout_.size());
  for (int p = 0; p < np && p < mesh.num_phases(); ++p) {
    const ocp::Phase& ph = problem.phases[p];
    const int nx = layout_.nx(p), nu = layout_.nu(p), n = layout_.num_nodes(p);
    defect_offset_.push_back(num_defects_);
    num_defects_ += (n - 1) * nx;
    for (int k = 0; k < n; ++k) {
      if (ph.state_scale.size() == nx) {
        scale_.segment(layout_.state(p, k), nx) = ph.state_scale;
      }
      if (ph.control_scale.size() == nu) {
        scale_.segment(layout_.control(p, k), nu) = ph.control_scale;
      }
    }
    scale_[layout_.duration(p)] = ph.duration_scale;
    const Eigen::VectorXd& tau = mesh.tau[p];
    Eigen::VectorXd w = Eigen::VectorXd::Zero(n);
    for (int k = 1; k < n; ++k) {
      const double h = tau[k] - tau[k - 1];
      w[k - 1] += 0.5 * h;
      w[k] += 0.5 * h;
    }
    weights_.push_back(w);
    Eigen::MatrixXi pa(nx, nx), pb(nx, nu);
    ph.model->JacobianPattern(pa, pb);
    pattern_A_.push_back(pa);
    pattern_B_.push_back(pb);
  }
}

std::string Transcription::Validate() const {
  if (mesh_.num_phases() != problem_->num_phases()) {
    return "mesh: one tau vector per phase";
  }
  return mesh_.Validate();
}

double Transcription::RunningIntegral(const Eigen::VectorXd& z, int p) const {
  const ocp::Phase& ph = problem_->phases[p];
  if (!ph.running_cost) return 0.0;
  const int nx = layout_.nx(p), nu = layout_.nu(p);
  double sum = 0.0;
  for (int k = 0; k < layout_.num_nodes(p); ++k) {
    sum += weights_[p][k] *
           ph.running_cost->Evaluate(
               ocp::ConstVectorRef(z.segment(layout_.state(p, k), nx)),
               ocp::ConstVectorRef(z.segment(layout_.control(p, k), nu)),
               ocp::ConstVectorRef(ph.parameters));
  }
  return sum;
}

double Transcription::Cost(const Eigen::VectorXd& z) const {
  double j = 0.0;
  for (int p = 0; p < layout_.num_phases(); ++p) {
    const ocp::Phase& ph = problem_->phases[p];
    const double sigma = z[layout_.duration(p)];
    j += sigma * RunningIntegral(z, p);
    const int nx = layout_.nx(p);
    if (ph.mayer.final_state_weights.size() == nx) {
      j += ph.mayer.final_state_weights.dot(
          z.segment(layout_.state(p, layout_.num_nodes(p) - 1), nx));
    }
    j += ph.mayer.duration_weight * sigma;
  }
  return j;
}

ocp::Trajectory Transcription::ToTrajectory(const Eigen::VectorXd& z) const {
  ocp::Trajectory out;
  out.control_interpolation = ocp::ControlInterpolation::kPiecewiseLinear;
  double t0 = problem_->initial_time;
  for (int p = 0; p < layout_.num_phases(); ++p) {
    const int nx = layout_.nx(p), nu = layout_.nu(p), n = layout_.num_nodes(p);
    const double sigma = z[layout_.duration(p)];
    ocp::PhaseTrajectory ph;
    ph.t = Eigen::VectorXd::Constant(n, t0) + sigma * mesh_.tau[p];
    ph.x.resize(nx, n);
    ph.u.resize(nu, n);
    for (int k = 0; k < n; ++k) {
      ph.x.col(k) = z.segment(layout_.state(p, k), nx);
      ph.u.col(k) = z.segment(layout_.control(p, k), nu);
    }
    out.phases.push_back(std::move(ph));
    t0 += sigma;
  }
  return out;
}

Eigen::VectorXd Transcription::FromTrajectory(
    const ocp::Trajectory& trajectory) const {
  Eigen::VectorXd z = Eigen::VectorXd::Zero(layout_.size());
  for (int p = 0; p < layout_.num_phases(); ++p) {
    const ocp::PhaseTrajectory& ph = trajectory.phases[p];
    const int nx = layout_.nx(p), nu = layout_.nu(p);
    const double sigma = ph.duration();
    z[layout_.duration(p)] = sigma;
    Eigen::VectorXd xs(nx), us(nu);
    for (int k = 0; k < layout_.num_nodes(p); ++k) {
      const double t = ph.start_time() + sigma * mesh_.tau[p][k];
      ph.StateAt(t, xs);
      ph.ControlAt(t, trajectory.control_interpolation, us);
      z.segment(layout_.state(p, k), nx) = xs;
      z.segment(layout_.control(p, k), nu) = us;
    }
  }
  return z;
}

}  // namespace vertiplan::transcription
