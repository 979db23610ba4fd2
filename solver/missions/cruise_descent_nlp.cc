#include "solver/missions/cruise_descent_nlp.h"

#include <cmath>
#include <exception>
#include <memory>
#include <numbers>

#include "solver/models/ehang184.h"
#include "solver/nlp/ocp_solve.h"
#include "solver/ocp/running_cost.h"

namespace vertiplan::missions {
namespace {

// The EHang 184 equations, driven by (T, theta) instead of (u1, u2).
class Ehang184ThrustPitch final : public ocp::ModelBase<Ehang184ThrustPitch> {
 public:
  explicit Ehang184ThrustPitch(const models::Ehang184Parameters& p)
      : base_(p, false) {}
  std::string_view name() const override { return "ehang184_thrust_pitch"; }
  int num_states() const override { return 4; }
  int num_controls() const override { return 2; }
  std::vector<std::string> state_names() const override {
    return base_.state_names();
  }
  std::vector<std::string> control_names() const override {
    return {"T", "theta"};
  }
  void JacobianPattern(Eigen::Ref<Eigen::MatrixXi> A,
                       Eigen::Ref<Eigen::MatrixXi> B) const override {
    Eigen::MatrixXi b(4, 2);
    base_.JacobianPattern(A, b);
    B.setZero();
    B.bottomRows(2).setOnes();
  }

  template <class S, class X, class U, class P, class O>
  void Dynamics(const X& x, const U& u, const P& p, O& xdot) const {
    using std::cos;
    using std::sin;
    const S thrust = u[0];
    const S theta = u[1];
    Eigen::Matrix<S, 2, 1> u12;
    u12[0] = thrust * sin(theta);
    u12[1] = thrust * cos(theta);
    base_.Dynamics<S>(x, u12, p, xdot);
  }

 private:
  models::Ehang184 base_;
};

}  // namespace

ocp::MultiPhaseProblem BuildCruiseDescentThrustPitch(
    const CruiseDescentSpec& spec) {
  CruiseDescentSpec s = spec;
  s.convexification = Convexification::kQuadratic;
  ocp::MultiPhaseProblem prob = BuildCruiseDescent(s).problem;
  prob.name = "cruise_descent_thrust_pitch";
  auto model = std::make_shared<Ehang184ThrustPitch>(spec.vehicle);
  ocp::QuadraticForm q;
  q.W = Eigen::MatrixXd::Zero(6, 6);
  q.W(4, 4) = 1.0;  // 1/2 T^2
  q.w = Eigen::VectorXd::Zero(6);
  auto cost = std::make_shared<ocp::QuadraticRunningCost>(q);
  const double theta_max = spec.pitch_max_deg * std::numbers::pi / 180.0;
  const double weight = spec.vehicle.mass_kg * spec.vehicle.gravity_mps2;
  for (ocp::Phase& ph : prob.phases) {
    ph.model = model;
    ph.control_lower = Eigen::Vector2d(0.0, -theta_max);
    ph.control_upper = Eigen::Vector2d(spec.thrust_max_n, theta_max);
    ph.control_scale = Eigen::Vector2d(weight, theta_max);
    ph.linear_constraints.clear();  // the pitch cone is now a bound on theta
    std::vector<ocp::SocPathConstraint> keep;
    for (auto& c : ph.soc_constraints) {
      if (c.name == "speed")
        keep.push_back(c);  // the thrust cone is a bound on T
    }
    ph.soc_constraints = keep;
    ph.running_cost = cost;
  }
  return prob;
}

ocp::Trajectory ToThrustPitch(const ocp::Trajectory& in) {
  ocp::Trajectory out = in;
  auto convert = [](Eigen::MatrixXd& u) {
    for (int k = 0; k < u.cols(); ++k) {
      const double u1 = u(0, k), u2 = u(1, k);
      u.col(k) = Eigen::Vector2d(std::hypot(u1, u2), std::atan2(u1, u2));
    }
    u.conservativeResize(2, u.cols());
  };
  for (auto& ph : out.phases) {
    if (ph.u.rows() >= 2) convert(ph.u);
    if (ph.u_mid.rows() >= 2) convert(ph.u_mid);
  }
  return out;
}

double ThrustSquaredIntegral(const ocp::Trajectory& tr, bool thrust_pitch) {
  double total = 0.0;
  constexpr int kSub = 16;
  Eigen::VectorXd u(tr.phases.empty() ? 2 : tr.phases[0].u.rows());
  for (const auto& ph : tr.phases) {
    u.resize(ph.u.rows());
    auto t2 = [&](double t) {
      ph.ControlAt(t, tr.control_interpolation, u);
      return thrust_pitch ? u[0] * u[0] : u[0] * u[0] + u[1] * u[1];
    };
    for (int k = 0; k + 1 < ph.num_nodes(); ++k) {
      const double a = ph.t[k], h = (ph.t[k + 1] - a) / kSub;
      // Nudge inside the interval so node lookups stay on this interval.
      auto at = [&](int i) {
        return t2(a + std::clamp(i * h, 1e-9 * h, kSub * h - 1e-9 * h));
      };
      double sum = at(0) + at(kSub);
      for (int i = 1; i < kSub; ++i) sum += (i % 2 ? 4.0 : 2.0) * at(i);
      total += sum * h / 3.0;
    }
  }
  return total;
}

std::string CruiseDescentNlpOptions::Validate() const {
  if (std::string m = settings.Validate(); !m.empty()) return "settings." + m;
  if (std::string m = mesh.Validate(); !m.empty()) return m;
  if (std::string m = verify.Validate(); !m.empty()) return "verify." + m;
  if (cruise_intervals < 1 || descent_intervals < 1) {
    return "cruise_intervals/descent_intervals: must be >= 1";
  }
  return "";
}

CruiseDescentNlpResult SolveCruiseDescentNlp(
    const CruiseDescentSpec& spec, const CruiseDescentNlpOptions& options) {
  CruiseDescentNlpResult out;
  try {
    if (std::string m = spec.Validate(); !m.empty()) {
      out.refinement.status = nlp::Status::kInvalidInput;
      out.refinement.message = "spec." + m;
      return out;
    }
    if (std::string m = options.Validate(); !m.empty()) {
      out.refinement.status = nlp::Status::kInvalidInput;
      out.refinement.message = "options." + m;
      return out;
    }
    const ocp::MultiPhaseProblem problem = BuildCruiseDescentThrustPitch(spec);
    // Straight-line guess: the SCP setup's, with hover thrust and zero pitch.
    ocp::Trajectory start;
    if (options.warm_start != nullptr) {
      start = options.warm_start_thrust_pitch
                  ? *options.warm_start
                  : ToThrustPitch(*options.warm_start);
    } else {
      CruiseDescentSpec s = spec;
      s.convexification = Convexification::kQuadratic;
      start = ToThrustPitch(BuildCruiseDescent(s).guess);
    }
    nlp::OcpSolveOptions o;
    o.settings = options.settings;
    o.mesh = options.mesh;
    o.refine = options.refine;
    o.initial_intervals = {options.cruise_intervals, options.descent_intervals};
    o.near_solution = options.warm_start != nullptr;
    o.verify = options.verify;
    nlp::OcpSolveResult r = nlp::SolveOcp(problem, start, o);
    out.refinement = std::move(r.refinement);
    out.trajectory = std::move(r.trajectory);
    // The plan as returned (Hermite-Simpson control interpolant). Linear
    // controls through all collocation points were measured to fly worse.
    out.certificate = std::move(r.certificate);
    if (!out.refinement.final.solution.phases.empty()) {
      out.half_thrust_squared = out.refinement.final.objective;
      out.thrust_squared_integral = ThrustSquaredIntegral(out.trajectory, true);
      out.transition_time = out.refinement.final.solution.phases[0].duration;
    }
  } catch (const std::exception& e) {
    out.refinement.status = nlp::Status::kNumericalFailure;
    out.refinement.message = std::string("exception: ") + e.what();
  }
  return out;
}

}  // namespace vertiplan::missions
