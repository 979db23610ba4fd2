#pragma once

#include <IpTNLP.hpp>

#include "solver/nlp/interpolant_rows.h"
#include "solver/nlp/result.h"
#include "solver/nlp/settings.h"
#include "solver/transcription/collocation.h"

namespace vertiplan::nlp {

// The transcribed NLP as an Ipopt TNLP. Records the iteration history, polls
// the cancel callback every iteration and stores the final point into `result`.
// The rows of `extra` (may be empty) follow the collocation's rows; their
// multipliers start from `extra_lambda` (zeros if its size differs) and end in
// result.lambda_interpolant (result.lambda holds the collocation's).
class IpoptProblem final : public Ipopt::TNLP {
 public:
  IpoptProblem(transcription::Collocation& nlp, const Settings& settings,
               Eigen::VectorXd start, Eigen::VectorXd lambda,
               Eigen::VectorXd z_lower, Eigen::VectorXd z_upper,
               const InterpolantRows& extra, Eigen::VectorXd extra_lambda,
               Result& result);

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac,
                    Ipopt::Index& nnz_h, IndexStyleEnum& style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u,
                       Ipopt::Index m, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override;
  bool get_scaling_parameters(Ipopt::Number& obj_scaling, bool& use_x_scaling,
                              Ipopt::Index n, Ipopt::Number* x_scaling,
                              bool& use_g_scaling, Ipopt::Index m,
                              Ipopt::Number* g_scaling) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x,
                          bool init_z, Ipopt::Number* z_L, Ipopt::Number* z_U,
                          Ipopt::Index m, bool init_lambda,
                          Ipopt::Number* lambda) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
              Ipopt::Number& obj) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
                   Ipopt::Number* grad) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
              Ipopt::Index m, Ipopt::Number* g) override;
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
                  Ipopt::Index m, Ipopt::Index nele, Ipopt::Index* rows,
                  Ipopt::Index* cols, Ipopt::Number* values) override;
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
              Ipopt::Number obj_factor, Ipopt::Index m,
              const Ipopt::Number* lambda, bool new_lambda, Ipopt::Index nele,
              Ipopt::Index* rows, Ipopt::Index* cols,
              Ipopt::Number* values) override;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n,
                         const Ipopt::Number* x, const Ipopt::Number* z_L,
                         const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number* g, const Ipopt::Number* lambda,
                         Ipopt::Number obj_value,
                         const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* ip_cq) override;
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter,
                             Ipopt::Number obj, Ipopt::Number inf_pr,
                             Ipopt::Number inf_du, Ipopt::Number mu,
                             Ipopt::Number d_norm,
                             Ipopt::Number regularization_size,
                             Ipopt::Number alpha_du, Ipopt::Number alpha_pr,
                             Ipopt::Index ls_trials,
                             const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override;

  bool cancelled() const { return cancelled_; }
  bool deadline_passed() const { return deadline_passed_; }

 private:
  transcription::Collocation& nlp_;
  const Settings& settings_;
  Eigen::VectorXd start_, lambda_, z_lower_, z_upper_;
  const InterpolantRows& extra_;
  Eigen::VectorXd extra_lambda_;
  Result& result_;
  bool cancelled_ = false;
  bool deadline_passed_ = false;
};

}  // namespace vertiplan::nlp
