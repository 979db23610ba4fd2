#include "clients/cpp/geojson_export.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/clients/cpp/scripted_server.h"

namespace vertiplan::client {
namespace {

using nlohmann::json;

constexpr double kDeg = std::numbers::pi / 180.0;

// Vincenty's inverse formula on WGS 84: the geodesic distance and initial
// bearing from (lat1, lon1) to (lat2, lon2). An independent check of the
// flat-earth conversion.
struct Geodesic {
  double distance_m;
  double bearing_deg;
};
Geodesic Vincenty(double lat1, double lon1, double lat2, double lon2) {
  const double a = 6378137.0, f = 1.0 / 298.257223563, b = a * (1.0 - f);
  const double L = (lon2 - lon1) * kDeg;
  const double U1 = std::atan((1.0 - f) * std::tan(lat1 * kDeg));
  const double U2 = std::atan((1.0 - f) * std::tan(lat2 * kDeg));
  const double sU1 = std::sin(U1), cU1 = std::cos(U1);
  const double sU2 = std::sin(U2), cU2 = std::cos(U2);
  double lambda = L, sin_s = 0, cos_s = 0, sigma = 0, cos2a = 0, cos2sm = 0;
  for (int i = 0; i < 200; ++i) {
    const double sl = std::sin(lambda), cl = std::cos(lambda);
    sin_s = std::hypot(cU2 * sl, cU1 * sU2 - sU1 * cU2 * cl);
    if (sin_s == 0.0) return {0.0, 0.0};
    cos_s = sU1 * sU2 + cU1 * cU2 * cl;
    sigma = std::atan2(sin_s, cos_s);
    const double sin_a = cU1 * cU2 * sl / sin_s;
    cos2a = 1.0 - sin_a * sin_a;
    cos2sm = cos2a != 0.0 ? cos_s - 2.0 * sU1 * sU2 / cos2a : 0.0;
    const double C = f / 16.0 * cos2a * (4.0 + f * (4.0 - 3.0 * cos2a));
    const double next =
        L +
        (1.0 - C) * f * sin_a *
            (sigma +
             C * sin_s * (cos2sm + C * cos_s * (-1.0 + 2.0 * cos2sm * cos2sm)));
    if (std::abs(next - lambda) < 1e-13) {
      lambda = next;
      break;
    }
    lambda = next;
  }
  const double u2 = cos2a * (a * a - b * b) / (b * b);
  const double A =
      1.0 + u2 / 16384.0 * (4096.0 + u2 * (-768.0 + u2 * (320.0 - 175.0 * u2)));
  const double B =
      u2 / 1024.0 * (256.0 + u2 * (-128.0 + u2 * (74.0 - 47.0 * u2)));
  const double ds =
      B * sin_s *
      (cos2sm + B / 4.0 *
                    (cos_s * (-1.0 + 2.0 * cos2sm * cos2sm) -
                     B / 6.0 * cos2sm * (-3.0 + 4.0 * sin_s * sin_s) *
                         (-3.0 + 4.0 * cos2sm * cos2sm)));
  const double sl = std::sin(lambda), cl = std::cos(lambda);
  double brg = std::atan2(cU2 * sl, cU1 * sU2 - sU1 * cU2 * cl) / kDeg;
  if (brg < 0) brg += 360.0;
  return {b * A * (sigma - ds), brg};
}

SiteReference Site(double heading) {
  SiteReference s;
  s.lat_deg = 48.3538;  // an airport-like reference point
  s.lon_deg = 11.7861;
  s.elevation_m = 453.0;
  s.heading_deg = heading;
  return s;
}

TEST(GeoJson, OneLineStringPerPhaseEndingAtTheSite) {
  json fc;
  ASSERT_EQ(ExportGeoJson(testing::TwoPhaseResult(), Site(90.0), {}, &fc), "");
  EXPECT_EQ(fc["type"], "FeatureCollection");
  ASSERT_EQ(fc["features"].size(), 2u);
  const json& cruise = fc["features"][0];
  const json& descent = fc["features"][1];
  EXPECT_EQ(cruise["geometry"]["type"], "LineString");
  EXPECT_EQ(cruise["properties"]["phase"], "cruise");
  EXPECT_EQ(descent["properties"]["phase"], "descent");
  EXPECT_DOUBLE_EQ(descent["properties"]["t_end_s"].get<double>(), 1500.0);
  EXPECT_DOUBLE_EQ(cruise["properties"]["duration_s"].get<double>(), 1000.0);
  // The descent ends on the reference point, at its elevation.
  const json& last = descent["geometry"]["coordinates"].back();
  EXPECT_NEAR(last[0].get<double>(), 11.7861, 1e-8);
  EXPECT_NEAR(last[1].get<double>(), 48.3538, 1e-8);
  EXPECT_NEAR(last[2].get<double>(), 453.0, 1e-9);
  // Cruise altitude is elevation + height.
  EXPECT_NEAR(cruise["geometry"]["coordinates"][0][2].get<double>(), 953.0,
              1e-9);
  EXPECT_EQ(cruise["properties"]["ground_speed_mps"][1], 20.0);
  EXPECT_EQ(descent["properties"]["vertical_speed_mps"][0], -2.0);
  EXPECT_EQ(cruise["properties"]["speeds_from"], "trajectory");
}

// The start lies 20 km before the site along the approach course: check its
// distance and bearing to the site with Vincenty on WGS 84.
class GeoJsonHeading : public ::testing::TestWithParam<double> {};

TEST_P(GeoJsonHeading, StartIsTwentyKilometresUpCourse) {
  const double heading = GetParam();
  json fc;
  ASSERT_EQ(ExportGeoJson(testing::TwoPhaseResult(), Site(heading), {}, &fc),
            "");
  const json& p0 = fc["features"][0]["geometry"]["coordinates"][0];
  const Geodesic g =
      Vincenty(p0[1].get<double>(), p0[0].get<double>(), 48.3538, 11.7861);
  EXPECT_NEAR(g.distance_m, 20000.0, 1.0);
  // Bearing from the start to the site is the course flown; the flat-earth
  // tangent plane bends it by at most d tan(lat) / 2R (0.1 deg here).
  double diff = std::remainder(g.bearing_deg - heading, 360.0);
  EXPECT_LT(std::abs(diff), 0.15) << "bearing " << g.bearing_deg;
}

INSTANTIATE_TEST_SUITE_P(Courses, GeoJsonHeading,
                         ::testing::Values(0.0, 45.0, 90.0, 200.0, 315.0));

TEST(GeoJson, RowLayoutWithStateNamesAndFiniteDifferenceSpeeds) {
  // Rows [x, z] per node, no velocities: speeds come from differences.
  json r = {{"request_id", "r"},
            {"status", "ok"},
            {"trajectory",
             {{"state_names", {"x_m", "z_m"}},
              {"phases",
               {{{"name", "p"},
                 {"t", {0.0, 10.0, 20.0}},
                 {"x", {{0.0, 100.0}, {150.0, 80.0}, {300.0, 60.0}}}}}}}}};
  json fc;
  ASSERT_EQ(ExportGeoJson(r, Site(0.0), {}, &fc), "");
  const json& props = fc["features"][0]["properties"];
  EXPECT_EQ(props["speeds_from"], "finite_differences");
  for (const auto& g : props["ground_speed_mps"]) EXPECT_NEAR(g, 15.0, 1e-9);
  for (const auto& v : props["vertical_speed_mps"]) EXPECT_NEAR(v, -2.0, 1e-9);
  EXPECT_NEAR(props["altitude_start_m"].get<double>(), 553.0, 1e-9);
}

TEST(GeoJson, OriginAnchorPutsFrameOriginAtSite) {
  GeoJsonOptions o;
  o.anchor = GeoAnchor::kOrigin;
  json fc;
  ASSERT_EQ(ExportGeoJson(testing::TwoPhaseResult(), Site(90.0), o, &fc), "");
  const json& p0 = fc["features"][0]["geometry"]["coordinates"][0];
  EXPECT_NEAR(p0[0].get<double>(), 11.7861, 1e-8);
  EXPECT_NEAR(p0[1].get<double>(), 48.3538, 1e-8);
  EXPECT_EQ(fc["vertiplan"]["anchor"], "origin");
}

TEST(GeoJson, RefusesMissingPositionsAndBadSites) {
  json fc;
  json r = {{"trajectory", {{"phases", {{{"t", {0, 1}}, {"q", {1, 2}}}}}}}};
  EXPECT_NE(ExportGeoJson(r, Site(0.0), {}, &fc).find("along-track"),
            std::string::npos);
  SiteReference bad = Site(360.0);
  EXPECT_NE(ExportGeoJson(testing::TwoPhaseResult(), bad, {}, &fc)
                .find("heading_deg"),
            std::string::npos);
  SiteReference s;
  EXPECT_NE(SiteReferenceFromJson(json{{"lon_deg", 1.0}}, &s).find("lat_deg"),
            std::string::npos);
  EXPECT_EQ(
      SiteReferenceFromJson(
          json{{"lat_deg", 1.0}, {"lon_deg", 2.0}, {"heading_deg", 90}}, &s),
      "");
  EXPECT_DOUBLE_EQ(s.heading_deg, 90.0);
}

}  // namespace
}  // namespace vertiplan::client

namespace vertiplan::client {
namespace {

TEST(GeoJson, ComponentMajorMatrixWithPhaseStateNames) {
  nlohmann::json r = {{"trajectory",
                       {{"phases",
                         {{{"name", "p"},
                           {"t", {0.0, 1.0, 2.0, 3.0, 4.0}},
                           {"state_names", {"x", "z", "vx", "vz"}},
                           // 4 components x 5 samples (a square matrix would
                           // read as rows, as api/trajectory_csv.h does).
                           {"x",
                            {{0.0, 10.0, 20.0, 30.0, 40.0},
                             {5.0, 5.0, 5.0, 5.0, 5.0},
                             {10.0, 10.0, 10.0, 10.0, 10.0},
                             {0.0, 0.0, 0.0, 0.0, 0.0}}}}}}}}};
  nlohmann::json fc;
  ASSERT_EQ(ExportGeoJson(r, Site(0.0), {}, &fc), "");
  const auto& props = fc["features"][0]["properties"];
  EXPECT_EQ(props["speeds_from"], "trajectory");
  EXPECT_EQ(props["ground_speed_mps"][0], 10.0);
  EXPECT_EQ(fc["features"][0]["geometry"]["coordinates"].size(), 5u);
  EXPECT_NEAR(props["altitude_end_m"].get<double>(), 458.0, 1e-9);
}

}  // namespace
}  // namespace vertiplan::client
