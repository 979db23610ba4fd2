#include "solver/transcription/collocation.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

namespace vertiplan::transcription {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double ScaleFromBounds(double lo, double hi) {
  double s = 0.0;
  if (std::isfinite(lo)) s = std::max(s, std::abs(lo));
  if (std::isfinite(hi)) s = std::max(s, std::abs(hi));
  return s > 0.0 ? s : 1.0;
}

// Sorted unique (row, col) list and, for each walked entry, its position.
void Compress(const std::vector<std::pair<int, int>>& walked,
              std::vector<int>& rows, std::vector<int>& cols,
              std::vector<int>& pos) {
  std::vector<std::pair<int, int>> uniq = walked;
  std::sort(uniq.begin(), uniq.end());
  uniq.erase(std::unique(uniq.begin(), uniq.end()), uniq.end());
  rows.resize(uniq.size());
  cols.resize(uniq.size());
  for (size_t i = 0; i < uniq.size(); ++i) {
    rows[i] = uniq[i].first;
    cols[i] = uniq[i].second;
  }
  pos.resize(walked.size());
  for (size_t i = 0; i < walked.size(); ++i) {
    pos[i] = static_cast<int>(
        std::lower_bound(uniq.begin(), uniq.end(), walked[i]) - uniq.begin());
  }
}

// Seeds an Ad2 vector so that the outer and inner derivatives are both d/dz.
ocp::Ad2Vector SeedAd2(const Eigen::VectorXd& z) {
  const int n = static_cast<int>(z.size());
  ocp::Ad2Vector za(n);
  for (int a = 0; a < n; ++a) {
    ocp::Ad1Vector outer(n);
    for (int b = 0; b < n; ++b)
      outer[b] = ocp::Ad1(a == b ? 1.0 : 0.0, Eigen::VectorXd::Zero(n));
    za[a] = ocp::Ad2(ocp::Ad1(z[a], n, a), outer);
  }
  return za;
}

ocp::Ad1Vector SeedAd1(const Eigen::VectorXd& z) {
  const int n = static_cast<int>(z.size());
  ocp::Ad1Vector za(n);
  for (int a = 0; a < n; ++a) za[a] = ocp::Ad1(z[a], n, a);
  return za;
}

// Hessian of an Ad2 scalar (n x n), tolerating empty derivative vectors.
void HessianOf(const ocp::Ad2& s, int n, Eigen::MatrixXd& h) {
  h.setZero(n, n);
  const auto& outer = s.derivatives();
  for (int a = 0; a < outer.size(); ++a) {
    const auto& inner = outer[a].derivatives();
    for (int b = 0; b < inner.size(); ++b) h(a, b) = inner[b];
  }
}

}  // namespace

int Collocation::defect_row(int p, int k, int block) const {
  const int nb = static_cast<int>(StencilFor(scheme_).blocks.size());
  return layout_[p].defect0 + (k * nb + block) * layout_[p].nx;
}

void Collocation::ProbeSparsity(PhaseLayout& lay,
                                const NodeFunctions& fn) const {
  // Union over a few random points: an entry that is structurally nonzero is
  // nonzero at a random point with probability one.
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> mag(0.3, 1.7);
  std::bernoulli_distribution sign(0.5);
  std::vector<std::vector<bool>> jac(lay.nf, std::vector<bool>(lay.nz, false));
  std::vector<std::vector<bool>> hess(lay.nz, std::vector<bool>(lay.nz, false));
  Eigen::MatrixXd h;
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd z(lay.nz);
    for (int a = 0; a < lay.nz; ++a) z[a] = (sign(rng) ? 1.0 : -1.0) * mag(rng);
    ocp::Ad2Vector za = SeedAd2(z), out(lay.nf);
    fn.Evaluate(za, out);
    for (int k = 0; k < lay.nf; ++k) {
      const auto& outer = out[k].derivatives();
      for (int a = 0; a < outer.size(); ++a) {
        if (outer[a].value() != 0.0) jac[k][a] = true;
      }
      HessianOf(out[k], lay.nz, h);
      for (int a = 0; a < lay.nz; ++a) {
        for (int b = 0; b <= a; ++b) {
          if (h(a, b) != 0.0 || h(b, a) != 0.0) hess[a][b] = true;
        }
      }
    }
  }
  lay.jac_by_output.assign(lay.nf, {});
  lay.cross_pattern.clear();
  for (int k = 0; k < lay.nf; ++k) {
    for (int a = 0; a < lay.nz; ++a) {
      if (jac[k][a]) lay.jac_by_output[k].push_back(a);
    }
  }
  for (int a = 0; a < lay.nz; ++a) {
    bool any = false;
    for (int k = 0; k <= lay.nx; ++k)
      any = any || jac[k][a];  // f and L scale with duration
    if (any) lay.cross_pattern.push_back(a);
  }
  lay.hess_pattern.clear();
  std::vector<bool> column(lay.nz, false);
  for (int a = 0; a < lay.nz; ++a) {
    for (int b = 0; b <= a; ++b) {
      if (hess[a][b]) {
        lay.hess_pattern.emplace_back(a, b);
        column[a] = column[b] = true;
      }
    }
  }
  lay.hess_columns.clear();
  for (int a = 0; a < lay.nz; ++a) {
    if (column[a]) lay.hess_columns.push_back(a);
  }
}

void Collocation::DifferencedHessian(
    PhaseLayout& lay, const NodeFunctions& fn, const double* z, int j,
    const Eigen::Ref<const Eigen::VectorXd>& w) {
  const int nz = lay.nz;
  const std::vector<int>& cols = lay.hess_columns;
  const int nc = static_cast<int>(cols.size());
  hz_.setZero(nz, nz);
  // The gradient at z itself is in the cached Jacobian.
  g0_.noalias() = lay.J.middleCols(j * nz, nz).transpose() * w;
  lay.ad_z.resize(nz);
  lay.ad_out.resize(lay.nf);
  if (ga_.size() < nz) ga_.resize(nz);
  for (int p = 0; p < nc; ++p) {
    const int a = cols[p];
    // Column a is needed only on and below the diagonal (in the order of
    // cols; symmetry gives the rest), so only cols[p..] carry derivatives:
    // nc (nc + 1) / 2 directions in all instead of nc nz.
    const int k = nc - p;
    // sqrt(machine epsilon) relative to the variable (forward differences
    // of exact gradients: truncation and rounding both about 1e-8).
    const double h = 1.5e-8 * std::max(1.0, std::abs(z[a]));
    for (int b = 0; b < nz; ++b) {
      lay.ad_z[b] =
          ocp::Ad1(z[b] + (b == a ? h : 0.0), ocp::Ad1Derivatives::Zero(k));
    }
    for (int q = p; q < nc; ++q) lay.ad_z[cols[q]].derivatives()[q - p] = 1.0;
    // The step actually taken, after rounding.
    const double step = lay.ad_z[a].value() - z[a];
    fn.Evaluate(lay.ad_z, lay.ad_out);
    ga_.head(k).setZero();
    for (int o = 0; o < lay.nf; ++o) {
      if (w[o] == 0.0) continue;
      const auto& d = lay.ad_out[o].derivatives();
      // Outputs that do not depend on z have no derivatives at all.
      for (Eigen::Index b = 0; b < std::min<Eigen::Index>(d.size(), k); ++b)
        ga_[b] += w[o] * d[b];
    }
    for (int q = p; q < nc; ++q) {
      const int b = cols[q];
      hz_(b, a) = hz_(a, b) = (ga_[q - p] - g0_[b]) / step;
    }
  }
}

std::string Collocation::Setup(const CollocationProblem& problem,
                               const std::vector<PhaseMesh>& meshes,
                               CollocationScheme scheme) {
  if (std::string msg = problem.Validate(); !msg.empty()) return msg;
  if (meshes.size() != problem.phases.size())
    return "meshes: one mesh per phase is required";
  for (size_t p = 0; p < meshes.size(); ++p) {
    if (std::string msg = meshes[p].Validate(); !msg.empty()) {
      return "meshes[" + std::to_string(p) + "]: " + msg;
    }
  }
  problem_ = &problem;
  meshes_ = meshes;
  scheme_ = scheme;
  const SchemeStencil& st = StencilFor(scheme);
  const int nb = static_cast<int>(st.blocks.size());
  const int np = static_cast<int>(problem.phases.size());
  layout_.assign(np, PhaseLayout{});
  int var = 0, con = 0, max_nf = 0;
  for (int p = 0; p < np; ++p) {
    const CollocationPhase& ph = problem.phases[p];
    PhaseLayout& lay = layout_[p];
    lay.nx = ph.num_states();
    lay.nu = ph.num_controls();
    lay.nz = lay.nx + lay.nu;
    lay.ng = ph.num_path();
    lay.nf = lay.nx + 1 + lay.ng;
    lay.intervals = meshes[p].num_intervals();
    lay.points = lay.intervals * st.points_per_interval + 1;
    lay.var0 = var;
    var += 1 + lay.points * lay.nz;
    lay.defect0 = con;
    con += lay.intervals * nb * lay.nx;
    lay.path0 = con;
    con += lay.points * lay.ng;
    const std::vector<double> b = meshes[p].Breakpoints();
    lay.tau.assign(lay.points, 0.0);
    lay.weight.assign(lay.points, 0.0);
    lay.node_terms.assign(lay.points, {});
    for (int k = 0; k < lay.intervals; ++k) {
      const double h = meshes[p].fractions[k];
      const int first = k * st.points_per_interval;
      for (int i = 0; i <= st.points_per_interval; ++i) {
        lay.tau[first + i] = b[k] + h * st.point_position[i];
      }
      for (const auto& [off, w] : st.quadrature)
        lay.weight[first + off] += w * h;
      for (int blk = 0; blk < nb; ++blk) {
        const int r0 = lay.defect0 + (k * nb + blk) * lay.nx;
        for (const auto& [off, beta] : st.blocks[blk].dynamics) {
          lay.node_terms[first + off].emplace_back(r0, h * beta);
        }
      }
    }
    lay.tau.back() = 1.0;
    ProbeSparsity(lay, *ph.functions);
    lay.F.setZero(lay.nf, lay.points);
    lay.z.resize(lay.nz);
    lay.out.resize(lay.nf);
    lay.J.setZero(lay.nf, lay.nz * lay.points);
    max_nf = std::max(max_nf, lay.nf);
  }
  link_row_.clear();
  for (const StateLinkage& k : problem.linkages) {
    link_row_.push_back(con);
    con += static_cast<int>(k.states.size());
  }
  dur0_ = con;
  con += static_cast<int>(problem.duration_rows.size());
  num_vars_ = var;
  num_cons_ = con;
  weights_.resize(max_nf);
  cross_weights_.resize(max_nf);

  std::vector<std::pair<int, int>> walked;
  WalkJacobian([&](int r, int c, double) { walked.emplace_back(r, c); });
  Compress(walked, jac_rows_, jac_cols_, jac_pos_);
  walked.clear();
  WalkHessian(nullptr, 0.0, nullptr, false, [&](int r, int c, double) {
    walked.emplace_back(std::max(r, c), std::min(r, c));
  });
  Compress(walked, hess_rows_, hess_cols_, hess_pos_);
  cached_v_.resize(num_vars_);
  values_valid_ = jac_valid_ = false;
  return "";
}

void Collocation::Bounds(Eigen::VectorXd& vl, Eigen::VectorXd& vu,
                         Eigen::VectorXd& gl, Eigen::VectorXd& gu) const {
  vl.setConstant(num_vars_, -kInf);
  vu.setConstant(num_vars_, kInf);
  gl.setZero(num_cons_);
  gu.setZero(num_cons_);
  for (size_t p = 0; p < layout_.size(); ++p) {
    const CollocationPhase& ph = problem_->phases[p];
    const PhaseLayout& lay = layout_[p];
    vl[lay.var0] = ph.duration_lower;
    vu[lay.var0] = ph.duration_upper;
    for (int j = 0; j < lay.points; ++j) {
      const int v0 = point_index(static_cast<int>(p), j);
      for (int i = 0; i < lay.nx; ++i) {
        double lo = ph.x_lower[i], hi = ph.x_upper[i];
        if (j == 0)
          lo = std::max(lo, ph.x0_lower[i]), hi = std::min(hi, ph.x0_upper[i]);
        if (j == lay.points - 1)
          lo = std::max(lo, ph.xf_lower[i]), hi = std::min(hi, ph.xf_upper[i]);
        vl[v0 + i] = lo;
        vu[v0 + i] = hi;
      }
      for (int i = 0; i < lay.nu; ++i) {
        vl[v0 + lay.nx + i] = ph.u_lower[i];
        vu[v0 + lay.nx + i] = ph.u_upper[i];
      }
      for (int k = 0; k < lay.ng; ++k) {
        gl[path_row(static_cast<int>(p), j) + k] = ph.g_lower[k];
        gu[path_row(static_cast<int>(p), j) + k] = ph.g_upper[k];
      }
    }
  }
  for (size_t r = 0; r < problem_->duration_rows.size(); ++r) {
    gl[dur0_ + r] = problem_->duration_rows[r].lower;
    gu[dur0_ + r] = problem_->duration_rows[r].upper;
  }
}

void Collocation::Scales(Eigen::VectorXd& vs, Eigen::VectorXd& gs) const {
  vs.setOnes(num_vars_);
  gs.setOnes(num_cons_);
  double total = 0.0;
  for (size_t p = 0; p < layout_.size(); ++p) {
    const CollocationPhase& ph = problem_->phases[p];
    const PhaseLayout& lay = layout_[p];
    Eigen::VectorXd xs(lay.nx), us(lay.nu), ss(lay.ng);
    for (int i = 0; i < lay.nx; ++i) {
      xs[i] = ph.x_scale.size() ? ph.x_scale[i]
                                : ScaleFromBounds(ph.x_lower[i], ph.x_upper[i]);
    }
    for (int i = 0; i < lay.nu; ++i) {
      us[i] = ph.u_scale.size() ? ph.u_scale[i]
                                : ScaleFromBounds(ph.u_lower[i], ph.u_upper[i]);
    }
    for (int i = 0; i < lay.ng; ++i) {
      ss[i] = ph.g_scale.size() ? ph.g_scale[i]
                                : ScaleFromBounds(ph.g_lower[i], ph.g_upper[i]);
    }
    vs[lay.var0] = ph.duration_upper;
    total += ph.duration_upper;
    for (int j = 0; j < lay.points; ++j) {
      vs.segment(point_index(static_cast<int>(p), j), lay.nx) = xs;
      vs.segment(point_index(static_cast<int>(p), j) + lay.nx, lay.nu) = us;
      gs.segment(path_row(static_cast<int>(p), j), lay.ng) = ss;
    }
    const int nb = static_cast<int>(StencilFor(scheme_).blocks.size());
    for (int r = 0; r < lay.intervals * nb; ++r)
      gs.segment(lay.defect0 + r * lay.nx, lay.nx) = xs;
  }
  for (size_t l = 0; l < problem_->linkages.size(); ++l) {
    const StateLinkage& k = problem_->linkages[l];
    const CollocationPhase& ph = problem_->phases[k.from_phase];
    for (size_t i = 0; i < k.states.size(); ++i) {
      const int st = k.states[i];
      gs[link_row_[l] + i] =
          ph.x_scale.size() ? ph.x_scale[st]
                            : ScaleFromBounds(ph.x_lower[st], ph.x_upper[st]);
    }
  }
  for (size_t r = 0; r < problem_->duration_rows.size(); ++r) {
    const DurationRow& d = problem_->duration_rows[r];
    gs[dur0_ + r] = std::isfinite(d.upper) || std::isfinite(d.lower)
                        ? ScaleFromBounds(d.lower, d.upper)
                        : total;
  }
}

void Collocation::EnsureValues(const double* v) {
  if (values_valid_ &&
      std::memcmp(cached_v_.data(), v, sizeof(double) * num_vars_) == 0)
    return;
  std::memcpy(cached_v_.data(), v, sizeof(double) * num_vars_);
  jac_valid_ = false;
  for (size_t p = 0; p < layout_.size(); ++p) {
    PhaseLayout& lay = layout_[p];
    const NodeFunctions& fn = *problem_->phases[p].functions;
    // Scratch sized in Setup: this runs at every Ipopt evaluation.
    for (int j = 0; j < lay.points; ++j) {
      lay.z = Eigen::Map<const Eigen::VectorXd>(
          v + point_index(static_cast<int>(p), j), lay.nz);
      fn.Evaluate(lay.z, lay.out);
      lay.F.col(j) = lay.out;
    }
  }
  values_valid_ = true;
}

void Collocation::EnsureJacobians(const double* v) {
  EnsureValues(v);
  if (jac_valid_) return;
  for (size_t p = 0; p < layout_.size(); ++p) {
    PhaseLayout& lay = layout_[p];
    const NodeFunctions& fn = *problem_->phases[p].functions;
    ocp::Ad1Vector out(lay.nf);
    for (int j = 0; j < lay.points; ++j) {
      const Eigen::VectorXd z = Eigen::Map<const Eigen::VectorXd>(
          v + point_index(static_cast<int>(p), j), lay.nz);
      fn.Evaluate(SeedAd1(z), out);
      auto block = lay.J.middleCols(j * lay.nz, lay.nz);
      block.setZero();
      for (int k = 0; k < lay.nf; ++k) {
        const auto& d = out[k].derivatives();
        for (int a = 0; a < d.size(); ++a) block(k, a) = d[a];
      }
    }
  }
  jac_valid_ = true;
}

double Collocation::Objective(const double* v) {
  EnsureValues(v);
  double obj = 0.0;
  for (size_t p = 0; p < layout_.size(); ++p) {
    const PhaseLayout& lay = layout_[p];
    const double sigma = v[lay.var0];
    double lagrange = 0.0;
    for (int j = 0; j < lay.points; ++j)
      lagrange += lay.weight[j] * lay.F(lay.nx, j);
    obj += sigma * lagrange;
    if (const auto& m = problem_->phases[p].mayer) {
      Eigen::VectorXd e(2 * lay.nx + 1);
      e << Eigen::Map<const Eigen::VectorXd>(
          v + point_index(static_cast<int>(p), 0), lay.nx),
          Eigen::Map<const Eigen::VectorXd>(
              v + point_index(static_cast<int>(p), lay.points - 1), lay.nx),
          sigma;
      obj += m->Evaluate(e);
    }
  }
  return obj;
}

void Collocation::Gradient(const double* v, double* grad) {
  EnsureJacobians(v);
  std::fill(grad, grad + num_vars_, 0.0);
  for (size_t p = 0; p < layout_.size(); ++p) {
    const PhaseLayout& lay = layout_[p];
    const double sigma = v[lay.var0];
    double lagrange = 0.0;
    for (int j = 0; j < lay.points; ++j) {
      lagrange += lay.weight[j] * lay.F(lay.nx, j);
      const int v0 = point_index(static_cast<int>(p), j);
      for (int a : lay.jac_by_output[lay.nx]) {
        grad[v0 + a] += sigma * lay.weight[j] * lay.J(lay.nx, j * lay.nz + a);
      }
    }
    grad[lay.var0] += lagrange;
    if (const auto& m = problem_->phases[p].mayer) {
      const int ne = 2 * lay.nx + 1;
      Eigen::VectorXd e(ne);
      e << Eigen::Map<const Eigen::VectorXd>(
          v + point_index(static_cast<int>(p), 0), lay.nx),
          Eigen::Map<const Eigen::VectorXd>(
              v + point_index(static_cast<int>(p), lay.points - 1), lay.nx),
          sigma;
      const ocp::Ad1 phi = m->Evaluate(SeedAd1(e));
      const auto& d = phi.derivatives();
      for (int a = 0; a < d.size(); ++a) {
        const int var = a < lay.nx ? point_index(static_cast<int>(p), 0) + a
                        : a < 2 * lay.nx
                            ? point_index(static_cast<int>(p), lay.points - 1) +
                                  (a - lay.nx)
                            : lay.var0;
        grad[var] += d[a];
      }
    }
  }
}

void Collocation::Constraints(const double* v, double* g) {
  EnsureValues(v);
  std::fill(g, g + num_cons_, 0.0);
  const SchemeStencil& st = StencilFor(scheme_);
  const int nb = static_cast<int>(st.blocks.size());
  for (size_t p = 0; p < layout_.size(); ++p) {
    const int pi = static_cast<int>(p);
    const PhaseLayout& lay = layout_[p];
    const double sigma = v[lay.var0];
    for (int k = 0; k < lay.intervals; ++k) {
      const double h = meshes_[p].fractions[k];
      const int first = k * st.points_per_interval;
      for (int blk = 0; blk < nb; ++blk) {
        double* row = g + defect_row(pi, k, blk);
        for (const auto& [off, a] : st.blocks[blk].linear) {
          const double* x = v + point_index(pi, first + off);
          for (int i = 0; i < lay.nx; ++i) row[i] += a * x[i];
        }
        for (const auto& [off, beta] : st.blocks[blk].dynamics) {
          for (int i = 0; i < lay.nx; ++i)
            row[i] += sigma * h * beta * lay.F(i, first + off);
        }
      }
    }
    for (int j = 0; j < lay.points; ++j) {
      for (int c = 0; c < lay.ng; ++c)
        g[path_row(pi, j) + c] = lay.F(lay.nx + 1 + c, j);
    }
    for (size_t r = 0; r < problem_->duration_rows.size(); ++r) {
      g[dur0_ + r] += problem_->duration_rows[r].coefficients[p] * sigma;
    }
  }
  for (size_t l = 0; l < problem_->linkages.size(); ++l) {
    const StateLinkage& k = problem_->linkages[l];
    const double* xa =
        v + point_index(k.from_phase, layout_[k.from_phase].points - 1);
    const double* xb = v + point_index(k.to_phase, 0);
    for (size_t i = 0; i < k.states.size(); ++i) {
      g[link_row_[l] + i] = xa[k.states[i]] - xb[k.states[i]];
    }
  }
}

template <class Sink>
void Collocation::WalkJacobian(Sink&& sink) const {
  const SchemeStencil& st = StencilFor(scheme_);
  const int nb = static_cast<int>(st.blocks.size());
  const double* v = cached_v_.data();
  for (size_t p = 0; p < layout_.size(); ++p) {
    const int pi = static_cast<int>(p);
    const PhaseLayout& lay = layout_[p];
    const double sigma = values_valid_ ? v[lay.var0] : 0.0;
    for (int k = 0; k < lay.intervals; ++k) {
      const double h = meshes_[p].fractions[k];
      const int first = k * st.points_per_interval;
      for (int blk = 0; blk < nb; ++blk) {
        const int r0 = defect_row(pi, k, blk);
        const DefectBlock& b = st.blocks[blk];
        for (int i = 0; i < lay.nx; ++i) {
          for (const auto& [off, a] : b.linear)
            sink(r0 + i, point_index(pi, first + off) + i, a);
          double dsigma = 0.0;
          for (const auto& [off, beta] : b.dynamics) {
            const int j = first + off;
            for (int c : lay.jac_by_output[i]) {
              sink(r0 + i, point_index(pi, j) + c,
                   sigma * h * beta * lay.J(i, j * lay.nz + c));
            }
            dsigma += h * beta * lay.F(i, j);
          }
          sink(r0 + i, lay.var0, dsigma);
        }
      }
    }
    for (int j = 0; j < lay.points; ++j) {
      for (int c = 0; c < lay.ng; ++c) {
        const int out = lay.nx + 1 + c;
        for (int a : lay.jac_by_output[out]) {
          sink(path_row(pi, j) + c, point_index(pi, j) + a,
               lay.J(out, j * lay.nz + a));
        }
      }
    }
    for (size_t r = 0; r < problem_->duration_rows.size(); ++r) {
      const double c = problem_->duration_rows[r].coefficients[p];
      if (c != 0.0) sink(dur0_ + static_cast<int>(r), lay.var0, c);
    }
  }
  for (size_t l = 0; l < problem_->linkages.size(); ++l) {
    const StateLinkage& k = problem_->linkages[l];
    for (size_t i = 0; i < k.states.size(); ++i) {
      const int r = link_row_[l] + static_cast<int>(i);
      sink(r,
           point_index(k.from_phase, layout_[k.from_phase].points - 1) +
               k.states[i],
           1.0);
      sink(r, point_index(k.to_phase, 0) + k.states[i], -1.0);
    }
  }
}

void Collocation::JacobianStructure(int* rows, int* cols) const {
  std::copy(jac_rows_.begin(), jac_rows_.end(), rows);
  std::copy(jac_cols_.begin(), jac_cols_.end(), cols);
}

void Collocation::JacobianValues(const double* v, double* values) {
  EnsureJacobians(v);
  std::fill(values, values + jacobian_nnz(), 0.0);
  size_t n = 0;
  WalkJacobian([&](int, int, double value) { values[jac_pos_[n++]] += value; });
}

template <class Sink>
void Collocation::WalkHessian(const double* v, double obj_factor,
                              const double* lambda, bool compute, Sink&& sink) {
  for (size_t p = 0; p < layout_.size(); ++p) {
    const int pi = static_cast<int>(p);
    PhaseLayout& lay = layout_[p];
    const NodeFunctions& fn = *problem_->phases[p].functions;
    const double sigma = compute ? v[lay.var0] : 0.0;
    Eigen::Ref<Eigen::VectorXd> w = weights_.head(lay.nf);
    Eigen::Ref<Eigen::VectorXd> c = cross_weights_.head(lay.nf);
    ocp::Ad2Vector out;  // sized only when used: nf Ad2 are large
    for (int j = 0; j < lay.points; ++j) {
      const int v0 = point_index(pi, j);
      if (compute) {
        w.setZero();
        c.setZero();
        for (const auto& [r0, hb] : lay.node_terms[j]) {
          for (int i = 0; i < lay.nx; ++i) c[i] += lambda[r0 + i] * hb;
        }
        c[lay.nx] = obj_factor * lay.weight[j];
        w.head(lay.nx + 1) = sigma * c.head(lay.nx + 1);
        for (int k = 0; k < lay.ng; ++k)
          w[lay.nx + 1 + k] = lambda[path_row(pi, j) + k];
        if (reverse_hessian_ &&
            fn.WeightedHessian(v + v0, w.data(), lay.hess_columns, hz_)) {
          // Exact: symmetric up to rounding, symmetrised so that the lower
          // triangle (all the NLP reads) is the average of both.
          for (size_t p2 = 0; p2 < lay.hess_columns.size(); ++p2) {
            for (size_t q = p2 + 1; q < lay.hess_columns.size(); ++q) {
              const int a = lay.hess_columns[p2], b = lay.hess_columns[q];
              hz_(a, b) = hz_(b, a) = 0.5 * (hz_(a, b) + hz_(b, a));
            }
          }
        } else if (hessian_mode_ == HessianMode::kDifferencedGradient) {
          DifferencedHessian(lay, fn, v + v0, j, w);
        } else {
          const Eigen::VectorXd z =
              Eigen::Map<const Eigen::VectorXd>(v + v0, lay.nz);
          out.resize(lay.nf);
          fn.Evaluate(SeedAd2(z), out);
          // Summed as matrices: Eigen's nested AutoDiff mis-sizes sums with
          // constants (empty derivative vectors), so never add Ad2 outputs.
          hz_.setZero(lay.nz, lay.nz);
          for (int k = 0; k < lay.nf; ++k) {
            if (w[k] == 0.0 || out[k].derivatives().size() == 0) continue;
            HessianOf(out[k], lay.nz, hk_);
            hz_ += w[k] * hk_;
          }
        }
      }
      for (const auto& [a, b] : lay.hess_pattern)
        sink(v0 + a, v0 + b, compute ? hz_(a, b) : 0.0);
      for (int a : lay.cross_pattern) {
        double value = 0.0;
        if (compute) {
          for (int k = 0; k <= lay.nx; ++k)
            value += c[k] * lay.J(k, j * lay.nz + a);
        }
        sink(v0 + a, lay.var0, value);
      }
    }
    if (const auto& m = problem_->phases[p].mayer) {
      const int ne = 2 * lay.nx + 1;
      std::vector<int> var(ne);
      for (int a = 0; a < ne; ++a) {
        var[a] = a < lay.nx ? point_index(pi, 0) + a
                 : a < 2 * lay.nx
                     ? point_index(pi, lay.points - 1) + (a - lay.nx)
                     : lay.var0;
      }
      Eigen::MatrixXd h = Eigen::MatrixXd::Zero(ne, ne);
      if (compute) {
        Eigen::VectorXd e(ne);
        for (int a = 0; a < ne; ++a) e[a] = v[var[a]];
        HessianOf(m->Evaluate(SeedAd2(e)), ne, h);
        h *= obj_factor;
      }
      for (int a = 0; a < ne; ++a) {
        for (int b = 0; b <= a; ++b) sink(var[a], var[b], h(a, b));
      }
    }
  }
}

void Collocation::HessianStructure(int* rows, int* cols) const {
  std::copy(hess_rows_.begin(), hess_rows_.end(), rows);
  std::copy(hess_cols_.begin(), hess_cols_.end(), cols);
}

void Collocation::HessianValues(const double* v, double obj_factor,
                                const double* lambda, double* values) {
  EnsureJacobians(v);
  std::fill(values, values + hessian_nnz(), 0.0);
  size_t n = 0;
  WalkHessian(v, obj_factor, lambda, true,
              [&](int, int, double value) { values[hess_pos_[n++]] += value; });
}

Eigen::VectorXd Collocation::Pack(const std::vector<double>& durations,
                                  const GuessFunction& guess) const {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(num_vars_);
  for (size_t p = 0; p < layout_.size(); ++p) {
    const PhaseLayout& lay = layout_[p];
    v[lay.var0] = durations[p];
    for (int j = 0; j < lay.points; ++j) {
      const int v0 = point_index(static_cast<int>(p), j);
      guess(static_cast<int>(p), lay.tau[j], v.segment(v0, lay.nx),
            v.segment(v0 + lay.nx, lay.nu));
    }
  }
  return v;
}

Eigen::VectorXd Collocation::Pack(const CollocationSolution& s) const {
  std::vector<double> durations;
  for (const auto& ph : s.phases) durations.push_back(ph.duration);
  return Pack(durations,
              [&](int p, double tau, Eigen::Ref<Eigen::VectorXd> x,
                  Eigen::Ref<Eigen::VectorXd> u) { s.Sample(p, tau, x, u); });
}

CollocationSolution Collocation::Unpack(const double* v) const {
  CollocationSolution s;
  s.scheme = scheme_;
  double t0 = 0.0;
  for (size_t p = 0; p < layout_.size(); ++p) {
    const PhaseLayout& lay = layout_[p];
    CollocationPhaseSolution ph;
    ph.t0 = t0;
    ph.duration = v[lay.var0];
    t0 += ph.duration;
    ph.mesh = meshes_[p];
    ph.tau = lay.tau;
    ph.x.resize(lay.nx, lay.points);
    ph.u.resize(lay.nu, lay.points);
    ph.f.resize(lay.nx, lay.points);
    Eigen::VectorXd z(lay.nz), out(lay.nf);
    for (int j = 0; j < lay.points; ++j) {
      z = Eigen::Map<const Eigen::VectorXd>(
          v + point_index(static_cast<int>(p), j), lay.nz);
      problem_->phases[p].functions->Evaluate(z, out);
      ph.x.col(j) = z.head(lay.nx);
      ph.u.col(j) = z.tail(lay.nu);
      ph.f.col(j) = out.head(lay.nx);
    }
    s.phases.push_back(std::move(ph));
  }
  return s;
}

}  // namespace vertiplan::transcription
