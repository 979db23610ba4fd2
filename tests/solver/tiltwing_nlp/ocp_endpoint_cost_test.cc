// nlp::OcpSolveOptions::endpoint_costs: a smooth endpoint term joins the
// phase cost. Single integrator x' = u on [0, 1], x(0) = 0, free end,
// J = 1/2 int u^2 + w/2 (x(1) - 1)^2: u = x(1) = w / (1 + w).
#include <gtest/gtest.h>

#include <memory>

#include "solver/nlp/ocp_solve.h"
#include "solver/ocp/running_cost.h"

namespace vertiplan {
namespace {

class Integrator final : public ocp::ModelBase<Integrator> {
 public:
  std::string_view name() const override { return "integrator"; }
  int num_states() const override { return 1; }
  int num_controls() const override { return 1; }
  std::vector<std::string> state_names() const override { return {"x"}; }
  std::vector<std::string> control_names() const override { return {"u"}; }
  template <class S, class X, class U, class P, class O>
  void Dynamics(const X& /*x*/, const U& u, const P& /*p*/, O& xdot) const {
    xdot[0] = u[0];
  }
};

struct Terminal {
  double w;
  template <class S>
  S operator()(const Eigen::Matrix<S, -1, 1>& e) const {
    const S d = e[1] - 1.0;  // e = [x0; xf; duration]
    return 0.5 * w * d * d;
  }
};

ocp::MultiPhaseProblem Problem() {
  ocp::MultiPhaseProblem prob;
  ocp::Phase ph;
  ph.name = "one";
  ph.model = std::make_shared<Integrator>();
  ph.parameters = Eigen::VectorXd(0);
  ph.duration = ocp::Duration::Fixed(1.0);
  ph.initial = ocp::BoundaryCondition::Fixed(Eigen::VectorXd::Zero(1));
  ph.final = ocp::BoundaryCondition::Free(1);
  ph.state_lower = Eigen::VectorXd::Constant(1, -10);
  ph.state_upper = Eigen::VectorXd::Constant(1, 10);
  ph.control_lower = Eigen::VectorXd::Constant(1, -10);
  ph.control_upper = Eigen::VectorXd::Constant(1, 10);
  ocp::QuadraticForm q;
  q.W = Eigen::MatrixXd::Zero(2, 2);
  q.W(1, 1) = 1.0;
  q.w = Eigen::VectorXd::Zero(2);
  ph.running_cost = std::make_shared<ocp::QuadraticRunningCost>(q);
  prob.phases.push_back(ph);
  return prob;
}

ocp::Trajectory Guess() {
  ocp::Trajectory g;
  ocp::PhaseTrajectory pt;
  pt.t = Eigen::Vector2d(0.0, 1.0);
  pt.x = Eigen::MatrixXd::Zero(1, 2);
  pt.u = Eigen::MatrixXd::Zero(1, 2);
  g.phases.push_back(pt);
  return g;
}

TEST(OcpEndpointCost, SoftTerminalTargetMatchesAnalyticOptimum) {
  for (double w : {1.0, 4.0}) {
    nlp::OcpSolveOptions o;
    o.refine = false;
    o.initial_intervals = {4};
    o.endpoint_costs = {
        std::make_shared<transcription::EndpointFunctionOf<Terminal>>(
            Terminal{w}, 1)};
    const nlp::OcpSolveResult r = nlp::SolveOcp(Problem(), Guess(), o);
    ASSERT_TRUE(r.is_solved()) << r.refinement.message;
    const double c = w / (1.0 + w);
    const auto& pt = r.trajectory.phases[0];
    EXPECT_NEAR(pt.x(0, pt.num_nodes() - 1), c, 1e-6);
    EXPECT_NEAR(r.refinement.final.objective,
                0.5 * c * c + 0.5 * w * (c - 1) * (c - 1), 1e-6);
  }
}

TEST(OcpEndpointCost, WithoutTheTermTheEndStaysAtRestAndSizesAreChecked) {
  nlp::OcpSolveOptions o;
  o.refine = false;
  o.initial_intervals = {4};
  const nlp::OcpSolveResult r = nlp::SolveOcp(Problem(), Guess(), o);
  ASSERT_TRUE(r.is_solved());
  EXPECT_NEAR(r.trajectory.phases[0].x(0, 4), 0.0, 1e-8);
  o.endpoint_costs = {nullptr, nullptr};
  EXPECT_EQ(nlp::SolveOcp(Problem(), Guess(), o).refinement.status,
            nlp::Status::kInvalidInput);
  o.endpoint_costs = {
      std::make_shared<transcription::EndpointFunctionOf<Terminal>>(
          Terminal{1.0}, 2)};
  EXPECT_EQ(nlp::SolveOcp(Problem(), Guess(), o).refinement.status,
            nlp::Status::kInvalidInput);
}

TEST(OcpEndpointCost, LimitedMemoryHessianReachesTheSameOptimum) {
  nlp::OcpSolveOptions o;
  o.refine = false;
  o.initial_intervals = {4};
  o.settings.exact_hessian = false;
  o.endpoint_costs = {
      std::make_shared<transcription::EndpointFunctionOf<Terminal>>(
          Terminal{1.0}, 1)};
  const nlp::OcpSolveResult r = nlp::SolveOcp(Problem(), Guess(), o);
  ASSERT_TRUE(r.is_solved()) << r.refinement.message;
  EXPECT_NEAR(r.trajectory.phases[0].x(0, 4), 0.5, 1e-6);
}

}  // namespace
}  // namespace vertiplan
