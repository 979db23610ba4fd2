#include "solver/verify/runway_certificate.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "solver/verify/rk45.h"

namespace vertiplan::verify {
namespace {

// Alignment cone rows (17), metres; the largest (> 0: outside).
double ConeViolation(const RunwayChecks& c, const Eigen::VectorXd& x) {
  const double pn = x[0], pe = x[1], pd = x[2];
  const double r[4] = {
      -pe + pn * std::tan(c.lat_max_rad), pe - pn * std::tan(c.lat_min_rad),
      -pd + pn * std::tan(c.ver_max_rad), pd - pn * std::tan(c.ver_min_rad)};
  double m = r[0];
  for (double v : r) m = std::max(m, v);
  return m;
}

}  // namespace

RunwayCertificate VerifyRunwayLanding(const ocp::MultiPhaseProblem& problem,
                                      const ocp::Trajectory& traj,
                                      const RunwayChecks& checks,
                                      const RunwayCertificateOptions& opt) {
  RunwayCertificate cert;
  cert.reintegration = Verify(problem, traj, opt.reintegration);
  if (cert.reintegration.message.rfind("cannot verify", 0) == 0) {
    cert.message = cert.reintegration.message;
    return cert;
  }
  cert.min_obstacle_clearance = std::numeric_limits<double>::infinity();
  cert.min_obstacle_clearance_nodes = cert.min_obstacle_clearance;
  Rk45Stats stats;
  for (int p = 0; p < problem.num_phases(); ++p) {
    const ocp::Phase& ph = problem.phases[p];
    const ocp::PhaseTrajectory& pt = traj.phases[p];
    const int nx = ph.num_states(), nu = ph.num_controls();
    const bool last_phase = p + 1 == problem.num_phases();
    Eigen::VectorXd u(nu), f(nx);
    Rk45Options io = opt.reintegration.integrator;
    if (io.atol.size() != nx) {
      io.atol = Eigen::VectorXd::Constant(nx, 1e-10);
      if (ph.state_scale.size() == nx)
        io.atol = io.atol.cwiseProduct(ph.state_scale);
      io.rtol = 1e-10;
    }
    const Rhs rhs = [&](double t, const Eigen::VectorXd& xs,
                        Eigen::VectorXd& xdot) {
      pt.ControlAt(t, traj.control_interpolation, u);
      ph.model->Evaluate(xs, u, ph.parameters, xdot);
    };
    auto check = [&](const Eigen::VectorXd& x, bool node) {
      const double roll = x[checks.roll_index], pitch = x[checks.pitch_index];
      const double re = std::max(roll - ph.state_upper[checks.roll_index],
                                 ph.state_lower[checks.roll_index] - roll);
      const double pe = std::max(pitch - ph.state_upper[checks.pitch_index],
                                 ph.state_lower[checks.pitch_index] - pitch);
      cert.max_roll_excess_rad = std::max(cert.max_roll_excess_rad, re);
      cert.max_pitch_excess_rad = std::max(cert.max_pitch_excess_rad, pe);
      if (node)
        cert.max_roll_excess_nodes_rad =
            std::max(cert.max_roll_excess_nodes_rad, re);
      const bool required =
          (checks.region == RunwayChecks::Region::kFinalPhase && last_phase) ||
          (checks.region == RunwayChecks::Region::kBelowTrigger &&
           -x[2] < checks.trigger_altitude_m - 1.0);  // (20) vanishes at h_c
      if (required) {
        const double v = ConeViolation(checks, x);
        cert.max_alignment_violation_m =
            std::max(cert.max_alignment_violation_m, v);
        if (node) {
          cert.max_alignment_violation_nodes_m =
              std::max(cert.max_alignment_violation_nodes_m, v);
        }
      }
      for (const auto& o : checks.obstacles) {
        const double g = (o.H * (x.head<3>() - o.center)).norm() - 1.0;
        cert.min_obstacle_clearance = std::min(cert.min_obstacle_clearance, g);
        if (node)
          cert.min_obstacle_clearance_nodes =
              std::min(cert.min_obstacle_clearance_nodes, g);
      }
      cert.max_below_ground_m =
          std::max(cert.max_below_ground_m, x[checks.down_index]);
      ++cert.dense_points;
    };
    for (int k = 0; k + 1 < pt.num_nodes(); ++k) {
      Eigen::VectorXd x = pt.x.col(k);
      check(x, true);
      const double t0 = pt.t[k], t1 = pt.t[k + 1];
      const int m = opt.samples_per_interval;
      double h = 0.0;
      for (int s = 0; s < m; ++s) {
        const double a = t0 + (t1 - t0) * s / m;
        const double b =
            s + 1 == m ? t1 - 1e-12 * (t1 - t0) : t0 + (t1 - t0) * (s + 1) / m;
        IntegrateRk45(rhs, a, b, x, h, io, &stats);
        if (s + 1 < m) check(x, false);
      }
      pt.ControlAt(t1, traj.control_interpolation, u);
      ph.model->Evaluate(x, u, ph.parameters, f);
      x += (t1 - (t1 - 1e-12 * (t1 - t0))) * f;
      for (int j = 0; j < nx; ++j) {
        const double sc = ph.state_scale.size() == nx ? ph.state_scale[j] : 1.0;
        cert.max_interval_defect = std::max(
            cert.max_interval_defect, std::abs(x[j] - pt.x(j, k + 1)) / sc);
      }
      cert.max_interval_defect_position_m =
          std::max(cert.max_interval_defect_position_m,
                   (x.head<3>() - pt.x.col(k + 1).head<3>()).norm());
    }
    check(pt.x.col(pt.num_nodes() - 1), true);
  }
  std::ostringstream os;
  bool pass = stats.ok;
  if (!stats.ok) os << "interval integrator failed; ";
  if (!cert.reintegration.passed) {
    pass = false;
    os << "re-integration: " << cert.reintegration.message;
  }
  if (!(cert.max_interval_defect <= opt.defect_tolerance)) {
    pass = false;
    os << "interval defect " << cert.max_interval_defect << " > "
       << opt.defect_tolerance << "; ";
  }
  const double attitude =
      checks.attitude_continuous
          ? std::max(cert.max_roll_excess_rad, cert.max_pitch_excess_rad)
          : cert.max_roll_excess_nodes_rad;
  if (!(attitude <= opt.attitude_tolerance_rad)) {
    pass = false;
    os << "roll/pitch exceed their limits "
       << (checks.attitude_continuous ? "between nodes" : "at nodes") << " by "
       << attitude << " rad; ";
  }
  if (checks.region != RunwayChecks::Region::kNowhere &&
      !(cert.max_alignment_violation_nodes_m <= opt.alignment_tolerance_m)) {
    pass = false;
    os << "alignment cone violated at a node by "
       << cert.max_alignment_violation_nodes_m << " m; ";
  }
  if (!checks.obstacles.empty() &&
      !(cert.min_obstacle_clearance_nodes >= -opt.obstacle_tolerance)) {
    pass = false;
    os << "obstacle clearance at a node " << cert.min_obstacle_clearance_nodes
       << "; ";
  }
  if (!(cert.max_below_ground_m <= opt.ground_tolerance_m)) {
    pass = false;
    os << "the plan passes " << cert.max_below_ground_m
       << " m below the runway's plane; ";
  }
  cert.passed = pass;
  cert.message = pass ? "passed" : os.str();
  return cert;
}

}  // namespace vertiplan::verify
