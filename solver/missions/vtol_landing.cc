#include "solver/missions/vtol_landing.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>

#include "solver/guess/pilot_schedule.h"
#include "solver/models/tiltwing_trim.h"

namespace vertiplan::missions {
namespace {

namespace m = models;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = M_PI / 180.0;
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct PathPoint {
  double x, h, v;
};

// x along the centreline where the LDP sits: inside the approach surface
// at h_ldp with a 30 % margin of the available distance.
double LdpDistance(const VtolLandingSpec& s) {
  const auto& v = s.volume;
  const double room = 2.0 * v.d_m + (s.h_ldp_m - v.h2_m) / v.slope;
  return 0.7 * room;
}

// Samples the polyline by time (speed linear in arc length between
// points, at least 0.5 m/s for the clock) on `nodes` nodes; fills position,
// speed and path angle.
void SamplePath(const std::vector<PathPoint>& pts, int nodes,
                Eigen::VectorXd* t, Eigen::MatrixXd* xhvg) {
  std::vector<double> ts = {0.0}, ss = {0.0};
  std::vector<PathPoint> fine = {pts[0]};
  std::vector<double> gam = {0.0};
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    const double dx = pts[i + 1].x - pts[i].x, dh = pts[i + 1].h - pts[i].h;
    const double len = std::hypot(dx, dh);
    const int n = 200;
    for (int k = 1; k <= n; ++k) {
      const double a = static_cast<double>(k) / n;
      const PathPoint p{pts[i].x + a * dx, pts[i].h + a * dh,
                        pts[i].v + a * (pts[i + 1].v - pts[i].v)};
      const double vm = std::max(0.5, 0.5 * (p.v + fine.back().v));
      ts.push_back(ts.back() + len / n / vm);
      fine.push_back(p);
      gam.push_back(std::atan2(dh, std::max(std::abs(dx), 1e-9)));
    }
  }
  gam[0] = gam[1];
  t->resize(nodes);
  xhvg->resize(4, nodes);
  size_t j = 0;
  for (int k = 0; k < nodes; ++k) {
    const double tk = ts.back() * k / (nodes - 1);
    while (j + 2 < ts.size() && ts[j + 1] < tk) ++j;
    const double a =
        std::clamp((tk - ts[j]) / std::max(1e-12, ts[j + 1] - ts[j]), 0.0, 1.0);
    (*t)[k] = tk;
    (*xhvg)(0, k) = fine[j].x + a * (fine[j + 1].x - fine[j].x);
    (*xhvg)(1, k) = fine[j].h + a * (fine[j + 1].h - fine[j].h);
    (*xhvg)(2, k) = fine[j].v + a * (fine[j + 1].v - fine[j].v);
    (*xhvg)(3, k) = gam[j + 1];
  }
}

}  // namespace

VtolMission LandingMission(const VtolLandingSpec& spec,
                           const m::TiltwingParameters& vehicle,
                           const m::TiltwingLimits& limits) {
  VtolMission mi;
  mi.name = "vtol_landing";
  mi.vehicle = vehicle;
  mi.limits = limits;
  mi.volume = spec.volume;
  mi.initial_state =
      guess::LandingInitialState(m::TiltwingModel(vehicle), spec);

  VtolPhaseDefinition p1;
  p1.name = "approach";
  p1.rows.surface = true;
  p1.duration = ocp::Duration::Free(5.0, 120.0, 27.0);
  p1.final = ocp::BoundaryCondition::Free(m::kNumTiltwingStates);
  p1.final.lower[m::kZ] = p1.final.upper[m::kZ] = -spec.h_ldp_m;
  p1.end_targets = {{m::kZ, -spec.h_ldp_m, -spec.h_ldp_m, 1.0},
                    {VtolEndTarget::kAirspeed, -kInf, spec.v_ref_mps, 0.1}};

  VtolPhaseDefinition p2;
  p2.name = "landing";
  p2.rows.airspeed_max_mps = spec.v_ref_mps;
  p2.rows.surface = true;
  p2.rows.lateral = true;
  p2.rows.z_rate_max_mps = spec.max_sink_mps;
  p2.duration = ocp::Duration::Free(5.0, 80.0, 17.0);
  p2.final = ocp::BoundaryCondition::Free(m::kNumTiltwingStates);
  for (int i = 0; i < m::kActuator0; ++i) {
    p2.final.lower[i] = p2.final.upper[i] = 0.0;
    const double scale = i < 3 ? 0.1 : (i < 9 ? kDeg : 0.1);
    p2.end_targets.push_back({i, 0.0, 0.0, scale});
  }
  mi.phases = {p1, p2};
  return mi;
}

VtolGuess LandingTrimGuess(const VtolLandingSpec& spec,
                           const m::TiltwingParameters& vehicle, int nodes) {
  const Clock::time_point t0 = Clock::now();
  VtolGuess g;
  const m::TiltwingModel model(vehicle);
  const m::TiltwingLimits lim;
  const auto& vol = spec.volume;
  const double x_ldp = -LdpDistance(spec);
  const double h_mid =
      std::max(vol.SurfaceHeight(2.0 * vol.d_m + 24.0) + 5.0, vol.h2_m + 5.0);
  const std::vector<std::vector<PathPoint>> paths = {
      {{spec.start_n.x(), -spec.start_n.z(), spec.start_speed_mps},
       {x_ldp, spec.h_ldp_m, spec.v_ref_mps}},
      {{x_ldp, spec.h_ldp_m, spec.v_ref_mps},
       {-(2.0 * vol.d_m + 24.0), h_mid, 8.0},
       {0.0, vol.h2_m, 0.5},
       {0.0, 0.0, 0.0}}};
  double t_start = 0.0;
  // Trims continued from the pad outwards (phase 2 backwards, then 1).
  std::array<double, 3> diff_guess = {M_PI / 2, 232.0, 218.0};
  std::array<double, 3> elev_guess = {8.0 * kDeg, 170.0, 0.0};
  std::vector<ocp::PhaseTrajectory> out(2);
  std::array<double, m::kNumActuators> last{};
  bool have_last = false;
  for (int p = 1; p >= 0; --p) {
    Eigen::VectorXd t;
    Eigen::MatrixXd xhvg;
    SamplePath(paths[p], nodes, &t, &xhvg);
    ocp::PhaseTrajectory& pt = out[p];
    pt.t = t;
    pt.x.resize(m::kNumTiltwingStates, nodes);
    pt.u = Eigen::MatrixXd::Zero(m::kNumActuators, nodes);
    for (int k = nodes - 1; k >= 0; --k) {
      const double v = xhvg(2, k), gamma = xhvg(3, k);
      m::TiltwingTrim tr;
      if (v < 36.0) {
        tr = m::TrimTiltwing(model, v, m::TrimMode::kDifferentialThrust,
                             diff_guess, gamma);
        if (tr.converged) {
          diff_guess = {tr.actuators[m::kTilt], tr.actuators[0],
                        tr.actuators[2]};
        }
      } else {
        tr = m::TrimTiltwing(model, v, m::TrimMode::kElevator, elev_guess,
                             gamma);
        if (tr.converged) {
          elev_guess = {tr.actuators[m::kTilt], tr.actuators[0],
                        tr.actuators[m::kElevator]};
        }
      }
      if (tr.converged) {
        last = tr.actuators;
        have_last = true;
      }
      if (!have_last) {
        g.message = "no trim at the pad";
        return g;
      }
      Eigen::VectorXd x = m::TrimState(v, gamma, last);
      x[m::kX] = xhvg(0, k);
      x[m::kZ] = -xhvg(1, k);
      pt.x.col(k) = x;
    }
    for (int k = 0; k + 1 < nodes; ++k) {
      const double dt = std::max(1e-6, t[k + 1] - t[k]);
      for (int a = 0; a < m::kNumActuators; ++a) {
        const double r =
            (pt.x(m::kActuator0 + a, k + 1) - pt.x(m::kActuator0 + a, k)) / dt;
        const double rmax = a < 4           ? lim.omega_rate_max
                            : a == m::kTilt ? lim.tilt_rate_max
                                            : lim.flap_rate_max;
        pt.u(a, k) = std::clamp(r, -rmax, rmax);
      }
    }
  }
  // The start is the mission's fixed state; phase 2 follows phase 1 in time.
  out[0].x.col(0).head(m::kActuator0) =
      guess::LandingInitialState(model, spec).head(m::kActuator0);
  out[1].t.array() += out[0].end_time() - t_start;
  // The rest state at the pad.
  out[1].x.col(nodes - 1).head(m::kActuator0).setZero();
  g.phases = out;
  g.ok = true;
  g.message = "trim sequence";
  g.seconds = Since(t0);
  return g;
}

VtolGuess LandingFlownGuess(const VtolLandingSpec& spec,
                            const m::TiltwingParameters& vehicle, int nodes) {
  const Clock::time_point t0 = Clock::now();
  VtolGuess g;
  const m::TiltwingModel model(vehicle);
  const std::vector<guess::FlightRecord> recs =
      guess::FlyLanding(model, spec, guess::FlightSimOptions{});
  for (size_t p = 0; p < recs.size(); ++p) {
    if (recs[p].status != guess::FlightStatus::kReachedEnd) {
      g.message = "landing phase " + std::to_string(p + 1) +
                  " flight: " + guess::ToString(recs[p].status);
      break;
    }
    g.phases.push_back(guess::Resample(recs[p], nodes));
    RatesFromActuatorStates(&g.phases.back());
  }
  g.ok = g.phases.size() == 2;
  if (g.ok) g.message = "flown";
  g.seconds = Since(t0);
  return g;
}

VtolGuess LandingStraightLineGuess(const VtolLandingSpec& spec,
                                   const m::TiltwingParameters& vehicle,
                                   int nodes) {
  VtolGuess g;
  const m::TiltwingModel model(vehicle);
  const Eigen::VectorXd x0 = guess::LandingInitialState(model, spec);
  Eigen::VectorXd hover = guess::TakeoffInitialState(model);
  Eigen::VectorXd mid = x0;
  mid[m::kU] = spec.v_ref_mps;
  mid[m::kX] = -LdpDistance(spec);
  mid[m::kZ] = -spec.h_ldp_m;
  g.phases = StraightLineGuess({x0, mid, hover}, {27.0, 17.0}, nodes);
  g.ok = true;
  g.message = "straight line";
  return g;
}

VtolResult SolveVtolLanding(const VtolLandingSpec& spec,
                            const VtolSolveOptions& options, VtolGuessKind kind,
                            const m::TiltwingParameters& vehicle) {
  VtolResult out;
  try {
    if (std::string e = spec.Validate(); !e.empty()) {
      out.status = VtolStatus::kInvalidInput;
      out.message = "spec." + e;
      return out;
    }
    const int nodes = 41;
    VtolGuess g;
    std::string note;
    if (kind == VtolGuessKind::kFlown) {
      g = LandingFlownGuess(spec, vehicle, nodes);
      if (!g.ok) {
        note = g.message + "; ";
        const double flown_s = g.seconds;
        g = LandingTrimGuess(spec, vehicle, nodes);
        g.seconds += flown_s;
      }
    } else {
      g = LandingStraightLineGuess(spec, vehicle, nodes);
    }
    if (!g.ok) {
      out.status = VtolStatus::kFailed;
      out.message = "guess: " + note + g.message;
      return out;
    }
    VtolMission mission = LandingMission(spec, vehicle);
    for (size_t p = 0; p < mission.phases.size(); ++p) {
      mission.phases[p].duration.guess = g.phases[p].duration();
    }
    out = SolveVtolMission(mission, g.phases, options);
    out.message = "guess: " + note + g.message + "; " + out.message;
    out.times.guess_s = g.seconds;
    out.times.total_s += g.seconds;
  } catch (const std::exception& e) {
    out.status = VtolStatus::kFailed;
    out.message = std::string("exception: ") + e.what();
  }
  return out;
}

}  // namespace vertiplan::missions
