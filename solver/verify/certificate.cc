#include "solver/verify/certificate.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace vertiplan::verify {
namespace {

double Scale(const Eigen::VectorXd& scale, int j) {
  return scale.size() > j ? scale[j] : 1.0;
}

double BoxScale(double lo, double hi, double s) {
  double m = s;
  if (std::isfinite(lo)) m = std::max(m, std::abs(lo));
  if (std::isfinite(hi)) m = std::max(m, std::abs(hi));
  return m;
}

// Largest relative violation of the phase's convex constraints at (x, u).
double Violation(const ocp::Phase& ph, const Eigen::VectorXd& x,
                 const Eigen::VectorXd& u, std::string* which) {
  double worst = 0.0;
  auto take = [&](double v, const std::string& name) {
    if (v > worst) {
      worst = v;
      *which = ph.name + "/" + name;
    }
  };
  const auto sn = ph.model->state_names();
  const auto cn = ph.model->control_names();
  for (int j = 0; j < x.size(); ++j) {
    const double lo = ph.state_lower[j], hi = ph.state_upper[j];
    const double v = std::max({lo - x[j], x[j] - hi, 0.0});
    take(v / BoxScale(lo, hi, Scale(ph.state_scale, j)), sn[j] + " bound");
  }
  for (int j = 0; j < u.size(); ++j) {
    const double lo = ph.control_lower[j], hi = ph.control_upper[j];
    const double v = std::max({lo - u[j], u[j] - hi, 0.0});
    take(v / BoxScale(lo, hi, Scale(ph.control_scale, j)), cn[j] + " bound");
  }
  for (const auto& lc : ph.linear_constraints) {
    for (int r = 0; r < lc.rows(); ++r) {
      const double val = lc.Cx.row(r).dot(x) + lc.Cu.row(r).dot(u);
      double s = 0.0;
      for (int j = 0; j < x.size(); ++j) {
        s += std::abs(lc.Cx(r, j)) * Scale(ph.state_scale, j);
      }
      for (int j = 0; j < u.size(); ++j) {
        s += std::abs(lc.Cu(r, j)) * Scale(ph.control_scale, j);
      }
      const double v = std::max({lc.lower[r] - val, val - lc.upper[r], 0.0});
      take(v / std::max(s, 1e-300), lc.name);
    }
  }
  for (const auto& sc : ph.soc_constraints) {
    const double t = sc.cx.dot(x) + sc.cu.dot(u) + sc.d;
    const double nrm = (sc.Ax * x + sc.Au * u + sc.a).norm();
    double s = std::abs(sc.d);
    for (int j = 0; j < x.size(); ++j) {
      s = std::max(s, std::abs(sc.cx[j]) * Scale(ph.state_scale, j));
    }
    for (int j = 0; j < u.size(); ++j) {
      s = std::max(s, std::abs(sc.cu[j]) * Scale(ph.control_scale, j));
    }
    take(std::max(nrm - t, 0.0) / std::max(s, 1e-300), sc.name);
  }
  return worst;
}

}  // namespace

std::string VerifyOptions::Validate() const {
  if (samples_per_interval < 1) {
    return "VerifyOptions.samples_per_interval: must be >= 1";
  }
  if (!(integrator.rtol > 0)) return "VerifyOptions.integrator.rtol: > 0";
  if (!(bound_tolerance_rel >= 0)) {
    return "VerifyOptions.bound_tolerance_rel: must be >= 0";
  }
  return "";
}

Certificate Verify(const ocp::MultiPhaseProblem& problem,
                   const ocp::Trajectory& traj, const VerifyOptions& opt) {
  Certificate cert;
  std::string err = opt.Validate();
  if (err.empty()) err = problem.Validate();
  if (err.empty()) err = traj.Validate(problem);
  if (!err.empty()) {
    cert.message = "cannot verify: " + err;
    return cert;
  }
  Eigen::VectorXd x_end;
  std::string worst_planned;
  for (int p = 0; p < problem.num_phases(); ++p) {
    const ocp::Phase& ph = problem.phases[p];
    const ocp::PhaseTrajectory& pt = traj.phases[p];
    const int nx = ph.num_states(), nu = ph.num_controls();
    Eigen::VectorXd x = pt.x.col(0);
    if (p == 0) {
      for (int j = 0; j < nx; ++j) {
        if (ph.initial.is_fixed(j)) x[j] = ph.initial.lower[j];
      }
    } else {
      for (const ocp::Linkage& l : problem.linkages) {
        if (l.to_phase != p) continue;
        for (int j : l.states) x[j] = x_end[j];
      }
    }
    if (cert.max_node_deviation.size() < nx) {
      cert.max_node_deviation = Eigen::VectorXd::Zero(nx);
    }
    Eigen::VectorXd u(nu), xp(nx);
    Rk45Options io = opt.integrator;
    if (io.atol.size() != nx) {
      io.atol = Eigen::VectorXd::Constant(nx, 1e-11);
      for (int j = 0; j < nx; ++j) io.atol[j] *= Scale(ph.state_scale, j);
    }
    const Rhs rhs = [&](double t, const Eigen::VectorXd& xs,
                        Eigen::VectorXd& xdot) {
      pt.ControlAt(t, traj.control_interpolation, u);
      ph.model->Evaluate(xs, u, ph.parameters, xdot);
    };
    double h = 0.0;
    auto check = [&](double t, const Eigen::VectorXd& xs) {
      pt.ControlAt(t, traj.control_interpolation, u);
      std::string which;
      const double v = Violation(ph, xs, u, &which);
      if (v > cert.max_bound_violation_rel) {
        cert.max_bound_violation_rel = v;
        cert.worst_constraint = which;
      }
      pt.StateAt(t, xp);
      pt.ControlAt(t, traj.control_interpolation, u);
      const double vp = Violation(ph, xp, u, &which);
      if (vp > cert.max_bound_violation_planned_rel) {
        cert.max_bound_violation_planned_rel = vp;
        worst_planned = which;
      }
      ++cert.dense_points;
    };
    check(pt.t[0], x);
    for (int k = 0; k + 1 < pt.num_nodes(); ++k) {
      const double t0 = pt.t[k], t1 = pt.t[k + 1];
      const int m = opt.samples_per_interval;
      for (int s = 0; s < m; ++s) {
        const double a = t0 + (t1 - t0) * s / m;
        const double b = s + 1 == m ? t1 : t0 + (t1 - t0) * (s + 1) / m;
        // Stay inside one control piece so the right-hand side is smooth.
        const double tb = s + 1 == m ? b - 1e-12 * (t1 - t0) : b;
        IntegrateRk45(rhs, a, tb, x, h, io, &cert.integrator);
        if (s + 1 == m) {
          pt.ControlAt(b, traj.control_interpolation, u);
          Eigen::VectorXd f(nx);
          ph.model->Evaluate(x, u, ph.parameters, f);
          x += (b - tb) * f;
        }
        check(b, x);
      }
      cert.max_node_deviation.head(nx) =
          cert.max_node_deviation.head(nx).cwiseMax(
              (x - pt.x.col(k + 1)).cwiseAbs());
    }
    x_end = x;
  }
  const ocp::Phase& last = problem.phases.back();
  const ocp::PhaseTrajectory& lt = traj.phases.back();
  Eigen::VectorXd target = lt.x.col(lt.num_nodes() - 1);
  for (int j = 0; j < target.size(); ++j) {
    if (last.final.is_fixed(j)) target[j] = last.final.lower[j];
  }
  cert.terminal_error = x_end - target;

  std::ostringstream os;
  bool pass = cert.integrator.ok;
  if (!cert.integrator.ok) os << "integrator failed; ";
  if (opt.terminal_tolerance.size() == cert.terminal_error.size()) {
    for (int j = 0; j < cert.terminal_error.size(); ++j) {
      if (!(std::abs(cert.terminal_error[j]) <= opt.terminal_tolerance[j])) {
        pass = false;
        os << "terminal " << last.model->state_names()[j] << " error "
           << cert.terminal_error[j] << " > " << opt.terminal_tolerance[j]
           << "; ";
      }
    }
  }
  if (!(cert.max_bound_violation_rel <= opt.bound_tolerance_rel)) {
    pass = false;
    os << "bound " << cert.worst_constraint << " violated by "
       << cert.max_bound_violation_rel << " (relative) > "
       << opt.bound_tolerance_rel << "; ";
  }
  cert.passed = pass;
  cert.message = pass ? "passed" : os.str();
  return cert;
}

}  // namespace vertiplan::verify
