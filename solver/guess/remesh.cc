#include "solver/guess/remesh.h"

#include <cmath>

namespace vertiplan::guess {
namespace {

double Duration(const ocp::Trajectory& t) {
  double d = 0.0;
  for (const auto& p : t.phases) d += p.duration();
  return d;
}

// Control of `src` at `time` with `nu_out` rows.
Eigen::VectorXd ControlOf(const ocp::PhaseTrajectory& src,
                          ocp::ControlInterpolation interp, double time,
                          int nu_out) {
  Eigen::VectorXd u(src.u.rows());
  src.ControlAt(time, interp, u);
  if (u.size() == nu_out) return u;
  Eigen::VectorXd out = Eigen::VectorXd::Zero(nu_out);
  const int n = std::min<int>(nu_out, static_cast<int>(u.size()));
  out.head(n) = u.head(n);
  if (nu_out == 3 && u.size() == 2) out[2] = u[0] * u[0] + u[1] * u[1];
  return out;
}

}  // namespace

std::string RemeshOnto(const ocp::Trajectory& source, ocp::Trajectory* target) {
  if (source.num_phases() != target->num_phases() || source.num_phases() == 0) {
    return "warm start has " + std::to_string(source.num_phases()) +
           " phases, the request " + std::to_string(target->num_phases());
  }
  for (int p = 0; p < source.num_phases(); ++p) {
    const auto& s = source.phases[p];
    const auto& t = target->phases[p];
    if (s.x.rows() != t.x.rows() || s.num_nodes() < 2 || t.num_nodes() < 2 ||
        s.x.cols() != s.num_nodes() || s.u.cols() != s.num_nodes() ||
        !(s.duration() > 0.0)) {
      return "warm start phase " + std::to_string(p) +
             " does not match the request's states or is degenerate";
    }
    if (s.u.rows() != t.u.rows() && !((s.u.rows() == 2 && t.u.rows() == 3) ||
                                      (s.u.rows() == 3 && t.u.rows() == 2))) {
      return "warm start phase " + std::to_string(p) + " has " +
             std::to_string(s.u.rows()) + " controls, the request " +
             std::to_string(t.u.rows());
    }
  }
  const double total_src = Duration(source);
  const double total_dst = Duration(*target);
  if (!(total_src > 0.0) || !(total_dst > 0.0)) {
    return "warm start or request has no duration";
  }
  const double scale = total_dst / total_src;
  const int nx = static_cast<int>(target->phases[0].x.rows());
  // Boundary mismatch, spread linearly over the whole mission.
  Eigen::VectorXd x0_src = source.phases.front().x.col(0);
  Eigen::VectorXd xf_src =
      source.phases.back().x.col(source.phases.back().num_nodes() - 1);
  Eigen::VectorXd x0_dst = target->phases.front().x.col(0);
  Eigen::VectorXd xf_dst =
      target->phases.back().x.col(target->phases.back().num_nodes() - 1);
  Eigen::VectorXd d0 = x0_dst - x0_src, df = xf_dst - xf_src;

  ocp::Trajectory out = *target;
  double t_dst = target->phases.front().start_time();
  double elapsed_src = 0.0;
  Eigen::VectorXd x(nx);
  for (int p = 0; p < out.num_phases(); ++p) {
    const auto& s = source.phases[p];
    auto& o = out.phases[p];
    const auto& g = target->phases[p];
    const double dur_src = s.duration();
    const double g0 = g.start_time(), gd = g.duration();
    const int n = g.num_nodes();
    const int nu = static_cast<int>(g.u.rows());
    for (int k = 0; k < n; ++k) {
      const double tau =
          gd > 0.0 ? (g.t[k] - g0) / gd : static_cast<double>(k) / (n - 1);
      const double ts = s.start_time() + tau * dur_src;
      s.StateAt(ts, x);
      const double global = (elapsed_src + tau * dur_src) / total_src;
      o.t[k] = t_dst + tau * dur_src * scale;
      o.x.col(k) = x + (1.0 - global) * d0 + global * df;
      o.u.col(k) = ControlOf(s, source.control_interpolation, ts, nu);
    }
    if (o.u_mid.cols() == n - 1 && o.u_mid.rows() == nu) {
      for (int k = 0; k + 1 < n; ++k) {
        const double tm = 0.5 * (o.t[k] + o.t[k + 1]);
        const double tau = (tm - o.t[0]) / (o.t[n - 1] - o.t[0]);
        o.u_mid.col(k) = ControlOf(s, source.control_interpolation,
                                   s.start_time() + tau * dur_src, nu);
      }
    }
    t_dst += dur_src * scale;
    elapsed_src += dur_src;
  }
  *target = std::move(out);
  return "";
}

}  // namespace vertiplan::guess
