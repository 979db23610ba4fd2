#include "clients/cpp/geojson_export.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "clients/cpp/trajectory_channels.h"

namespace vertiplan::client {

using nlohmann::json;

namespace {

constexpr double kWgs84A = 6378137.0;
constexpr double kWgs84E2 = 6.69437999014e-3;
constexpr double kDegToRad = std::numbers::pi / 180.0;

double Round(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(v * scale) / scale;
}

bool Finite(double v) { return std::isfinite(v); }

// Derivative of y with respect to t at every sample (one-sided at the ends,
// central inside). Zero for a single sample or zero-length intervals.
std::vector<double> Differentiate(const std::vector<double>& t,
                                  const std::vector<double>& y) {
  const std::size_t n = t.size();
  std::vector<double> d(n, 0.0);
  if (n < 2) return d;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t lo = i == 0 ? 0 : i - 1;
    const std::size_t hi = i + 1 == n ? n - 1 : i + 1;
    const double dt = t[hi] - t[lo];
    d[i] = dt > 0.0 ? (y[hi] - y[lo]) / dt : 0.0;
  }
  return d;
}

}  // namespace

std::string SiteReference::Validate() const {
  if (!Finite(lat_deg) || lat_deg < -90.0 || lat_deg > 90.0) {
    return "lat_deg: must be in [-90, 90]";
  }
  if (std::abs(lat_deg) > 89.0) {
    return "lat_deg: within 1 degree of a pole the flat-earth export is not "
           "valid";
  }
  if (!Finite(lon_deg) || lon_deg < -180.0 || lon_deg > 180.0) {
    return "lon_deg: must be in [-180, 180]";
  }
  if (!Finite(elevation_m) || elevation_m < -500.0 || elevation_m > 9000.0) {
    return "elevation_m: must be in [-500, 9000]";
  }
  if (!Finite(heading_deg) || heading_deg < 0.0 || heading_deg >= 360.0) {
    return "heading_deg: must be in [0, 360)";
  }
  return "";
}

std::string SiteReferenceFromJson(const json& site, SiteReference* out) {
  if (!site.is_object()) return "site: must be an object";
  SiteReference s;
  struct Field {
    const char* name;
    double* value;
    bool required;
  };
  for (const Field& f :
       {Field{"lat_deg", &s.lat_deg, true}, Field{"lon_deg", &s.lon_deg, true},
        Field{"elevation_m", &s.elevation_m, false},
        Field{"heading_deg", &s.heading_deg, false}}) {
    auto it = site.find(f.name);
    if (it == site.end()) {
      if (f.required) return std::string("site/") + f.name + ": required";
      continue;
    }
    if (!it->is_number()) {
      return std::string("site/") + f.name + ": must be a number";
    }
    *f.value = it->get<double>();
  }
  if (auto why = s.Validate(); !why.empty()) return "site/" + why;
  *out = s;
  return "";
}

std::string GeoJsonOptions::Validate() const {
  if (coordinate_decimals < 0 || coordinate_decimals > 12) {
    return "coordinate_decimals: must be in [0, 12]";
  }
  return "";
}

std::string ExportGeoJson(const json& plan_response, const SiteReference& site,
                          const GeoJsonOptions& options, json* out) {
  if (auto why = site.Validate(); !why.empty()) return "site: " + why;
  if (auto why = options.Validate(); !why.empty()) return why;
  if (!plan_response.is_object() || !plan_response.contains("trajectory")) {
    return "plan response has no \"trajectory\"";
  }
  std::vector<PhaseChannels> phases;
  if (auto why = ReadPhases(plan_response["trajectory"], &phases);
      !why.empty()) {
    return why;
  }

  struct Local {
    std::vector<double> along, cross, up;
  };
  std::vector<Local> local(phases.size());
  for (std::size_t p = 0; p < phases.size(); ++p) {
    const PhaseChannels& ph = phases[p];
    const auto* x = ph.Find({"x", "s", "along_track", "downrange"});
    const auto* z = ph.Find({"z", "h", "alt", "altitude", "height", "up"});
    if (x == nullptr || z == nullptr) {
      return "phase \"" + ph.name +
             "\" has no along-track position (x) and height (z or h)";
    }
    const auto* y = ph.Find({"y", "cross_track", "crossrange"});
    local[p].along = *x;
    local[p].up = *z;
    local[p].cross = y ? *y : std::vector<double>(x->size(), 0.0);
  }

  double along0 = 0.0, cross0 = 0.0;
  if (options.anchor == GeoAnchor::kEnd) {
    const Local& last = local.back();
    if (last.along.empty()) return "last phase has no samples";
    along0 = last.along.back();
    cross0 = last.cross.back();
  }

  const double lat0 = site.lat_deg * kDegToRad;
  const double s = std::sin(lat0);
  const double w = std::sqrt(1.0 - kWgs84E2 * s * s);
  const double r_normal = kWgs84A / w;
  const double r_meridian = kWgs84A * (1.0 - kWgs84E2) / (w * w * w);
  const double psi = site.heading_deg * kDegToRad;
  const double sp = std::sin(psi), cp = std::cos(psi);

  json features = json::array();
  for (std::size_t p = 0; p < phases.size(); ++p) {
    const PhaseChannels& ph = phases[p];
    const auto& t = ph.series.at("t");
    const Local& l = local[p];
    json coords = json::array();
    std::vector<double> east(t.size()), north(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double a = l.along[i] - along0;
      const double c = l.cross[i] - cross0;
      east[i] = a * sp + c * cp;
      north[i] = a * cp - c * sp;
      const double lat = site.lat_deg + north[i] / r_meridian / kDegToRad;
      // Mid-latitude: the parallel's radius where the displacement runs.
      const double lat_mid = 0.5 * (lat0 + lat * kDegToRad);
      const double lon =
          site.lon_deg + east[i] / (r_normal * std::cos(lat_mid)) / kDegToRad;
      coords.push_back({Round(lon, options.coordinate_decimals),
                        Round(lat, options.coordinate_decimals),
                        Round(site.elevation_m + l.up[i], 3)});
    }
    const auto* vx = ph.Find({"vx", "v_along", "ground_speed"});
    const auto* vy = ph.Find({"vy", "v_cross"});
    const auto* vz = ph.Find({"vz", "vertical_speed", "climb_rate"});
    const std::vector<double> dx = vx ? *vx : Differentiate(t, l.along);
    const std::vector<double> dy = vy ? *vy : Differentiate(t, l.cross);
    const std::vector<double> dz = vz ? *vz : Differentiate(t, l.up);
    json ground = json::array(), vertical = json::array(),
         times = json::array();
    double max_ground = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double g = std::hypot(dx[i], dy[i]);
      max_ground = std::max(max_ground, g);
      ground.push_back(Round(g, 4));
      vertical.push_back(Round(dz[i], 4));
      times.push_back(t[i]);
    }
    json props = {
        {"phase", ph.name},
        {"phase_index", p},
        {"t_start_s", t.front()},
        {"t_end_s", t.back()},
        {"duration_s", t.back() - t.front()},
        {"t_s", std::move(times)},
        {"ground_speed_mps", std::move(ground)},
        {"vertical_speed_mps", std::move(vertical)},
        {"max_ground_speed_mps", Round(max_ground, 4)},
        {"altitude_start_m", site.elevation_m + l.up.front()},
        {"altitude_end_m", site.elevation_m + l.up.back()},
        {"speeds_from", vx ? "trajectory" : "finite_differences"},
    };
    features.push_back(
        {{"type", "Feature"},
         {"geometry", {{"type", "LineString"}, {"coordinates", coords}}},
         {"properties", std::move(props)}});
  }

  json fc = {{"type", "FeatureCollection"}, {"features", std::move(features)}};
  // A foreign member (RFC 7946 §6.1) saying how the positions were made.
  fc["vertiplan"] = {
      {"request_id", plan_response.value("request_id", "")},
      {"status", plan_response.value("status", "")},
      {"site",
       {{"lat_deg", site.lat_deg},
        {"lon_deg", site.lon_deg},
        {"elevation_m", site.elevation_m},
        {"heading_deg", site.heading_deg}}},
      {"anchor", options.anchor == GeoAnchor::kEnd ? "end" : "origin"},
      {"projection", "flat-earth ENU tangent at the site, WGS 84 radii"},
  };
  *out = std::move(fc);
  return "";
}

}  // namespace vertiplan::client
