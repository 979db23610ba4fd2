#include "solver/nlp/interpolant_rows.h"

#include <algorithm>
#include <cmath>

namespace vertiplan::nlp {
namespace {

double ScaleOf(const Eigen::VectorXd& given, int i, double lo, double hi) {
  double s = given.size() ? given[i] : 0.0;
  if (!(s > 0.0)) {
    s = std::max(std::isfinite(lo) ? std::abs(lo) : 0.0,
                 std::isfinite(hi) ? std::abs(hi) : 0.0);
  }
  return s > 0.0 ? s : 1.0;
}

}  // namespace

InterpolantRows InterpolantRows::Build(
    const transcription::CollocationProblem& problem,
    const transcription::Collocation& nlp, bool controls,
    const std::vector<std::pair<int, int>>& integrators) {
  InterpolantRows r;
  if (nlp.scheme() != transcription::CollocationScheme::kHermiteSimpson) {
    return r;
  }
  auto push = [&r](Kind kind, int a, int m, int b, int p, int k, double coef,
                   double lo, double hi, double scale) {
    r.kind.push_back(kind);
    r.var_a.push_back(a);
    r.var_m.push_back(m);
    r.var_b.push_back(b);
    r.phase.push_back(p);
    r.interval.push_back(k);
    r.coef.push_back(coef);
    r.lower.push_back(lo);
    r.upper.push_back(hi);
    r.scale.push_back(scale);
  };
  for (size_t p = 0; p < problem.phases.size(); ++p) {
    const transcription::CollocationPhase& ph = problem.phases[p];
    const int nx = ph.num_states(), nu = ph.num_controls();
    const int pi = static_cast<int>(p);
    const transcription::PhaseMesh& mesh = nlp.meshes()[p];
    for (int k = 0; k < mesh.num_intervals(); ++k) {
      const int a = nlp.point_index(pi, 2 * k),
                mid = nlp.point_index(pi, 2 * k + 1),
                b = nlp.point_index(pi, 2 * k + 2);
      if (controls) {
        for (int i = 0; i < nu; ++i) {
          const double lo = ph.u_lower[i], hi = ph.u_upper[i];
          if (!std::isfinite(lo) && !std::isfinite(hi)) continue;
          push(Kind::kControl, a + nx + i, mid + nx + i, b + nx + i, pi, k, 0.0,
               lo, hi, ScaleOf(ph.u_scale, i, lo, hi));
        }
      }
      for (const auto& [s, c] : integrators) {
        if (s < 0 || s >= nx || c < 0 || c >= nu) continue;
        const double lo = ph.x_lower[s], hi = ph.x_upper[s];
        if (!std::isfinite(lo) && !std::isfinite(hi)) continue;
        const double sc = ScaleOf(ph.x_scale, s, lo, hi);
        const double f3 = mesh.fractions[k] / 3.0;
        const int dur = nlp.duration_index(pi);
        push(Kind::kIntegrator, a + s, dur, a + nx + c, pi, k, f3, lo, hi, sc);
        push(Kind::kIntegrator, b + s, dur, b + nx + c, pi, k, -f3, lo, hi, sc);
      }
    }
  }
  return r;
}

std::string InterpolantRows::Bind(const transcription::Collocation& nlp) {
  hess_pos_.assign(size(), -1);
  if (std::find(kind.begin(), kind.end(), Kind::kIntegrator) == kind.end())
    return "";
  std::vector<int> rows(nlp.hessian_nnz()), cols(nlp.hessian_nnz());
  nlp.HessianStructure(rows.data(), cols.data());
  std::vector<std::pair<int, int>> entries(rows.size());
  for (size_t e = 0; e < rows.size(); ++e) entries[e] = {rows[e], cols[e]};
  for (int r = 0; r < size(); ++r) {
    if (kind[r] != Kind::kIntegrator) continue;
    const std::pair<int, int> want = {std::max(var_m[r], var_b[r]),
                                      std::min(var_m[r], var_b[r])};
    // The collocation's structure is sorted (row, column) without repeats.
    const auto it = std::lower_bound(entries.begin(), entries.end(), want);
    if (it == entries.end() || *it != want) {
      return "interpolant rows: the Hessian has no (control, duration) entry "
             "for state row " +
             std::to_string(r);
    }
    hess_pos_[r] = static_cast<int>(it - entries.begin());
  }
  return "";
}

void InterpolantRows::Evaluate(const double* v, double* g) const {
  for (int r = 0; r < size(); ++r) {
    g[r] = kind[r] == Kind::kControl
               ? 2.0 * v[var_m[r]] - 0.5 * (v[var_a[r]] + v[var_b[r]])
               : v[var_a[r]] + coef[r] * v[var_m[r]] * v[var_b[r]];
  }
}

void InterpolantRows::Structure(int row0, int* rows, int* cols) const {
  for (int r = 0; r < size(); ++r) {
    rows[3 * r] = rows[3 * r + 1] = rows[3 * r + 2] = row0 + r;
    cols[3 * r] = var_a[r];
    cols[3 * r + 1] = var_m[r];
    cols[3 * r + 2] = var_b[r];
  }
}

void InterpolantRows::Values(const double* v, double* values) const {
  for (int r = 0; r < size(); ++r) {
    if (kind[r] == Kind::kControl) {
      values[3 * r] = -0.5;
      values[3 * r + 1] = 2.0;
      values[3 * r + 2] = -0.5;
    } else {
      values[3 * r] = 1.0;
      values[3 * r + 1] = coef[r] * v[var_b[r]];
      values[3 * r + 2] = coef[r] * v[var_m[r]];
    }
  }
}

void InterpolantRows::AddHessian(const double* lambda, double* values) const {
  for (int r = 0; r < size(); ++r) {
    if (hess_pos_.size() == static_cast<size_t>(size()) && hess_pos_[r] >= 0)
      values[hess_pos_[r]] += lambda[r] * coef[r];
  }
}

bool TransferInterpolantDuals(const transcription::Collocation& from_nlp,
                              const InterpolantRows& from,
                              const Eigen::VectorXd& lambda,
                              const transcription::Collocation& to_nlp,
                              const InterpolantRows& to,
                              Eigen::VectorXd& lambda_out) {
  if (lambda.size() != from.size() ||
      from_nlp.meshes().size() != to_nlp.meshes().size()) {
    return false;
  }
  // Rows are ordered by phase and interval, the same run of rows in every
  // interval of a phase.
  auto run_of = [](const InterpolantRows& rows, int p) {
    int first = -1, per = 0;
    for (int r = 0; r < rows.size(); ++r) {
      if (rows.phase[r] != p) continue;
      if (first < 0) first = r;
      if (rows.interval[r] == rows.interval[first]) ++per;
    }
    return std::pair<int, int>(first, per);
  };
  Eigen::VectorXd out = Eigen::VectorXd::Zero(to.size());
  for (size_t p = 0; p < to_nlp.meshes().size(); ++p) {
    const int pi = static_cast<int>(p);
    const auto [fa, na] = run_of(from, pi);
    const auto [fb, nb] = run_of(to, pi);
    if (na != nb) return false;
    if (nb == 0) continue;
    const transcription::PhaseMesh& ma = from_nlp.meshes()[p];
    const transcription::PhaseMesh& mb = to_nlp.meshes()[p];
    const std::vector<double> ba = ma.Breakpoints(), bb = mb.Breakpoints();
    for (int k = 0; k < mb.num_intervals(); ++k) {
      const double mid = bb[k] + 0.5 * mb.fractions[k];
      int ko = static_cast<int>(std::upper_bound(ba.begin(), ba.end(), mid) -
                                ba.begin()) -
               1;
      ko = std::clamp(ko, 0, ma.num_intervals() - 1);
      const double ratio = mb.fractions[k] / ma.fractions[ko];
      for (int i = 0; i < nb; ++i)
        out[fb + k * nb + i] = lambda[fa + ko * na + i] * ratio;
    }
  }
  lambda_out = std::move(out);
  return true;
}

}  // namespace vertiplan::nlp
