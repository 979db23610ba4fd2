#include "solver/missions/vtol_takeoff.h"

#include <chrono>
#include <cmath>
#include <exception>
#include <limits>

#include "solver/guess/pilot_schedule.h"

namespace vertiplan::missions {
namespace {

namespace m = models;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = M_PI / 180.0;

ocp::BoundaryCondition FreeEnd() {
  return ocp::BoundaryCondition::Free(m::kNumTiltwingStates);
}

void Bound(ocp::BoundaryCondition* bc, int state, double lo, double hi) {
  bc->lower[state] = lo;
  bc->upper[state] = hi;
}

}  // namespace

VtolMission TakeoffMission(const VtolTakeoffSpec& spec,
                           const m::TiltwingParameters& vehicle,
                           const m::TiltwingLimits& limits) {
  VtolMission mi;
  mi.name = "vtol_takeoff";
  mi.vehicle = vehicle;
  mi.limits = limits;
  mi.volume = spec.volume;
  mi.initial_state = guess::TakeoffInitialState(m::TiltwingModel(vehicle));
  mi.initial_state.head(m::kActuator0).setZero();

  VtolPhaseDefinition p1;
  p1.name = "initial_takeoff";
  p1.rows.airspeed_max_mps = spec.v_toss_mps;
  p1.rows.surface = true;
  p1.rows.lateral = true;
  p1.z_min_m = -spec.h_toss_max_m;
  p1.duration = ocp::Duration::Free(2.0, 40.0, 8.0);
  p1.final = FreeEnd();
  p1.end_targets = {
      {VtolEndTarget::kAirspeed, spec.v_toss_mps, spec.v_toss_mps, 0.1}};

  VtolPhaseDefinition p2;
  p2.name = "first_climb";
  p2.rows.airspeed_min_mps = spec.v_toss_mps;
  p2.rows.climb_gradient_min = spec.gradient1;
  p2.rows.surface = true;
  p2.duration = ocp::Duration::Free(2.0, 60.0, 10.0);
  p2.final = FreeEnd();
  Bound(&p2.final, m::kZ, -kInf, -spec.h_climb1_m);
  p2.end_targets = {{m::kZ, -kInf, -spec.h_climb1_m, 1.0}};

  VtolPhaseDefinition p3;
  p3.name = "second_climb";
  p3.rows.climb_gradient_min = spec.gradient2;
  p3.duration = ocp::Duration::Free(5.0, 120.0, 40.0);
  p3.final = FreeEnd();
  Bound(&p3.final, m::kZ, -kInf, -spec.h_climb2_m);
  p3.end_targets = {{m::kZ, -kInf, -spec.h_climb2_m, 1.0},
                    {VtolEndTarget::kAirspeed, spec.v_fto_mps, kInf, 0.1}};

  VtolPhaseDefinition p4;
  p4.name = "turn";
  p4.rows.airspeed_min_mps = spec.v_fto_mps;
  p4.rows.z_rate_max_mps = 0.0;  // w_c < 0: climbing
  p4.duration = ocp::Duration::Free(5.0, 80.0, 20.0);
  p4.final = FreeEnd();
  const Eigen::Vector3d& w = spec.waypoint_n;
  Bound(&p4.final, m::kX, w.x(), w.x());
  Bound(&p4.final, m::kY, w.y(), w.y());
  Bound(&p4.final, m::kZ, w.z(), w.z());
  Bound(&p4.final, m::kPsi, spec.waypoint_heading_rad,
        spec.waypoint_heading_rad);
  Bound(&p4.final, m::kPhi, -1.0 * kDeg, 1.0 * kDeg);
  p4.end_targets = {
      {m::kX, w.x(), w.x(), 1.0},
      {m::kY, w.y(), w.y(), 1.0},
      {m::kZ, w.z(), w.z(), 1.0},
      {m::kPsi, spec.waypoint_heading_rad, spec.waypoint_heading_rad, kDeg},
      {m::kPhi, -kDeg, kDeg, kDeg}};
  mi.phases = {p1, p2, p3, p4};
  return mi;
}

VtolGuess TakeoffFlownGuess(const VtolTakeoffSpec& spec,
                            const m::TiltwingParameters& vehicle, int nodes) {
  const auto t0 = std::chrono::steady_clock::now();
  VtolGuess g;
  const m::TiltwingModel model(vehicle);
  const std::vector<guess::FlightRecord> recs =
      guess::FlyTakeoff(model, spec, guess::FlightSimOptions{});
  for (size_t p = 0; p < recs.size(); ++p) {
    if (recs[p].status != guess::FlightStatus::kReachedEnd) {
      g.message = "take-off phase " + std::to_string(p + 1) +
                  " flight: " + guess::ToString(recs[p].status);
      break;
    }
    g.phases.push_back(guess::Resample(recs[p], nodes));
    RatesFromActuatorStates(&g.phases.back());
  }
  g.ok = g.phases.size() == 4;
  if (g.ok) g.message = "flown";
  g.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
          .count();
  return g;
}

VtolGuess TakeoffStraightLineGuess(const VtolTakeoffSpec& spec,
                                   const m::TiltwingParameters& vehicle,
                                   int nodes) {
  VtolGuess g;
  const Eigen::VectorXd x0 =
      guess::TakeoffInitialState(m::TiltwingModel(vehicle));
  std::vector<Eigen::VectorXd> ends(5, x0);
  auto set = [&](int i, double u, double x, double y, double h, double psi) {
    ends[i][m::kU] = u;
    ends[i][m::kX] = x;
    ends[i][m::kY] = y;
    ends[i][m::kZ] = -h;
    ends[i][m::kPsi] = psi;
  };
  const double xw = spec.waypoint_n.x(), yw = spec.waypoint_n.y();
  set(1, spec.v_toss_mps, 10.0, 0.0, spec.h_toss_max_m - 4.0, 0.0);
  set(2, 30.0, 300.0, 0.0, spec.h_climb1_m, 0.0);
  set(3, spec.v_fto_mps, 0.8 * xw, 0.0, spec.h_climb2_m, 0.0);
  set(4, spec.v_fto_mps, xw, yw, -spec.waypoint_n.z(),
      spec.waypoint_heading_rad);
  g.phases = StraightLineGuess(ends, {8.0, 10.0, 40.0, 20.0}, nodes);
  g.ok = true;
  g.message = "straight line";
  return g;
}

VtolResult SolveVtolTakeoff(const VtolTakeoffSpec& spec,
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
    const VtolGuess g = kind == VtolGuessKind::kFlown
                            ? TakeoffFlownGuess(spec, vehicle, nodes)
                            : TakeoffStraightLineGuess(spec, vehicle, nodes);
    if (!g.ok) {
      out.status = VtolStatus::kFailed;
      out.message = "guess: " + g.message;
      out.times.guess_s = g.seconds;
      out.times.total_s = g.seconds;
      return out;
    }
    VtolMission mission = TakeoffMission(spec, vehicle);
    for (size_t p = 0; p < mission.phases.size(); ++p) {
      mission.phases[p].duration.guess = g.phases[p].duration();
    }
    out = SolveVtolMission(mission, g.phases, options);
    out.times.guess_s = g.seconds;
    out.times.total_s += g.seconds;
  } catch (const std::exception& e) {
    out.status = VtolStatus::kFailed;
    out.message = std::string("exception: ") + e.what();
  }
  return out;
}

}  // namespace vertiplan::missions
