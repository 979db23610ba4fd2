#include "bench/scp/ipopt_conic.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <map>
#include <set>
#include <vector>

namespace vertiplan::bench {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// Dense rows of a sparse matrix (row -> (col, value)).
std::vector<std::vector<std::pair<int, double>>> Rows(
    const conic::SparseMatrix& m) {
  std::vector<std::vector<std::pair<int, double>>> r(m.rows());
  for (int c = 0; c < m.outerSize(); ++c) {
    for (conic::SparseMatrix::InnerIterator it(m, c); it; ++it) {
      r[it.row()].push_back({c, it.value()});
    }
  }
  return r;
}

class ConicNlp final : public Ipopt::TNLP {
 public:
  ConicNlp(const conic::Problem& p, IpoptConicResult* out)
      : p_(p), out_(out), arow_(Rows(p.A)), grow_(Rows(p.G)) {
    n_ = p.num_variables();
    // Constraints: A rows (=), nonnegative G rows (<= h), then per cone its
    // first row (t >= 0, linear) and the quadratic t^2 - |u|^2 >= 0.
    int row = p.cones.nonnegative;
    for (int k : p.cones.soc) {
      cones_.push_back({row, k});
      row += k;
    }
    m_ = static_cast<int>(arow_.size()) + p.cones.nonnegative +
         2 * static_cast<int>(cones_.size());
    // Hessian pattern: P (lower) and every cone's row outer products.
    for (int c = 0; c < p.P.outerSize(); ++c) {
      for (conic::SparseMatrix::InnerIterator it(p.P, c); it; ++it) {
        hess_[{std::max<int>(it.row(), c), std::min<int>(it.row(), c)}] = 0;
      }
    }
    for (auto [r0, k] : cones_) {
      std::set<int> cols;
      for (int j = 0; j < k; ++j) {
        for (auto [c, v] : grow_[r0 + j]) cols.insert(c);
      }
      for (int a : cols) {
        for (int b : cols) {
          if (a >= b) hess_[{a, b}] = 0;
        }
      }
    }
    int idx = 0;
    for (auto& [key, v] : hess_) v = idx++;
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = n_;
    m = m_;
    nnz_jac = 0;
    for (const auto& r : arow_) nnz_jac += r.size();
    for (int i = 0; i < p_.cones.nonnegative; ++i) nnz_jac += grow_[i].size();
    for (auto [r0, k] : cones_) {
      nnz_jac += grow_[r0].size() + ConeCols(r0, k).size();
    }
    nnz_h = static_cast<Index>(hess_.size());
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl,
                       Number* gu) override {
    for (int i = 0; i < n; ++i) {
      xl[i] = -2e19;
      xu[i] = 2e19;
    }
    int r = 0;
    for (size_t i = 0; i < arow_.size(); ++i, ++r) gl[r] = gu[r] = p_.b[i];
    for (int i = 0; i < p_.cones.nonnegative; ++i, ++r) {
      gl[r] = -2e19;
      gu[r] = p_.h[i];
    }
    for (auto [r0, k] : cones_) {
      gl[r] = -2e19;  // G0 x <= h0, i.e. t >= 0
      gu[r++] = p_.h[r0];
      gl[r] = 0.0;  // t^2 - |u|^2 >= 0
      gu[r++] = 2e19;
    }
    return true;
  }
  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*,
                          Index, bool, Number*) override {
    for (int i = 0; i < n; ++i) x[i] = 0.0;
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    Eigen::Map<const Eigen::VectorXd> xv(x, n);
    f = p_.q.dot(xv) + p_.objective_constant + 0.5 * Quad(xv);
    return true;
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    Eigen::Map<const Eigen::VectorXd> xv(x, n);
    Eigen::Map<Eigen::VectorXd> gv(g, n);
    gv = p_.q;
    for (int c = 0; c < p_.P.outerSize(); ++c) {
      for (conic::SparseMatrix::InnerIterator it(p_.P, c); it; ++it) {
        gv[it.row()] += it.value() * xv[c];
        if (it.row() != c) gv[c] += it.value() * xv[it.row()];
      }
    }
    return true;
  }
  bool eval_g(Index n, const Number* x, bool, Index, Number* g) override {
    int r = 0;
    for (const auto& row : arow_) g[r++] = Dot(row, x);
    for (int i = 0; i < p_.cones.nonnegative; ++i) g[r++] = Dot(grow_[i], x);
    for (auto [r0, k] : cones_) {
      g[r++] = Dot(grow_[r0], x);
      const double t = p_.h[r0] - Dot(grow_[r0], x);
      double s = t * t;
      for (int j = 1; j < k; ++j) {
        const double u = p_.h[r0 + j] - Dot(grow_[r0 + j], x);
        s -= u * u;
      }
      g[r++] = s;
    }
    return true;
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index, Index, Index* ir,
                  Index* jc, Number* v) override {
    int e = 0, r = 0;
    auto put = [&](int row, int col, double val) {
      if (v) {
        v[e++] = val;
      } else {
        ir[e] = row;
        jc[e++] = col;
      }
    };
    for (const auto& row : arow_) {
      for (auto [c, a] : row) put(r, c, a);
      ++r;
    }
    for (int i = 0; i < p_.cones.nonnegative; ++i) {
      for (auto [c, a] : grow_[i]) put(r, c, a);
      ++r;
    }
    for (auto [r0, k] : cones_) {
      for (auto [c, a] : grow_[r0]) put(r, c, a);
      ++r;
      const std::vector<int> cols = ConeCols(r0, k);
      std::map<int, double> grad;
      if (v) {
        // d/dx (t^2 - |u|^2), t = h0 - G0 x, u_j = h_j - G_j x.
        const double t = p_.h[r0] - Dot(grow_[r0], x);
        for (auto [c, a] : grow_[r0]) grad[c] += -2.0 * t * a;
        for (int j = 1; j < k; ++j) {
          const double u = p_.h[r0 + j] - Dot(grow_[r0 + j], x);
          for (auto [c, a] : grow_[r0 + j]) grad[c] += 2.0 * u * a;
        }
      }
      for (int c : cols) put(r, c, v ? grad[c] : 0.0);
      ++r;
    }
    return true;
  }
  bool eval_h(Index n, const Number* x, bool, Number sf, Index m,
              const Number* lambda, bool, Index, Index* ir, Index* jc,
              Number* v) override {
    if (!v) {
      for (const auto& [key, idx] : hess_) {
        ir[idx] = key.first;
        jc[idx] = key.second;
      }
      return true;
    }
    for (size_t i = 0; i < hess_.size(); ++i) v[i] = 0.0;
    for (int c = 0; c < p_.P.outerSize(); ++c) {
      for (conic::SparseMatrix::InnerIterator it(p_.P, c); it; ++it) {
        const int a = std::max<int>(it.row(), c),
                  b = std::min<int>(it.row(), c);
        v[hess_.at({a, b})] += sf * it.value();
      }
    }
    int r = static_cast<int>(arow_.size()) + p_.cones.nonnegative;
    for (auto [r0, k] : cones_) {
      const double lam = lambda[r + 1];
      r += 2;
      // Hessian of t^2 - |u|^2: 2 G0'G0 - 2 sum G_j'G_j.
      for (int j = 0; j < k; ++j) {
        const double sgn = j == 0 ? 2.0 : -2.0;
        for (auto [ca, a] : grow_[r0 + j]) {
          for (auto [cb, b] : grow_[r0 + j]) {
            if (ca < cb) continue;
            v[hess_.at({ca, cb})] += lam * sgn * a * b;
          }
        }
      }
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x,
                         const Number*, const Number*, Index, const Number*,
                         const Number*, Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    out_->solved =
        status == Ipopt::SUCCESS || status == Ipopt::STOP_AT_ACCEPTABLE_POINT;
    out_->status = std::to_string(static_cast<int>(status));
    out_->objective = obj;
    out_->x = Eigen::Map<const Eigen::VectorXd>(x, n);
  }

 private:
  static double Dot(const std::vector<std::pair<int, double>>& row,
                    const Number* x) {
    double s = 0.0;
    for (auto [c, a] : row) s += a * x[c];
    return s;
  }
  double Quad(const Eigen::VectorXd& x) const {
    double q = 0.0;
    for (int c = 0; c < p_.P.outerSize(); ++c) {
      for (conic::SparseMatrix::InnerIterator it(p_.P, c); it; ++it) {
        const double v = it.value() * x[it.row()] * x[c];
        q += it.row() == c ? v : 2.0 * v;
      }
    }
    return q;
  }
  std::vector<int> ConeCols(int r0, int k) const {
    std::set<int> cols;
    for (int j = 0; j < k; ++j) {
      for (auto [c, v] : grow_[r0 + j]) cols.insert(c);
    }
    return {cols.begin(), cols.end()};
  }

  const conic::Problem& p_;
  IpoptConicResult* out_;
  std::vector<std::vector<std::pair<int, double>>> arow_, grow_;
  std::vector<std::pair<int, int>> cones_;
  std::map<std::pair<int, int>, int> hess_;
  int n_ = 0, m_ = 0;
};

}  // namespace

IpoptConicResult SolveWithIpopt(const conic::Problem& problem, double tol) {
  IpoptConicResult out;
  Ipopt::SmartPtr<Ipopt::TNLP> nlp = new ConicNlp(problem, &out);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", tol);
  app->Options()->SetIntegerValue("max_iter", 500);
  // The path rows budget 1e-12 s: absolute feasibility must be that tight.
  app->Options()->SetNumericValue("constr_viol_tol", 1e-13);
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    out.status = "initialize failed";
    return out;
  }
  const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(nlp);
  if (Ipopt::IsValid(app->Statistics())) {
    out.iterations = app->Statistics()->IterationCount();
  }
  if (out.status.empty()) out.status = std::to_string(static_cast<int>(st));
  return out;
}

}  // namespace vertiplan::bench
