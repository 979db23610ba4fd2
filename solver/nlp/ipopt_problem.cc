#include "solver/nlp/ipopt_problem.h"

#include <algorithm>
#include <cmath>

namespace vertiplan::nlp {

IpoptProblem::IpoptProblem(transcription::Collocation& nlp,
                           const Settings& settings, Eigen::VectorXd start,
                           Eigen::VectorXd lambda, Eigen::VectorXd z_lower,
                           Eigen::VectorXd z_upper,
                           const InterpolantRows& extra,
                           Eigen::VectorXd extra_lambda, Result& result)
    : nlp_(nlp),
      settings_(settings),
      start_(std::move(start)),
      lambda_(std::move(lambda)),
      z_lower_(std::move(z_lower)),
      z_upper_(std::move(z_upper)),
      extra_(extra),
      extra_lambda_(std::move(extra_lambda)),
      result_(result) {
  if (extra_lambda_.size() != extra_.size())
    extra_lambda_.setZero(extra_.size());
}

bool IpoptProblem::get_nlp_info(Ipopt::Index& n, Ipopt::Index& m,
                                Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                                IndexStyleEnum& style) {
  n = nlp_.num_variables();
  m = nlp_.num_constraints() + extra_.size();
  nnz_jac = nlp_.jacobian_nnz() + 3 * extra_.size();
  nnz_h = nlp_.hessian_nnz();
  style = C_STYLE;
  return true;
}

bool IpoptProblem::get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l,
                                   Ipopt::Number* x_u, Ipopt::Index m,
                                   Ipopt::Number* g_l, Ipopt::Number* g_u) {
  Eigen::VectorXd vl, vu, gl, gu;
  nlp_.Bounds(vl, vu, gl, gu);
  // Ipopt's "no bound" is +-1e19 by default.
  auto put = [](const Eigen::VectorXd& src, Ipopt::Number* dst) {
    for (Eigen::Index i = 0; i < src.size(); ++i)
      dst[i] = std::clamp(src[i], -1e19, 1e19);
  };
  put(vl, x_l);
  put(vu, x_u);
  put(gl, g_l);
  put(gu, g_u);
  const int m0 = nlp_.num_constraints();
  for (int r = 0; r < extra_.size(); ++r) {
    g_l[m0 + r] = std::clamp(extra_.lower[r], -1e19, 1e19);
    g_u[m0 + r] = std::clamp(extra_.upper[r], -1e19, 1e19);
  }
  return true;
}

bool IpoptProblem::get_scaling_parameters(Ipopt::Number& obj_scaling,
                                          bool& use_x_scaling, Ipopt::Index n,
                                          Ipopt::Number* x_scaling,
                                          bool& use_g_scaling, Ipopt::Index m,
                                          Ipopt::Number* g_scaling) {
  Eigen::VectorXd vs, gs;
  nlp_.Scales(vs, gs);
  for (Ipopt::Index i = 0; i < n; ++i) x_scaling[i] = 1.0 / vs[i];
  const int m0 = nlp_.num_constraints();
  for (Ipopt::Index i = 0; i < m0; ++i) g_scaling[i] = 1.0 / gs[i];
  for (int r = 0; r < extra_.size(); ++r)
    g_scaling[m0 + r] = 1.0 / extra_.scale[r];
  use_x_scaling = use_g_scaling = true;
  double j = std::abs(nlp_.Objective(start_.data()));
  obj_scaling = 1.0 / std::max(1.0, j);
  return true;
}

bool IpoptProblem::get_starting_point(Ipopt::Index n, bool init_x,
                                      Ipopt::Number* x, bool init_z,
                                      Ipopt::Number* z_L, Ipopt::Number* z_U,
                                      Ipopt::Index m, bool init_lambda,
                                      Ipopt::Number* lambda) {
  if (init_x) std::copy(start_.data(), start_.data() + n, x);
  if (init_z) {
    if (z_lower_.size() != n || z_upper_.size() != n) return false;
    std::copy(z_lower_.data(), z_lower_.data() + n, z_L);
    std::copy(z_upper_.data(), z_upper_.data() + n, z_U);
  }
  if (init_lambda) {
    const int m0 = nlp_.num_constraints();
    if (lambda_.size() != m0 || m != m0 + extra_.size()) return false;
    std::copy(lambda_.data(), lambda_.data() + m0, lambda);
    std::copy(extra_lambda_.data(), extra_lambda_.data() + extra_.size(),
              lambda + m0);
  }
  return true;
}

bool IpoptProblem::eval_f(Ipopt::Index, const Ipopt::Number* x, bool,
                          Ipopt::Number& obj) {
  obj = nlp_.Objective(x);
  return std::isfinite(obj);
}

bool IpoptProblem::eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool,
                               Ipopt::Number* grad) {
  nlp_.Gradient(x, grad);
  return true;
}

bool IpoptProblem::eval_g(Ipopt::Index, const Ipopt::Number* x, bool,
                          Ipopt::Index, Ipopt::Number* g) {
  nlp_.Constraints(x, g);
  extra_.Evaluate(x, g + nlp_.num_constraints());
  return true;
}

bool IpoptProblem::eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool,
                              Ipopt::Index, Ipopt::Index, Ipopt::Index* rows,
                              Ipopt::Index* cols, Ipopt::Number* values) {
  const int nnz0 = nlp_.jacobian_nnz();
  if (values == nullptr) {
    nlp_.JacobianStructure(rows, cols);
    extra_.Structure(nlp_.num_constraints(), rows + nnz0, cols + nnz0);
  } else {
    nlp_.JacobianValues(x, values);
    extra_.Values(x, values + nnz0);
  }
  return true;
}

bool IpoptProblem::eval_h(Ipopt::Index, const Ipopt::Number* x, bool,
                          Ipopt::Number obj_factor, Ipopt::Index,
                          const Ipopt::Number* lambda, bool, Ipopt::Index,
                          Ipopt::Index* rows, Ipopt::Index* cols,
                          Ipopt::Number* values) {
  if (values == nullptr) {
    nlp_.HessianStructure(rows, cols);
  } else {
    nlp_.HessianValues(x, obj_factor, lambda, values);
    extra_.AddHessian(lambda + nlp_.num_constraints(), values);
  }
  return true;
}

void IpoptProblem::finalize_solution(
    Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
    const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
    const Ipopt::Number* g, const Ipopt::Number* lambda,
    Ipopt::Number obj_value, const Ipopt::IpoptData*,
    Ipopt::IpoptCalculatedQuantities*) {
  result_.x = Eigen::Map<const Eigen::VectorXd>(x, n);
  result_.z_lower = Eigen::Map<const Eigen::VectorXd>(z_L, n);
  result_.z_upper = Eigen::Map<const Eigen::VectorXd>(z_U, n);
  const int m0 = nlp_.num_constraints();
  result_.lambda = Eigen::Map<const Eigen::VectorXd>(lambda, m0);
  result_.lambda_interpolant =
      Eigen::Map<const Eigen::VectorXd>(lambda + m0, m - m0);
  result_.objective = obj_value;
  Eigen::VectorXd vl, vu, gl, gu;
  nlp_.Bounds(vl, vu, gl, gu);
  double viol = 0.0;
  for (Ipopt::Index i = 0; i < m0; ++i) {
    viol = std::max({viol, gl[i] - g[i], g[i] - gu[i]});
  }
  for (int r = 0; r < extra_.size(); ++r) {
    viol = std::max(
        {viol, extra_.lower[r] - g[m0 + r], g[m0 + r] - extra_.upper[r]});
  }
  for (Ipopt::Index i = 0; i < n; ++i)
    viol = std::max({viol, vl[i] - x[i], x[i] - vu[i]});
  result_.primal_infeasibility = viol;
}

bool IpoptProblem::intermediate_callback(
    Ipopt::AlgorithmMode mode, Ipopt::Index iter, Ipopt::Number obj,
    Ipopt::Number inf_pr, Ipopt::Number inf_du, Ipopt::Number mu, Ipopt::Number,
    Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Index,
    const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) {
  result_.history.push_back(IterationRecord{
      iter, obj, inf_pr, inf_du, mu, mode == Ipopt::RestorationPhaseMode});
  if (settings_.cancel && settings_.cancel()) {
    cancelled_ = true;
    return false;
  }
  if (settings_.deadline &&
      std::chrono::steady_clock::now() >= *settings_.deadline) {
    deadline_passed_ = true;
    return false;
  }
  return true;
}

}  // namespace vertiplan::nlp
