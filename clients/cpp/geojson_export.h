#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace vertiplan::client {

// The site's reference point, as the request's "site" object carries it
// ({"lat_deg", "lon_deg", "elevation_m", "heading_deg"}).
struct SiteReference {
  double lat_deg = 0.0;      // WGS 84 latitude, [-90, 90]
  double lon_deg = 0.0;      // WGS 84 longitude, [-180, 180]
  double elevation_m = 0.0;  // of the reference point, above mean sea level
  // Course of the approach (runway or approach heading), degrees clockwise
  // from true north, [0, 360): the direction the along-track axis points.
  double heading_deg = 0.0;

  std::string Validate() const;  // "" or "<field>: <rule>"
};

// Reads {"lat_deg", "lon_deg", "elevation_m", "heading_deg"}; elevation and
// heading default to 0. "" or why not.
std::string SiteReferenceFromJson(const nlohmann::json& site,
                                  SiteReference* out);

// Where the trajectory frame sits relative to the reference point.
enum class GeoAnchor {
  // The last sample of the last phase is at the reference point: an
  // approach that ends at the site (cruise_descent lands at the vertiport).
  kEnd,
  // The frame origin (x = y = 0) is the reference point (e.g. a runway
  // threshold for runway-frame missions).
  kOrigin,
};

struct GeoJsonOptions {
  GeoAnchor anchor = GeoAnchor::kEnd;
  int coordinate_decimals = 8;  // about 1 mm in latitude

  std::string Validate() const;
};

// A GeoJSON (RFC 7946) FeatureCollection for a v1 plan response: one
// LineString feature per phase, positions [lon, lat, altitude_m] with the
// altitude above mean sea level (elevation_m + the trajectory's height).
//
// Frame: the trajectory's along-track x (and cross-track y, positive to the
// right of the course; 0 when absent) and height z (or h) are rotated by
// heading_deg into local east/north metres and converted to latitude and
// longitude on a flat earth: north / R_M and east / (R_N cos(mid-latitude)),
// with the WGS 84 meridional (R_M) and normal (R_N) radii of curvature at
// the reference latitude. Distances from the reference point hold to about
// a metre over 20 km (tested against Vincenty's geodesic); the course bends
// by about d tan(lat) / 2R (0.1 deg at 20 km, 48 N). Not for long routes.
//
// Properties per feature: phase, phase_index, t_start_s, t_end_s,
// duration_s, t_s (per vertex), ground_speed_mps and vertical_speed_mps (per
// vertex, from vx/vy/vz when present, else finite differences of position),
// max_ground_speed_mps, altitude_start_m, altitude_end_m.
//
// Returns "" and sets *out, or says why not (no position series, bad site).
std::string ExportGeoJson(const nlohmann::json& plan_response,
                          const SiteReference& site,
                          const GeoJsonOptions& options, nlohmann::json* out);

}  // namespace vertiplan::client
