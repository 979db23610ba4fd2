#include "bench/conic/ipopt_socp.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <chrono>
#include <vector>

namespace vertiplan::conic::bench {

namespace {

using Ipopt::Index;
using Ipopt::Number;
using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

class SocpNlp : public Ipopt::TNLP {
 public:
  explicit SocpNlp(const Problem& pr) : pr_(pr) {
    n_ = pr.num_variables();
    A_ = pr.A;
    G_ = pr.G;
    A_.makeCompressed();
    G_.makeCompressed();
    // Lower triangle of P (from the stored upper triangle).
    if (pr.P.nonZeros() > 0) {
      for (int j = 0; j < pr.P.outerSize(); ++j) {
        for (SparseMatrix::InnerIterator it(pr.P, j); it; ++it) {
          if (it.row() <= j) {
            p_entries_.push_back({j, static_cast<int>(it.row()), it.value()});
          }
        }
      }
    }
    int off = pr.cones.nonnegative;
    for (int k : pr.cones.soc) {
      soc_off_.push_back(off);
      soc_dim_.push_back(k);
      off += k;
    }
    // Constraint order: equalities, orthant rows, then per cone its linear
    // t-row and its quadratic row.
    m_ = static_cast<int>(A_.rows()) + pr.cones.nonnegative +
         2 * static_cast<int>(soc_dim_.size());
    // Variable support of each cone (for the quadratic Jacobian/Hessian).
    std::vector<int> mark(n_, -1);
    for (size_t c = 0; c < soc_dim_.size(); ++c) {
      std::vector<int> sup;
      for (int r = soc_off_[c]; r < soc_off_[c] + soc_dim_[c]; ++r) {
        for (RowMatrix::InnerIterator it(G_, r); it; ++it) {
          if (mark[it.col()] != static_cast<int>(c)) {
            mark[it.col()] = static_cast<int>(c);
            sup.push_back(static_cast<int>(it.col()));
          }
        }
      }
      support_.push_back(sup);
    }
  }

  double objective = 0.0;
  Eigen::VectorXd x_opt;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = n_;
    m = m_;
    long nj = A_.nonZeros();
    for (int i = 0; i < pr_.cones.nonnegative; ++i) {
      nj += G_.outerIndexPtr()[i + 1] - G_.outerIndexPtr()[i];
    }
    for (size_t c = 0; c < soc_dim_.size(); ++c) {
      const int r = soc_off_[c];
      nj += G_.outerIndexPtr()[r + 1] - G_.outerIndexPtr()[r];
      nj += static_cast<long>(support_[c].size());
    }
    long nh = static_cast<long>(p_entries_.size());
    for (const auto& s : support_) {
      nh += static_cast<long>(s.size() * (s.size() + 1) / 2);
    }
    nnz_jac = static_cast<Index>(nj);
    nnz_h = static_cast<Index>(nh);
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl,
                       Number* gu) override {
    for (int j = 0; j < n; ++j) {
      xl[j] = -2e19;
      xu[j] = 2e19;
    }
    int r = 0;
    for (int i = 0; i < A_.rows(); ++i, ++r) gl[r] = gu[r] = pr_.b[i];
    for (int i = 0; i < pr_.cones.nonnegative; ++i, ++r) {
      gl[r] = -2e19;
      gu[r] = pr_.h[i];
    }
    for (size_t c = 0; c < soc_dim_.size(); ++c) {
      gl[r] = -2e19;  // G_t x <= h_t  (s_0 >= 0)
      gu[r++] = pr_.h[soc_off_[c]];
      gl[r] = 0.0;  // s_0^2 - ||s_1||^2 >= 0
      gu[r++] = 2e19;
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*,
                          Number*, Index, bool, Number*) override {
    for (int j = 0; j < n; ++j) x[j] = 0.0;
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    double v = pr_.objective_constant;
    for (int j = 0; j < n; ++j) v += pr_.q[j] * x[j];
    for (const auto& e : p_entries_) {
      v += (e.row == e.col ? 0.5 : 1.0) * e.value * x[e.row] * x[e.col];
    }
    f = v;
    return true;
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    for (int j = 0; j < n; ++j) g[j] = pr_.q[j];
    for (const auto& e : p_entries_) {
      g[e.row] += e.value * x[e.col];
      if (e.row != e.col) g[e.col] += e.value * x[e.row];
    }
    return true;
  }

  double Slack(const Number* x, int r) const {
    double s = pr_.h[r];
    for (RowMatrix::InnerIterator it(G_, r); it; ++it) {
      s -= it.value() * x[it.col()];
    }
    return s;
  }

  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    int r = 0;
    for (int i = 0; i < A_.rows(); ++i, ++r) {
      double v = 0.0;
      for (RowMatrix::InnerIterator it(A_, i); it; ++it) {
        v += it.value() * x[it.col()];
      }
      g[r] = v;
    }
    for (int i = 0; i < pr_.cones.nonnegative; ++i, ++r) {
      g[r] = pr_.h[i] - Slack(x, i);
    }
    for (size_t c = 0; c < soc_dim_.size(); ++c) {
      const int o = soc_off_[c];
      const double s0 = Slack(x, o);
      g[r++] = pr_.h[o] - s0;
      double q = s0 * s0;
      for (int k = 1; k < soc_dim_[c]; ++k) {
        const double sk = Slack(x, o + k);
        q -= sk * sk;
      }
      g[r++] = q;
    }
    return true;
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index, Index, Index* irow,
                  Index* jcol, Number* values) override {
    int t = 0, r = 0;
    auto linear_row = [&](const RowMatrix& M, int i, double sign) {
      for (RowMatrix::InnerIterator it(M, i); it; ++it) {
        if (values) {
          values[t] = sign * it.value();
        } else {
          irow[t] = r;
          jcol[t] = static_cast<Index>(it.col());
        }
        ++t;
      }
      ++r;
    };
    for (int i = 0; i < A_.rows(); ++i) linear_row(A_, i, 1.0);
    for (int i = 0; i < pr_.cones.nonnegative; ++i) linear_row(G_, i, 1.0);
    std::vector<double>& grad = grad_;
    grad.assign(n, 0.0);
    for (size_t c = 0; c < soc_dim_.size(); ++c) {
      const int o = soc_off_[c];
      linear_row(G_, o, 1.0);
      if (values) {
        // d/dx (s0^2 - ||s1||^2) = -2 s0 G_0 + 2 sum s_k G_k.
        for (int k = 0; k < soc_dim_[c]; ++k) {
          const double sk = Slack(x, o + k);
          const double w = (k == 0 ? -2.0 : 2.0) * sk;
          for (RowMatrix::InnerIterator it(G_, o + k); it; ++it) {
            grad[it.col()] += w * it.value();
          }
        }
      }
      for (int j : support_[c]) {
        if (values) {
          values[t] = grad[j];
          grad[j] = 0.0;
        } else {
          irow[t] = r;
          jcol[t] = j;
        }
        ++t;
      }
      ++r;
    }
    return true;
  }

  bool eval_h(Index n, const Number*, bool, Number obj_factor, Index,
              const Number* lambda, bool, Index, Index* irow, Index* jcol,
              Number* values) override {
    int t = 0;
    for (const auto& e : p_entries_) {
      if (values) {
        values[t] = obj_factor * e.value;
      } else {
        irow[t] = e.row;
        jcol[t] = e.col;
      }
      ++t;
    }
    const int base = static_cast<int>(A_.rows()) + pr_.cones.nonnegative;
    std::vector<double>& col = grad_;
    col.assign(n, 0.0);
    for (size_t c = 0; c < soc_dim_.size(); ++c) {
      const auto& sup = support_[c];
      const double lam = values ? lambda[base + 2 * c + 1] : 0.0;
      // Hessian of s0^2 - ||s1||^2: 2 (g0 g0' - sum g_k g_k').
      if (values) {
        dense_.assign(sup.size() * sup.size(), 0.0);
        for (size_t a = 0; a < sup.size(); ++a) pos_[sup[a]] = static_cast<int>(a);
        for (int k = 0; k < soc_dim_[c]; ++k) {
          const double w = (k == 0 ? 2.0 : -2.0) * lam;
          const int r = soc_off_[c] + k;
          for (RowMatrix::InnerIterator ia(G_, r); ia; ++ia) {
            for (RowMatrix::InnerIterator ib(G_, r); ib; ++ib) {
              dense_[pos_[ia.col()] * sup.size() + pos_[ib.col()]] +=
                  w * ia.value() * ib.value();
            }
          }
        }
      }
      for (size_t a = 0; a < sup.size(); ++a) {
        for (size_t b = 0; b < sup.size(); ++b) {
          const int i = sup[a], j = sup[b];
          if (i < j) continue;
          if (values) {
            values[t] = dense_[a * sup.size() + b];
          } else {
            irow[t] = i;
            jcol[t] = j;
          }
          ++t;
        }
      }
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x,
                         const Number*, const Number*, Index, const Number*,
                         const Number*, Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    objective = obj;
    x_opt = Eigen::Map<const Eigen::VectorXd>(x, n);
  }

  void Prepare() { pos_.assign(n_, 0); }

 private:
  struct Entry {
    int row, col;  // lower triangle: row >= col
    double value;
  };
  const Problem& pr_;
  int n_ = 0, m_ = 0;
  RowMatrix A_, G_;
  std::vector<Entry> p_entries_;
  std::vector<int> soc_off_, soc_dim_;
  std::vector<std::vector<int>> support_;
  std::vector<double> grad_, dense_;
  std::vector<int> pos_;
};

const char* StatusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    default:
      return "other";
  }
}

}  // namespace

IpoptResult SolveWithIpopt(const Problem& problem,
                           const IpoptOptions& options) {
  IpoptResult res;
  Ipopt::SmartPtr<SocpNlp> nlp = new SocpNlp(problem);
  nlp->Prepare();
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetNumericValue("tol", options.tol);
  app->Options()->SetIntegerValue("max_iter", options.max_iterations);
  app->Options()->SetIntegerValue("print_level", options.print_level);
  app->Options()->SetStringValue("sb", "yes");
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    res.status = "initialize_failed";
    return res;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(nlp);
  res.solve_time_s = std::chrono::duration<double>(
                         std::chrono::steady_clock::now() - t0)
                         .count();
  res.status = StatusName(st);
  res.ok = st == Ipopt::Solve_Succeeded ||
           st == Ipopt::Solved_To_Acceptable_Level;
  res.objective = nlp->objective;
  res.x = nlp->x_opt;
  if (Ipopt::IsValid(app->Statistics())) {
    res.iterations = app->Statistics()->IterationCount();
  }
  return res;
}

}  // namespace vertiplan::conic::bench
