#include "solver/transcription/trapezoidal.h"

namespace vertiplan::transcription {

Trapezoidal::Trapezoidal(const ocp::MultiPhaseProblem& problem,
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
    f_.emplace_back(n, Eigen::VectorXd::Zero(nx));
    A_.emplace_back(n, Eigen::MatrixXd::Zero(nx, nx));
    B_.emplace_back(n, Eigen::MatrixXd::Zero(nx, nu));
    work_f0_.push_back(Eigen::VectorXd::Zero(nx));
    work_f1_.push_back(Eigen::VectorXd::Zero(nx));
  }
}

std::string Trapezoidal::Validate() const {
  if (mesh_.num_phases() != problem_->num_phases()) {
    return "mesh: one tau vector per phase";
  }
  return mesh_.Validate();
}

void Trapezoidal::Linearize(const Eigen::VectorXd& z) {
  for (int p = 0; p < layout_.num_phases(); ++p) {
    const ocp::Phase& ph = problem_->phases[p];
    const int nx = layout_.nx(p), nu = layout_.nu(p);
    for (int k = 0; k < layout_.num_nodes(p); ++k) {
      ph.model->Linearize(z.segment(layout_.state(p, k), nx),
                          z.segment(layout_.control(p, k), nu), ph.parameters,
                          f_[p][k], A_[p][k], B_[p][k]);
    }
  }
}

void Trapezoidal::EmitLinearizedDefects(const Eigen::VectorXd& zbar,
                                        int row_offset, EntrySink& sink,
                                        Eigen::Ref<Eigen::VectorXd> rhs) const {
  for (int p = 0; p < layout_.num_phases(); ++p) {
    const int nx = layout_.nx(p), nu = layout_.nu(p);
    const Eigen::VectorXd& tau = mesh_.tau[p];
    const double sigma = zbar[layout_.duration(p)];
    const int ds = layout_.duration(p);
    const Eigen::MatrixXi& pa = pattern_A_[p];
    const Eigen::MatrixXi& pb = pattern_B_[p];
    for (int i = 1; i < layout_.num_nodes(p); ++i) {
      const double hh = 0.5 * (tau[i] - tau[i - 1]);
      const double c = hh * sigma;
      const int row0 = row_offset + defect_row(p, i);
      for (int r = 0; r < nx; ++r) {
        const int row = row0 + r;
        double b = 0.0;
        // Node i-1 (coefficient -I - c A), then node i (I - c A).
        for (int side = 0; side < 2; ++side) {
          const int k = i - 1 + side;
          const double sign = side == 0 ? -1.0 : 1.0;
          const Eigen::MatrixXd& Ak = A_[p][k];
          const Eigen::MatrixXd& Bk = B_[p][k];
          const int xs = layout_.state(p, k), us = layout_.control(p, k);
          for (int col = 0; col < nx; ++col) {
            const bool diag = col == r;
            if (!diag && !pa(r, col)) continue;
            const double a = pa(r, col) ? Ak(r, col) : 0.0;
            sink.Add(row, xs + col, (diag ? sign : 0.0) - c * a);
            b -= c * a * zbar[xs + col];
          }
          for (int col = 0; col < nu; ++col) {
            if (!pb(r, col)) continue;
            sink.Add(row, us + col, -c * Bk(r, col));
            b -= c * Bk(r, col) * zbar[us + col];
          }
        }
        sink.Add(row, ds, -hh * (f_[p][i - 1][r] + f_[p][i][r]));
        rhs[row] = b;
      }
    }
  }
}

void Trapezoidal::Defects(const Eigen::VectorXd& z,
                          Eigen::Ref<Eigen::VectorXd> d) const {
  for (int p = 0; p < layout_.num_phases(); ++p) {
    const ocp::Phase& ph = problem_->phases[p];
    const int nx = layout_.nx(p), nu = layout_.nu(p);
    const Eigen::VectorXd& tau = mesh_.tau[p];
    const double sigma = z[layout_.duration(p)];
    Eigen::VectorXd& f0 = work_f0_[p];
    Eigen::VectorXd& f1 = work_f1_[p];
    ph.model->Evaluate(z.segment(layout_.state(p, 0), nx),
                       z.segment(layout_.control(p, 0), nu), ph.parameters, f0);
    for (int i = 1; i < layout_.num_nodes(p); ++i) {
      ph.model->Evaluate(z.segment(layout_.state(p, i), nx),
                         z.segment(layout_.control(p, i), nu), ph.parameters,
                         f1);
      const double hh = 0.5 * (tau[i] - tau[i - 1]);
      d.segment(defect_row(p, i), nx) = z.segment(layout_.state(p, i), nx) -
                                        z.segment(layout_.state(p, i - 1), nx) -
                                        hh * sigma * (f0 + f1);
      f0.swap(f1);
    }
  }
}

double Trapezoidal::RunningIntegral(const Eigen::VectorXd& z, int p) const {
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

double Trapezoidal::Cost(const Eigen::VectorXd& z) const {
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

ocp::Trajectory Trapezoidal::ToTrajectory(const Eigen::VectorXd& z) const {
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

Eigen::VectorXd Trapezoidal::FromTrajectory(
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
