#include "solver/missions/vtol_certificate.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "solver/missions/vtol_constraints.h"
#include "solver/transcription/collocation_scheme.h"
#include "solver/verify/rk45.h"

namespace vertiplan::missions {
namespace {

namespace m = models;

double BoxScale(double lo, double hi, double s) {
  double v = s;
  if (std::isfinite(lo)) v = std::max(v, std::abs(lo));
  if (std::isfinite(hi)) v = std::max(v, std::abs(hi));
  return v;
}

// Sharp MOC-2 floor in (x, h): |x| <= X(h) below h2, the surface beyond 2D.
double SharpFloorX(const VtolProcedureVolume& v, double x) {
  const double a = std::abs(x);
  if (a <= v.d_m) return 0.0;
  if (a <= 2.0 * v.d_m) return v.h1_m + (a / v.d_m - 1.0) * (v.h2_m - v.h1_m);
  return std::min(v.SurfaceHeight(a), v.outer_h_m);
}
// Horizontal excess of |y| over the volume's half-width at h (metres).
double LateralExcess(const VtolProcedureVolume& v, double y, double h) {
  return std::max(0.0, std::abs(y) - v.HalfWidthY(h));
}

}  // namespace

std::string VtolCertificateOptions::Validate() const {
  if (samples_per_interval < 1) return "samples_per_interval: must be >= 1";
  if (!(rtol > 0)) return "rtol: must be > 0";
  if (!(defect_tolerance > 0)) return "defect_tolerance: must be > 0";
  if (!(violation_tolerance > 0)) return "violation_tolerance: must be > 0";
  return "";
}

double TiltwingStallAlpha(const m::TiltwingParameters& p) {
  double best = 0.0, best_cl = -1.0;
  for (int i = 0; i <= 6000; ++i) {
    const double a = i * 1e-4;  // 0 .. 0.6 rad
    double cl, cd, cm;
    m::tiltwing_detail::Polar<double>(p, a, &cl, &cd, &cm);
    if (cl > best_cl) {
      best_cl = cl;
      best = a;
    }
  }
  return best;
}

VtolCertificate CertifyVtol(const VtolMission& mission,
                            const ocp::MultiPhaseProblem& problem,
                            const transcription::CollocationSolution& sol,
                            const VtolCertificateOptions& opt,
                            std::vector<VtolPhaseStats>* stats) {
  VtolCertificate c;
  if (std::string e = opt.Validate(); !e.empty()) {
    c.message = "cannot verify: options." + e;
    return c;
  }
  if (sol.phases.size() != problem.phases.size()) {
    c.message = "cannot verify: solution and problem differ in phases";
    return c;
  }
  c.stall_alpha_rad = TiltwingStallAlpha(mission.vehicle);
  const m::TiltwingModel model(mission.vehicle);
  stats->clear();
  const int ppi = transcription::StencilFor(sol.scheme).points_per_interval;
  const int nx = m::kNumTiltwingStates, nu = m::kNumActuators;
  bool integrator_ok = true;
  const VtolEnvelope env = VtolTable4Envelope();
  Eigen::VectorXd rate_lo, rate_hi;  // Table 5 sharp, not the NLP's
  VtolTable5Rates(mission.limits, rate_lo, rate_hi);
  for (size_t p = 0; p < problem.phases.size(); ++p) {
    const ocp::Phase& ph = problem.phases[p];
    const VtolPhaseDefinition& def = mission.phases[p];
    const auto& ps = sol.phases[p];
    const auto* rows = dynamic_cast<const TiltwingPathConstraint*>(
        ph.nonconvex_constraints.empty() ? nullptr
                                         : ph.nonconvex_constraints[0].get());
    VtolPhaseStats st;
    st.name = ph.name;
    st.t0_s = ps.t0;
    st.tf_s = ps.t0 + ps.duration;
    Eigen::VectorXd g(rows ? rows->size() : 0), glo, ghi;
    if (rows) {
      glo = rows->certified_lower();
      ghi = rows->certified_upper();
    }
    auto take = [](double v, const std::string& what, double* worst,
                   std::string* name) {
      if (v > *worst) {
        *worst = v;
        *name = what;
      }
    };
    Eigen::VectorXd xs(nx), us(nu), xp(nx), up(nu), f(nx), empty(0);
    // Dense-grid checks at one flown point.
    auto check = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
      ++c.dense_points;
      const std::string at = ph.name + "/";
      const auto sn = model.state_names();
      for (int j = 0; j < nx; ++j) {
        // Table 4 sharp, not the NLP's backed-off bounds.
        const double lo = j < 9 ? env.lower[j] : ph.state_lower[j];
        const double hi = j < 9 ? env.upper[j] : ph.state_upper[j];
        const double v = std::max({lo - x[j], x[j] - hi, 0.0}) /
                         BoxScale(lo, hi, ph.state_scale[j]);
        take(v, at + sn[j], &c.max_violation, &c.worst_violation);
      }
      for (int j = 0; j < nu; ++j) {
        const double lo = rate_lo[j], hi = rate_hi[j];
        const double v = std::max({lo - u[j], u[j] - hi, 0.0}) /
                         BoxScale(lo, hi, ph.control_scale[j]);
        take(v, at + "rate " + std::to_string(j), &c.max_violation,
             &c.worst_violation);
      }
      if (rows) {
        rows->EvaluateCertified(x, u, g);
        for (int i = 0; i < g.size(); ++i) {
          take(std::max({glo[i] - g[i], g[i] - ghi[i], 0.0}),
               at + rows->RowName(i), &c.max_violation, &c.worst_violation);
        }
      }
      const double h = -x[m::kZ];
      double vol = 0.0;
      if (def.rows.surface) {
        vol = std::max(vol, SharpFloorX(mission.volume, x[m::kX]) - h);
      }
      if (def.rows.lateral && h < mission.volume.h2_m) {
        vol = std::max(vol, LateralExcess(mission.volume, x[m::kY], h));
      }
      take(vol, at + "procedure volume", &c.max_volume_violation_m,
           &c.worst_volume);
      const m::TiltwingLoads<double> loads = model.Loads<double>(x, u);
      st.peak_power_w = std::max(st.peak_power_w, loads.electric_power);
      double blown = 0.0;
      for (double a : loads.blown_alpha) blown = std::max(blown, std::abs(a));
      st.max_blown_alpha_rad = std::max(st.max_blown_alpha_rad, blown);
      double alpha = 0.0;
      if (x.head(3).norm() >= 5.0) {
        alpha = std::atan2(x[m::kW], x[m::kU]) + x[m::kActuator0 + m::kTilt];
        st.max_wing_alpha_rad = std::max(st.max_wing_alpha_rad, alpha);
      }
      return alpha;
    };
    const int intervals = ps.mesh.num_intervals();
    for (int k = 0; k < intervals; ++k) {
      const double hk = ps.duration * ps.mesh.fractions[k];
      // Quadrature of the NLP (Simpson on node, midpoint, node).
      auto power_at = [&](int point) {
        return model.Loads<double>(ps.x.col(point), ps.u.col(point))
            .electric_power;
      };
      if (ppi == 2) {
        st.energy_j +=
            hk / 6.0 *
            (power_at(2 * k) + 4.0 * power_at(2 * k + 1) + power_at(2 * k + 2));
      } else {
        st.energy_j += hk / 2.0 * (power_at(k) + power_at(k + 1));
      }
      // Re-integrate [x; E] across the interval.
      Eigen::VectorXd y(nx + 1);
      y.head(nx) = ps.x.col(k * ppi);
      y[nx] = 0.0;
      const verify::Rhs rhs = [&](double t, const Eigen::VectorXd& yy,
                                  Eigen::VectorXd& yd) {
        sol.SampleInterval(static_cast<int>(p), k, std::clamp(t / hk, 0.0, 1.0),
                           xp, up);
        Eigen::VectorXd xx = yy.head(nx);
        model.Evaluate(xx, up, empty, f);
        yd.resize(nx + 1);
        yd.head(nx) = f;
        yd[nx] = model.Loads<double>(xx, up).electric_power;
      };
      verify::Rk45Options io;
      io.rtol = opt.rtol;
      io.atol = Eigen::VectorXd(nx + 1);
      io.atol.head(nx) = 1e-9 * ph.state_scale;
      io.atol[nx] = 1e-3;
      io.initial_step = hk / 20.0;
      verify::Rk45Stats rs;
      double step = hk / 20.0;
      const int ms = opt.samples_per_interval;
      double prev_alpha = 0.0;
      {
        sol.SampleInterval(static_cast<int>(p), k, 0.0, xp, up);
        xs = y.head(nx);
        prev_alpha = check(xs, up);
      }
      for (int s = 1; s <= ms; ++s) {
        const double ta = hk * (s - 1) / ms, tb = hk * s / ms;
        verify::IntegrateRk45(rhs, ta, tb, y, step, io, &rs);
        sol.SampleInterval(static_cast<int>(p), k, tb / hk, xp, up);
        xs = y.head(nx);
        const double alpha = check(xs, up);
        if (prev_alpha > c.stall_alpha_rad && alpha > c.stall_alpha_rad) {
          st.stall_seconds += tb - ta;
        }
        prev_alpha = alpha;
        for (int j = 0; j < nx; ++j) {
          take(std::abs(xs[j] - xp[j]) / ph.state_scale[j],
               ph.name + "/" + model.state_names()[j] + " interval " +
                   std::to_string(k),
               &c.max_defect, &c.worst_defect);
        }
      }
      integrator_ok = integrator_ok && rs.ok;
      st.energy_flown_j += y[nx];
    }
    st.average_power_w = st.energy_j / std::max(1e-9, st.duration_s());
    // End conditions of the plan.
    const Eigen::VectorXd xf = ps.x.col(ps.num_points() - 1);
    for (int j = 0; j < nx; ++j) {
      const double lo = ph.final.lower[j], hi = ph.final.upper[j];
      const double v = std::max({lo - xf[j], xf[j] - hi, 0.0}) /
                       BoxScale(lo, hi, ph.state_scale[j]);
      take(v, ph.name + "/end " + model.state_names()[j], &c.max_end_violation,
           &c.worst_end);
    }
    if (p == 0) {
      const Eigen::VectorXd x0 = ps.x.col(0);
      for (int j = 0; j < nx; ++j) {
        const double lo = ph.initial.lower[j], hi = ph.initial.upper[j];
        const double v = std::max({lo - x0[j], x0[j] - hi, 0.0}) /
                         BoxScale(lo, hi, ph.state_scale[j]);
        take(v, ph.name + "/start " + model.state_names()[j],
             &c.max_end_violation, &c.worst_end);
      }
    }
    stats->push_back(st);
  }
  std::ostringstream os;
  bool pass = integrator_ok;
  if (!integrator_ok) os << "integrator failed; ";
  if (!(c.max_defect <= opt.defect_tolerance)) {
    pass = false;
    os << "re-integration defect " << c.max_defect << " at " << c.worst_defect
       << " > " << opt.defect_tolerance << "; ";
  }
  const double vol_rel = c.max_volume_violation_m / 10.0;
  if (!(std::max(c.max_violation, vol_rel) <= opt.violation_tolerance)) {
    pass = false;
    os << "constraint "
       << (c.max_violation >= vol_rel ? c.worst_violation : c.worst_volume)
       << " violated by " << std::max(c.max_violation, vol_rel) << " > "
       << opt.violation_tolerance << "; ";
  }
  if (!(c.max_end_violation <= opt.violation_tolerance)) {
    pass = false;
    os << "end condition " << c.worst_end << " missed by "
       << c.max_end_violation << "; ";
  }
  c.passed = pass;
  c.message = pass ? "passed" : os.str();
  return c;
}

}  // namespace vertiplan::missions
