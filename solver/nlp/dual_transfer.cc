#include "solver/nlp/dual_transfer.h"

#include <algorithm>
#include <vector>

namespace vertiplan::nlp {
namespace {

using transcription::Collocation;

struct PhaseShape {
  int nx = 0, nz = 0, ng = 0, intervals = 0, points = 0, blocks = 0;
  std::vector<double> tau, weight, middle, width;
};

PhaseShape ShapeOf(const Collocation& c, int p) {
  const transcription::SchemeStencil& st =
      transcription::StencilFor(c.scheme());
  const transcription::PhaseMesh& mesh = c.meshes()[p];
  PhaseShape s;
  s.intervals = mesh.num_intervals();
  s.points = c.num_points(p);
  s.blocks = static_cast<int>(st.blocks.size());
  s.nz = c.point_index(p, 1) - c.point_index(p, 0);
  s.ng = c.path_row(p, 1) - c.path_row(p, 0);
  s.nx = (c.path_row(p, 0) - c.defect_row(p, 0, 0)) / (s.intervals * s.blocks);
  s.tau = c.tau(p);
  s.weight.assign(s.points, 0.0);
  const std::vector<double> b = mesh.Breakpoints();
  for (int k = 0; k < s.intervals; ++k) {
    const double h = mesh.fractions[k];
    for (const auto& [off, w] : st.quadrature)
      s.weight[k * st.points_per_interval + off] += w * h;
    s.middle.push_back(b[k] + 0.5 * h);
    s.width.push_back(h);
  }
  return s;
}

// Piecewise-linear interpolation of values y at sorted abscissae x, clamped.
double Interp(const std::vector<double>& x, const std::vector<double>& y,
              double t) {
  if (t <= x.front()) return y.front();
  if (t >= x.back()) return y.back();
  const auto it = std::upper_bound(x.begin(), x.end(), t);
  const size_t i = static_cast<size_t>(it - x.begin());
  const double a = (t - x[i - 1]) / (x[i] - x[i - 1]);
  return (1.0 - a) * y[i - 1] + a * y[i];
}

// A block is a continuity row when its linear part is x(end) - x(start).
bool IsContinuity(const transcription::DefectBlock& b, int last) {
  if (b.linear.size() != 2) return false;
  bool start = false, end = false;
  for (const auto& [off, a] : b.linear) {
    start = start || (off == 0 && a == -1.0);
    end = end || (off == last && a == 1.0);
  }
  return start && end;
}

}  // namespace

bool TransferDuals(const Collocation& from, const Eigen::VectorXd& lambda,
                   const Eigen::VectorXd& z_lower,
                   const Eigen::VectorXd& z_upper, const Collocation& to,
                   Eigen::VectorXd& lambda_out, Eigen::VectorXd& z_lower_out,
                   Eigen::VectorXd& z_upper_out) {
  const int np = static_cast<int>(from.meshes().size());
  if (static_cast<int>(to.meshes().size()) != np ||
      from.scheme() != to.scheme() || lambda.size() != from.num_constraints() ||
      z_lower.size() != from.num_variables() ||
      z_upper.size() != from.num_variables()) {
    return false;
  }
  const transcription::SchemeStencil& st =
      transcription::StencilFor(from.scheme());
  const int ppi = st.points_per_interval;
  Eigen::VectorXd lam(to.num_constraints()), zl(to.num_variables()),
      zu(to.num_variables());
  lam.setZero();
  zl.setZero();
  zu.setZero();
  std::vector<double> y;
  for (int p = 0; p < np; ++p) {
    const PhaseShape a = ShapeOf(from, p), b = ShapeOf(to, p);
    if (a.nx != b.nx || a.nz != b.nz || a.ng != b.ng) return false;
    // Defect rows, per block and state.
    for (int blk = 0; blk < a.blocks; ++blk) {
      const bool cont = IsContinuity(st.blocks[blk], ppi);
      for (int i = 0; i < a.nx; ++i) {
        y.resize(a.intervals);
        for (int k = 0; k < a.intervals; ++k) {
          const double v = lambda[from.defect_row(p, k, blk) + i];
          y[k] = cont ? v : v / a.width[k];
        }
        for (int k = 0; k < b.intervals; ++k) {
          const double d = Interp(a.middle, y, b.middle[k]);
          lam[to.defect_row(p, k, blk) + i] = cont ? d : d * b.width[k];
        }
      }
    }
    // Path rows and point bounds: densities per quadrature weight. The old
    // points are sorted in tau (shared interval ends appear once).
    auto density = [&](const Eigen::VectorXd& src, int offset, bool rows,
                       Eigen::VectorXd& dst, bool copy_ends) {
      y.resize(a.points);
      for (int j = 0; j < a.points; ++j) {
        const int at = rows ? from.path_row(p, j) + offset
                            : from.point_index(p, j) + offset;
        y[j] = src[at] / a.weight[j];
      }
      for (int j = 0; j < b.points; ++j) {
        const int at =
            rows ? to.path_row(p, j) + offset : to.point_index(p, j) + offset;
        if (copy_ends && (j == 0 || j == b.points - 1)) {
          const int jo = j == 0 ? 0 : a.points - 1;
          dst[at] = src[rows ? from.path_row(p, jo) + offset
                             : from.point_index(p, jo) + offset];
        } else {
          dst[at] = Interp(a.tau, y, b.tau[j]) * b.weight[j];
        }
      }
    };
    for (int c = 0; c < a.ng; ++c) density(lambda, c, true, lam, true);
    for (int v = 0; v < a.nz; ++v) {
      density(z_lower, v, false, zl, true);
      density(z_upper, v, false, zu, true);
    }
    zl[to.duration_index(p)] = z_lower[from.duration_index(p)];
    zu[to.duration_index(p)] = z_upper[from.duration_index(p)];
  }
  // Linkage and duration rows follow the last phase's path rows.
  const int tail_from = from.path_row(np - 1, from.num_points(np - 1));
  const int tail_to = to.path_row(np - 1, to.num_points(np - 1));
  const int tail = from.num_constraints() - tail_from;
  if (tail != to.num_constraints() - tail_to) return false;
  lam.segment(tail_to, tail) = lambda.segment(tail_from, tail);
  lambda_out = std::move(lam);
  z_lower_out = std::move(zl);
  z_upper_out = std::move(zu);
  return true;
}

}  // namespace vertiplan::nlp
