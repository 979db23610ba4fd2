// Prints the INDI-flown take-off phases (and, with a 4th argument, the
// landing phases): per phase status, times, energy, samples of the state.
//   tiltwing_guess_report [X Y Z [landing]]   (waypoint of take-off phase 4)
// Environment: NS = samples per phase, NOGUARD, FILTER (measurement filter on),
// KN.
#include <cstdio>

#include "solver/guess/pilot_schedule.h"

using namespace vertiplan;
int main(int argc, char** argv) {
  const models::TiltwingModel model;
  guess::FlightSimOptions opt;
  if (getenv("NOGUARD")) opt.indi.limits.total_power_max_w = 1e9;
  if (getenv("FILTER")) opt.indi.filter_measurements = true;
  if (getenv("TP")) opt.indi.tilt_penalty = atof(getenv("TP"));
  if (getenv("FR")) opt.indi.flap_range_rad = atof(getenv("FR"));
  if (getenv("KN")) opt.indi.null_space_gain = atof(getenv("KN"));
  missions::VtolTakeoffSpec to;
  missions::VtolLandingSpec la;
  if (argc > 3) to.waypoint_n = {atof(argv[1]), atof(argv[2]), atof(argv[3])};
  for (int which = 0; which < (argc > 4 ? 2 : 1); ++which) {
    auto recs = which == 0 ? guess::FlyTakeoff(model, to, opt)
                           : guess::FlyLanding(model, la, opt);
    for (auto& r : recs) {
      const int n = r.num_samples();
      std::printf("%s phase: status %s t %.1f..%.1f E %.2f MJ sat %d\n",
                  which ? "land" : "to", guess::ToString(r.status), r.t[0],
                  r.t[n - 1], r.energy_j / 1e6, r.saturated_steps);
      for (int k = 0; k < n;
           k += std::max(1, n / (getenv("NS") ? atoi(getenv("NS")) : 12))) {
        auto x = r.x.col(k);
        std::printf(
            "  t %6.1f X %7.1f Y %6.1f h %6.1f u %5.1f v %5.1f w %5.1f phi "
            "%5.1f th %5.1f psi %5.1f w %5.0f %5.0f %5.0f %5.0f dw %5.1f da "
            "%5.1f de %5.1f P %5.0f\n",
            r.t[k], x[9], x[10], -x[11], x[0], x[1], x[2], x[6] * 57.3,
            x[7] * 57.3, x[8] * 57.3, x[12], x[13], x[14], x[15], x[16] * 57.3,
            x[17] * 57.3, x[18] * 57.3, r.electric_power_w[k] / 1e3);
      }
      {
        Eigen::VectorXd mx = r.x.rowwise().maxCoeff(),
                        mn = r.x.rowwise().minCoeff();
        std::printf(
            "  range u %.1f..%.1f v %.1f..%.1f w %.1f..%.1f p %.1f..%.1f q "
            "%.1f..%.1f r %.1f..%.1f phi %.1f..%.1f th %.1f..%.1f\n",
            mn[0], mx[0], mn[1], mx[1], mn[2], mx[2], mn[3] * 57.3,
            mx[3] * 57.3, mn[4] * 57.3, mx[4] * 57.3, mn[5] * 57.3,
            mx[5] * 57.3, mn[6] * 57.3, mx[6] * 57.3, mn[7] * 57.3,
            mx[7] * 57.3);
      }
      auto x = r.final_state();
      std::printf("  end X %7.1f Y %6.1f h %6.1f V %5.1f psi %5.1f\n", x[9],
                  x[10], -x[11], x.head(3).norm(), x[8] * 57.3);
    }
  }
}
