#include "solver/transcription/trapezoidal.h"

namespace vertiplan::transcription {

Trapezoidal::Trapezoidal(const ocp::MultiPhaseProblem& problem,
                         const Mesh& mesh)
    : Transcription(problem, mesh) {
  for (int p = 0; p < layout_.num_phases(); ++p) {
    const int nx = layout_.nx(p), nu = layout_.nu(p), n = layout_.num_nodes(p);
    f_.emplace_back(n, Eigen::VectorXd::Zero(nx));
    A_.emplace_back(n, Eigen::MatrixXd::Zero(nx, nx));
    B_.emplace_back(n, Eigen::MatrixXd::Zero(nx, nu));
    work_f0_.push_back(Eigen::VectorXd::Zero(nx));
    work_f1_.push_back(Eigen::VectorXd::Zero(nx));
  }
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
        rhs[row - row_offset] = b;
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

}  // namespace vertiplan::transcription
