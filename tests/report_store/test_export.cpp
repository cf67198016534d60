// Exports read back by independent means: the CSV by an RFC 4180 parser, the GeoJSON
// coordinates by GeographicLib's geodesics and the ellipsoid's radii of curvature, the HTML
// by counting what it must show.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <GeographicLib/Constants.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <set>

#include "store_fixture.hpp"
#include "sunfleet/field/generate.hpp"
#include "sunfleet/report_store/export.hpp"

namespace sunfleet::report_store {
namespace {

using ::testing::HasSubstr;

/// RFC 4180 records; fails the test on a line break outside quotes that is not CRLF.
std::vector<std::vector<std::string>> parse_csv(std::string_view text) {
  std::vector<std::vector<std::string>> records;
  std::vector<std::string> record;
  std::string value;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    const char next = i + 1 < text.size() ? text[i + 1] : '\0';
    if (quoted) {
      if (c != '"') {
        value += c;
      } else if (next == '"') {
        value += '"';
        ++i;
      } else {
        quoted = false;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      record.push_back(std::move(value));
      value.clear();
    } else if (c == '\r' && next == '\n') {
      record.push_back(std::move(value));
      value.clear();
      records.push_back(std::move(record));
      record.clear();
      ++i;
    } else {
      EXPECT_NE(c, '\n') << "bare line feed at byte " << i;
      value += c;
    }
  }
  EXPECT_FALSE(quoted) << "unterminated quote";
  EXPECT_TRUE(record.empty() && value.empty()) << "last record not ended by CRLF";
  return records;
}

std::vector<std::uint8_t> decode_base64(std::string_view text) {
  const std::string_view alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<std::uint8_t> out;
  std::uint32_t bits = 0;
  int count = 0;
  for (char c : text) {
    if (c == '=') break;
    bits = (bits << 6) | static_cast<std::uint32_t>(alphabet.find(c));
    count += 6;
    if (count >= 8) {
      count -= 8;
      out.push_back(static_cast<std::uint8_t>((bits >> count) & 0xFF));
    }
  }
  return out;
}

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

field::Field small_field() { return field::generate(2, 4, 0, 1).field; }

/// An image inlined in a page: its base64 payload and its alt text.
struct InlineImage {
  std::string base64;
  std::string alt;
};

/// The inline images of `html` of one MIME type, in order. Found by search rather than
/// std::regex, whose matcher recurses once per character and overflows the stack on a long
/// payload under AddressSanitizer.
std::vector<InlineImage> inline_images(const std::string& html, std::string_view mime) {
  std::vector<InlineImage> out;
  const std::string start = "<img src=\"data:" + std::string(mime) + ";base64,";
  for (std::size_t at = html.find(start); at != std::string::npos; at = html.find(start, at + 1)) {
    const std::size_t payload = at + start.size();
    const std::size_t payload_end = html.find('"', payload);
    const std::size_t tag_end = html.find('>', payload_end);
    InlineImage image{html.substr(payload, payload_end - payload), {}};
    const std::size_t alt = html.find("alt=\"", payload_end);
    if (alt != std::string::npos && alt < tag_end) image.alt = html.substr(alt + 5, html.find('"', alt + 5) - alt - 5);
    out.push_back(std::move(image));
  }
  return out;
}

TEST(Csv, ParsesBackWithQuotesCommasAndLineBreaks) {
  const auto field = small_field();
  ASSERT_TRUE(field.wgs84_origin);
  auto awkward = report("r,1 \"the crack\"", "m1", AnomalyClass::crack, {2, 3});
  awkward.first_vehicle = "drone 7,\nwest";
  awkward.position = {0.1 + 0.2, -3.0e-7, 1.0 / 3.0};
  awkward.thumbnail = Thumbnail{fake_jpeg(1), 10, 10, 0.875};
  auto plain = report("r2", "m1", AnomalyClass::hot_spot, {104, 7});
  plain.observations = 12;
  plain.delta_t_c = 23.5;
  const std::vector<Report> reports{awkward, plain};

  const auto records = parse_csv(to_csv(reports, field.wgs84_origin));
  ASSERT_EQ(records.size(), 3u);
  const std::vector<std::string> header{
      "report_id",    "mission_id",   "class",       "panel_id",      "x_m",
      "y_m",          "z_m",          "u_m",         "v_m",           "confidence",
      "observations", "first_seen_s", "last_seen_s", "first_vehicle", "thumbnail_confidence",
      "latitude_deg", "longitude_deg", "severity",    "delta_t_c"};
  EXPECT_EQ(records[0], header);
  for (std::size_t i = 0; i < reports.size(); ++i) {
    const Report& r = reports[i];
    const auto& f = records[i + 1];
    ASSERT_EQ(f.size(), header.size());
    EXPECT_EQ(f[0], r.id);
    EXPECT_EQ(f[1], r.mission_id);
    EXPECT_EQ(f[2], field::to_string(r.anomaly_class));
    EXPECT_EQ(f[3], field::to_string(r.panel));
    // Numbers read back to the very same doubles.
    EXPECT_EQ(std::stod(f[4]), r.position.x());
    EXPECT_EQ(std::stod(f[5]), r.position.y());
    EXPECT_EQ(std::stod(f[6]), r.position.z());
    EXPECT_EQ(std::stod(f[7]), r.panel_uv.x());
    EXPECT_EQ(std::stod(f[8]), r.panel_uv.y());
    EXPECT_EQ(std::stod(f[9]), r.confidence);
    EXPECT_EQ(std::stoi(f[10]), r.observations);
    EXPECT_EQ(std::stod(f[11]), r.first_seen_s);
    EXPECT_EQ(std::stod(f[12]), r.last_seen_s);
    EXPECT_EQ(f[13], r.first_vehicle);
    // The same point as the GeoJSON gives, which the GeoJSON test checks by geodesics.
    const nlohmann::json geo = to_geojson(std::span(&r, 1), field);
    const auto& coordinates = geo["features"][0]["geometry"]["coordinates"];
    EXPECT_EQ(std::stod(f[15]), coordinates[1].get<double>());
    EXPECT_EQ(std::stod(f[16]), coordinates[0].get<double>());
  }
  EXPECT_EQ(records[1][14], "0.875");
  EXPECT_EQ(records[2][14], "");
  EXPECT_EQ(records[2][3], "R104-P07");
  EXPECT_EQ(records[1][17], "major") << "a crack";
  EXPECT_EQ(records[2][17], "major") << "a hot spot 23.5 °C above its panel";
  EXPECT_EQ(records[1][18], "") << "no ΔT for a crack";
  EXPECT_EQ(records[2][18], "23.5");
  const nlohmann::json geo = to_geojson(reports, field);
  EXPECT_TRUE(geo["features"][0]["properties"]["delta_t_c"].is_null());
  EXPECT_EQ(geo["features"][1]["properties"]["delta_t_c"], 23.5);
  EXPECT_EQ(geo["features"][1]["properties"]["severity"], "major");
  EXPECT_EQ(parse_csv(to_csv({}, field.wgs84_origin)).size(), 1u);
}

TEST(Severity, OfAHotSpotFollowsItsDeltaTAgainstThePanelInIecTs62446_3Classes) {
  // Below 10 K, 10 to 20 K, above 20 K; the issue's hot spots span 3 to 40 °C.
  const std::vector<std::pair<double, Severity>> expected{
      {3.0, Severity::minor},     {9.99, Severity::minor},    {10.0, Severity::moderate},
      {15.0, Severity::moderate}, {20.0, Severity::moderate}, {20.01, Severity::major},
      {40.0, Severity::major}};
  std::set<std::string_view> actions;
  for (const auto& [delta_t_c, severity_expected] : expected) {
    auto r = report("h", "m1", AnomalyClass::hot_spot, {1, 1});
    r.delta_t_c = delta_t_c;
    EXPECT_EQ(severity(r), severity_expected) << delta_t_c << " °C";
    EXPECT_EQ(severity(delta_t_c), severity_expected) << delta_t_c << " °C";
    actions.insert(recommended_action(r));
  }
  EXPECT_EQ(actions.size(), 3u) << "one action per severity";
  auto unmeasured = report("h", "m1", AnomalyClass::hot_spot, {1, 1});
  EXPECT_EQ(severity(unmeasured), Severity::moderate) << "no ΔT: as before it was measured";
  EXPECT_THAT(std::string(recommended_action(unmeasured)), HasSubstr("Measure the hot spot's ΔT"));
  auto crack = report("c", "m1", AnomalyClass::crack, {1, 1});
  crack.delta_t_c = 2.0;
  EXPECT_EQ(severity(crack), Severity::major) << "the other classes by class";
}

TEST(Severity, OfTheOtherClassesFollowsTheClass) {
  const std::map<AnomalyClass, std::string> expected{{AnomalyClass::crack, "major"},
                                                     {AnomalyClass::hot_spot, "moderate"},
                                                     {AnomalyClass::bird, "moderate"},
                                                     {AnomalyClass::other, "moderate"},
                                                     {AnomalyClass::soiling, "minor"}};
  for (const auto& [c, name] : expected) {
    const auto r = report("r", "m1", c, {1, 1});
    EXPECT_EQ(to_string(severity(r)), name) << field::to_string(c);
    EXPECT_FALSE(recommended_action(r).empty()) << field::to_string(c);
  }
}

/// A finding of `c` at `uv` on panel R01-P01 of small_field() (1 m along the row by 2 m up the
/// slope: cells 1/6 m across by 0.2 m, substrings u in [0, 1/3], [1/3, 2/3], [2/3, 1]), of the
/// measured extent, whose detector box is `box_w` by `box_h` px.
Report found(AnomalyClass c, Eigen::Vector2d uv, double extent_m, int box_w, int box_h) {
  Report r = report("f", "m1", c, {1, 1});
  r.panel_uv = uv;
  r.extent_m = extent_m;
  r.thumbnail = Thumbnail{.jpeg = {}, .width_px = 256, .height_px = 256, .confidence = 0.9,
                          .box = PixelBox{.x = 10, .y = 10, .width = box_w, .height = box_h}};
  return r;
}

TEST(PowerAffected, AHotSpotTakesTheSubstringsItSpans) {
  const auto field = small_field();
  // One hot cell (0.2 m up by 1/6 m across, in cell column 1): its substring, one of three.
  EXPECT_DOUBLE_EQ(affected_share(found(AnomalyClass::hot_spot, {0.25, 1.1}, 0.2, 5, 6), field), 1.0 / 3.0);
  // A whole substring hot (2 m by 1/3 m over u 1/3..2/3): one.
  EXPECT_DOUBLE_EQ(affected_share(found(AnomalyClass::hot_spot, {0.5, 1.0}, 2.0, 10, 60), field), 1.0 / 3.0);
  // Two substrings' width (u 0..2/3): two; the panel's whole width: all three.
  EXPECT_DOUBLE_EQ(affected_share(found(AnomalyClass::hot_spot, {1.0 / 3.0, 1.0}, 2.0, 20, 60), field), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(affected_share(found(AnomalyClass::hot_spot, {0.5, 1.0}, 2.0, 30, 60), field), 1.0);
  // Unmeasured (a report from the topic, without extent or box): one cell, so one substring.
  Report unmeasured = report("u", "m1", AnomalyClass::hot_spot, {1, 1});
  EXPECT_DOUBLE_EQ(affected_share(unmeasured, field), 1.0 / 3.0);
}

TEST(PowerAffected, ShadingTakesItsShareOfTheAreaAndACrackItsCells) {
  const auto field = small_field();
  // 0.5 m square of soiling mid-panel: 0.25 of the panel's 2 m².
  EXPECT_NEAR(affected_share(found(AnomalyClass::soiling, {0.5, 1.0}, 0.5, 40, 40), field), 0.125, 1e-12);
  // The same in the corner: only its quarter on the panel counts.
  EXPECT_NEAR(affected_share(found(AnomalyClass::soiling, {0.0, 0.0}, 0.5, 40, 40), field), 0.0625 / 2.0, 1e-12);
  // A 0.5 m streak 0.1 m wide (box 5:1): 0.05 m².
  EXPECT_NEAR(affected_share(found(AnomalyClass::soiling, {0.5, 1.0}, 0.5, 10, 50), field), 0.025, 1e-12);
  // A 10 cm dropping.
  EXPECT_NEAR(affected_share(found(AnomalyClass::bird, {0.5, 1.0}, 0.1, 20, 20), field), 0.005, 1e-12);
  // A 0.4 m crack over u 0.3..0.7, v 0.8..1.2: cell columns 2 and 3 (1 and 4 by less than a quarter
  // cell), cell rows 4 and 5: 4 cells of 60.
  EXPECT_DOUBLE_EQ(affected_share(found(AnomalyClass::crack, {0.5, 1.0}, 0.4, 30, 30), field), 4.0 / 60.0);
  // A crack across the whole panel: every cell.
  EXPECT_DOUBLE_EQ(affected_share(found(AnomalyClass::crack, {0.5, 1.0}, 2.0, 60, 60), field), 1.0);
  EXPECT_EQ(affected_share(found(AnomalyClass::other, {0.5, 1.0}, 0.4, 30, 30), field), 0.0);
}

TEST(PowerAffected, PanelsAreCappedAtTheirWholeAndUnknownPanelsNamed) {
  const auto field = small_field();
  std::vector<Report> reports{found(AnomalyClass::hot_spot, {0.5, 1.0}, 2.0, 30, 60),
                              found(AnomalyClass::crack, {0.5, 1.0}, 0.4, 30, 30),
                              found(AnomalyClass::soiling, {0.5, 1.0}, 0.5, 40, 40)};
  reports[2].panel = {2, 3};
  const auto shares = affected_shares(reports, field);
  ASSERT_EQ(shares.size(), 2u);
  EXPECT_DOUBLE_EQ(shares.at({1, 1}), 1.0) << "a hot whole panel and a crack on it: the panel, once";
  EXPECT_DOUBLE_EQ(shares.at({2, 3}), 0.125);
  Report elsewhere = report("lost", "m1", AnomalyClass::crack, {9, 1});
  EXPECT_THAT([&] { (void)affected_share(elsewhere, field); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("report 'lost': panel R09-P01 is not in field")));
  reports.push_back(elsewhere);
  EXPECT_EQ(affected_shares(reports, field).size(), 2u);
  // The page: 1.125 panels of 400 W, the finding off the field named, and the method.
  const std::string html = to_html({.mission = mission("m1"), .reports = reports, .panels_seen = {}}, field);
  EXPECT_THAT(html, HasSubstr("Estimated power affected: <b>450 W</b>"));
  EXPECT_THAT(html, HasSubstr("on 2 panels (1 findings on panels the field does not have are not counted)"));
  EXPECT_THAT(html, HasSubstr(std::string(kAffectedMethod)));
}

TEST(GeoJson, MapsTheFieldFrameToWgs84) {
  const auto field = small_field();
  ASSERT_TRUE(field.wgs84_origin);
  const auto origin = *field.wgs84_origin;
  auto at = [](std::string id, Eigen::Vector3d p) {
    auto r = report(std::move(id), "m1", AnomalyClass::soiling, {1, 1});
    r.position = p;
    return r;
  };
  const std::vector<Report> reports{at("origin", {0, 0, 0}), at("east", {100, 0, 0}), at("north", {0, 100, 0}),
                                    at("up", {0, 0, 10})};
  const auto geo = nlohmann::json::parse(to_geojson(reports, field).dump());
  ASSERT_EQ(geo["type"], "FeatureCollection");
  ASSERT_EQ(geo["features"].size(), reports.size());
  auto lon_lat_h = [&](std::size_t i) {
    const auto& f = geo["features"][i];
    EXPECT_EQ(f["type"], "Feature");
    EXPECT_EQ(f["geometry"]["type"], "Point");
    EXPECT_EQ(f["properties"]["report_id"], reports[i].id);
    EXPECT_EQ(f["properties"]["class"], "SOILING");
    EXPECT_EQ(f["properties"]["panel_id"], "R01-P01");
    EXPECT_EQ(f["properties"]["severity"], "minor");
    EXPECT_TRUE(f["properties"]["delta_t_c"].is_null()) << "soiling has no ΔT";
    const auto& c = f["geometry"]["coordinates"];
    EXPECT_EQ(f["properties"]["latitude_deg"], c[1]);
    EXPECT_EQ(f["properties"]["longitude_deg"], c[0]);
    return Eigen::Vector3d(c[0].get<double>(), c[1].get<double>(), c[2].get<double>());
  };

  const Eigen::Vector3d o = lon_lat_h(0);
  EXPECT_NEAR(o.x(), origin.lon, 1e-10);
  EXPECT_NEAR(o.y(), origin.lat, 1e-10);
  EXPECT_NEAR(o.z(), origin.alt, 1e-6);

  // WGS84 radii of curvature at the origin: prime vertical N (east) and meridian M (north).
  // The field origin is h above the ellipsoid, so a metre there spans R / (R + h) m of the
  // ellipsoid's surface (about 2 mm less per 100 m at 140 m up).
  const double a = GeographicLib::Constants::WGS84_a();
  const double f = GeographicLib::Constants::WGS84_f();
  const double e2 = f * (2 - f);
  const double phi = origin.lat * std::numbers::pi / 180.0;
  const double w = 1.0 - e2 * std::sin(phi) * std::sin(phi);
  const double n = a / std::sqrt(w);
  const double m = a * (1 - e2) / (w * std::sqrt(w));
  const double h = origin.alt;
  const double deg = std::numbers::pi / 180.0;
  double s12 = 0.0, azi1 = 0.0, azi2 = 0.0;

  const Eigen::Vector3d east = lon_lat_h(1);
  GeographicLib::Geodesic::WGS84().Inverse(origin.lat, origin.lon, east.y(), east.x(), s12, azi1, azi2);
  const double east_geodesic = s12 * (n + h) / n;
  const double east_by_hand = (east.x() - origin.lon) * deg * (n + h) * std::cos(phi);
  std::cout << "100 m east: geodesic " << s12 << " m on the ellipsoid, off 100 m at the origin's height by "
            << (east_geodesic - 100.0) * 1e3 << " mm (by hand " << (east_by_hand - 100.0) * 1e3 << " mm), azimuth "
            << azi1 << " deg, height " << (east.z() - origin.alt) * 1e3 << " mm\n";
  EXPECT_NEAR(east_geodesic, 100.0, 1e-3);
  EXPECT_NEAR(azi1, 90.0, 1e-3);
  EXPECT_NEAR(east_by_hand, 100.0, 1e-3);
  // A point on the tangent plane rises above the curved ellipsoid by d²/2R, < 1 mm here.
  EXPECT_NEAR(east.z(), origin.alt, 0.01);

  const Eigen::Vector3d north = lon_lat_h(2);
  GeographicLib::Geodesic::WGS84().Inverse(origin.lat, origin.lon, north.y(), north.x(), s12, azi1, azi2);
  const double north_geodesic = s12 * (m + h) / m;
  const double north_by_hand = (north.y() - origin.lat) * deg * (m + h);
  std::cout << "100 m north: off 100 m at the origin's height by " << (north_geodesic - 100.0) * 1e3 << " mm (by hand "
            << (north_by_hand - 100.0) * 1e3 << " mm), azimuth " << azi1 << " deg\n";
  EXPECT_NEAR(north_geodesic, 100.0, 1e-3);
  EXPECT_NEAR(azi1, 0.0, 1e-3);
  EXPECT_NEAR(north_by_hand, 100.0, 1e-3);
  EXPECT_NEAR(north.x(), origin.lon, 1e-12);

  const Eigen::Vector3d up = lon_lat_h(3);
  EXPECT_NEAR(up.x(), origin.lon, 1e-12);
  EXPECT_NEAR(up.y(), origin.lat, 1e-12);
  EXPECT_NEAR(up.z(), origin.alt + 10.0, 1e-6);
}

TEST(GeoJson, FieldWithoutOriginIsAnErrorButCsvWorks) {
  auto field = small_field();
  field.wgs84_origin.reset();
  const std::vector<Report> reports{report("r1", "m1", AnomalyClass::crack, {1, 1})};
  EXPECT_THAT([&] { (void)to_geojson(reports, field); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("field '" + field.name + "' has no WGS84 origin for GeoJSON")));
  const auto records = parse_csv(to_csv(reports, field.wgs84_origin));
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[1][15], "") << "no latitude without an origin";
  EXPECT_EQ(records[1][16], "");
  EXPECT_EQ(records[1][17], "major");
}

TEST_F(StoreTest, HtmlSummaryShowsEveryFindingAndThumbnailInOneFile) {
  const auto field = small_field();
  ReportStore store(db());
  store.record_mission(mission("m1", MissionState::completed));
  // Report ids with markup in them must come out as text.
  std::vector<Report> reports{
      report("<b>&crack", "m1", AnomalyClass::crack, {1, 1}), report("c2", "m1", AnomalyClass::crack, {1, 3}),
      report("s1", "m1", AnomalyClass::soiling, {2, 2}), report("h1", "m1", AnomalyClass::hot_spot, {2, 4}),
      report("b1", "m1", AnomalyClass::bird, {1, 4})};
  std::map<std::string, std::vector<std::uint8_t>> thumbnails;
  for (std::size_t i = 0; i < reports.size(); ++i) {
    auto& r = reports[i];
    const auto panel = field::panel(field, r.panel);
    r.position = panel.point(r.panel_uv);
    if (i % 2 == 0) {
      r.thumbnail = Thumbnail{fake_jpeg(static_cast<unsigned>(i), 200 + 37 * i), 64, 48, 0.8};
      thumbnails[r.id] = r.thumbnail->jpeg;
    }
    if (r.anomaly_class == AnomalyClass::hot_spot) {
      // Grey levels 51 to 204 over a 0 to 100 °C scale: 20 to 80 °C, hot in the middle.
      cv::Mat grey(48, 64, CV_8UC1);
      for (int y = 0; y < grey.rows; ++y)
        for (int x = 0; x < grey.cols; ++x)
          grey.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(204 - std::abs(x - 32) * 153 / 32);
      ThermalCrop thermal{.png = {}, .min_c = 0.0, .max_c = 100.0};
      cv::imencode(".png", grey, thermal.png);
      r.delta_t_c = 23.5;
      r.thumbnail = Thumbnail{.jpeg = fake_jpeg(9, 400),
                              .width_px = 64,
                              .height_px = 48,
                              .confidence = 0.9,
                              .box = PixelBox{.x = 16, .y = 16, .width = 32, .height = 16},
                              .thermal = std::move(thermal)};
      thumbnails[r.id] = r.thumbnail->jpeg;
    }
    store.upsert_report(r);
  }
  const std::vector<PanelSighting> seen{{{1, 1}, 1.0, 0.03}, {{1, 2}, 2.0, 0.03}, {{2, 2}, 3.0, 0.03}};
  store.mark_panels_seen("m1", seen);

  const std::string html = to_html(summarize(store, "m1"), field);
  std::ofstream(std::filesystem::path(SUNFLEET_ARTIFACT_DIR) / "report_store_summary.html") << html;
  std::cout << "summary page: " << html.size() << " bytes, " << reports.size() << " markers, " << thumbnails.size()
            << " thumbnails\n";

  EXPECT_EQ(html.find("http"), std::string::npos);
  EXPECT_EQ(occurrences(html, "class=\"finding "), reports.size());
  EXPECT_EQ(occurrences(html, "class=\"finding crack\""), 2u);
  EXPECT_EQ(occurrences(html, "class=\"finding bird\""), 1u);
  EXPECT_EQ(occurrences(html, "<polygon class=\"panel"), field::panel_count(field));
  EXPECT_EQ(occurrences(html, "<polygon class=\"panel seen\""), seen.size());
  EXPECT_THAT(html, HasSubstr("CRACK</td><td>2</td>"));
  EXPECT_THAT(html, HasSubstr("OTHER</td><td>0</td>"));
  EXPECT_THAT(html, HasSubstr("3 of 8 panels seen"));
  EXPECT_EQ(html.find("<b>&crack"), std::string::npos);
  EXPECT_THAT(html, HasSubstr("&lt;b&gt;&amp;crack"));

  // The findings table: one row per report, with its severity and WGS84 position.
  EXPECT_EQ(occurrences(html, "<td class=\"sev "), reports.size());
  EXPECT_EQ(occurrences(html, "<td class=\"sev major\">major</td>"), 3u) << "the cracks and the hot spot";
  EXPECT_EQ(occurrences(html, "<td class=\"sev minor\">minor</td>"), 1u);
  const Eigen::Vector2d ll = lat_lon(reports[2], *field.wgs84_origin);
  EXPECT_THAT(html, HasSubstr(fmt::format("{:.7f}, {:.7f}", ll.x(), ll.y())));
  EXPECT_THAT(html, HasSubstr("Clean the panel at the next scheduled cleaning round."));
  // The hot spot's ΔT, and its severity by it.
  EXPECT_THAT(html, HasSubstr("<td class=\"sev major\">major</td><td>R02</td><td>R02-P04</td>"));
  EXPECT_THAT(html, HasSubstr("<td>23.5 °C</td>"));
  EXPECT_EQ(occurrences(html, "<td>—</td><td>1</td>"), reports.size() - 1) << "no ΔT for the other classes";
  // Coverage per row: R01-P01, P02 and R02-P02 were seen.
  EXPECT_THAT(html, HasSubstr("<td>R01</td><td>4</td><td>2 (50 %)</td>"));
  EXPECT_THAT(html, HasSubstr("R01-P03, R01-P04</td>"));
  EXPECT_THAT(html, HasSubstr("<td>R02</td><td>4</td><td>1 (25 %)</td>"));
  // None of these has a measured extent, so each is one cell: a third of 400 W for the hot spot
  // (its substring), a 60th for each of the two cracks, the bird and the soiling.
  EXPECT_THAT(html, HasSubstr("<b>160 W</b> of 3.2 kW installed (5.00 %), on 5 panels"));
  EXPECT_THAT(html, HasSubstr("taken as 400 W"));
  EXPECT_THAT(html, HasSubstr("<ul class=\"legend\">"));

  // Every image is inline: one visible crop per thumbnail with the stored bytes, and the hot
  // spot's thermal crop beside it in false colour, with its scale and the box on both.
  EXPECT_EQ(occurrences(html, "<img "), thumbnails.size() + 1);
  EXPECT_EQ(occurrences(html, "src="), thumbnails.size() + 1);
  const auto pngs = inline_images(html, "image/png");
  ASSERT_EQ(pngs.size(), 1u);
  EXPECT_EQ(pngs[0].alt, "h1 thermal");
  const cv::Mat coloured = cv::imdecode(decode_base64(pngs[0].base64), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(coloured.type(), CV_8UC3);
  EXPECT_EQ(coloured.size(), cv::Size(64, 48));
  const cv::Vec3b hot = coloured.at<cv::Vec3b>(24, 32), cold = coloured.at<cv::Vec3b>(24, 0);
  EXPECT_GT(hot[2] + hot[1] + hot[0], cold[2] + cold[1] + cold[0] + 300) << "the hot middle is bright";
  EXPECT_GT(hot[2], hot[0] + 30) << "in false colour, not grey";
  EXPECT_THAT(html, HasSubstr("<span>80.0 °C</span><div class=\"bar\""));
  EXPECT_THAT(html, HasSubstr("</div><span>20.0 °C</span>"));
  EXPECT_EQ(occurrences(html, "<span class=\"box\" style=\"left: 50px; top: 50px; width: 100px; height: 50px\">"), 2u)
      << "the 32 x 16 px box at (16, 16), scaled by 200 / 64, on both crops";
  EXPECT_THAT(html, HasSubstr("h1 — HOT_SPOT on R02-P04, major, ΔT 23.5 °C"));
  const auto jpegs = inline_images(html, "image/jpeg");
  EXPECT_EQ(jpegs.size(), thumbnails.size());
  for (const auto& image : jpegs) {
    ASSERT_TRUE(image.alt.ends_with(" visible")) << image.alt;
    const std::string alt = std::regex_replace(image.alt.substr(0, image.alt.size() - 8), std::regex("&lt;b&gt;&amp;"), "<b>&");
    ASSERT_TRUE(thumbnails.contains(alt)) << alt;
    EXPECT_EQ(decode_base64(image.base64), thumbnails[alt]) << alt;
  }
  EXPECT_EQ(occurrences(html, "width=\"200\" height=\"150\""), thumbnails.size() + 1) << "64 x 48 crops shown 200 px wide";

  // Each marker lies on the drawing of its report's panel.
  std::map<std::string, Eigen::AlignedBox2d> drawn_panels;
  const std::regex polygon(R"re(<polygon class="panel[^"]*" points="([^"]*)"><title>([^<]*)</title>)re");
  for (std::sregex_iterator it(html.begin(), html.end(), polygon), end; it != end; ++it) {
    std::istringstream points(std::regex_replace((*it)[1].str(), std::regex(","), " "));
    Eigen::AlignedBox2d box;
    for (double x = 0, y = 0; points >> x >> y;) box.extend(Eigen::Vector2d(x, y));
    drawn_panels[(*it)[2]] = box;
  }
  ASSERT_EQ(drawn_panels.size(), field::panel_count(field));
  const std::regex marker(R"re(cx="([\d.]+)" cy="([\d.]+)" r="[^"]*"><title>[^<]* on (R\d+-P\d+),)re");
  std::size_t markers = 0;
  for (std::sregex_iterator it(html.begin(), html.end(), marker), end; it != end; ++it, ++markers) {
    const Eigen::Vector2d centre(std::stod((*it)[1]), std::stod((*it)[2]));
    EXPECT_TRUE(drawn_panels.at((*it)[3]).contains(centre)) << (*it)[3] << " marker at " << centre.transpose();
  }
  EXPECT_EQ(markers, reports.size());

  store.record_mission(mission("m2", MissionState::completed));
  store.mark_panels_seen("m2", seen);
  const std::string empty = to_html(summarize(store, "m2"), field);
  EXPECT_THAT(empty, HasSubstr("No findings: nothing was found on the 3 panels seen."));
  EXPECT_THAT(empty, HasSubstr("<b>0 W</b>"));

  EXPECT_THAT([&] { (void)summarize(store, "m9"); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("no mission 'm9'")));
}

TEST_F(StoreTest, HtmlSummaryMarksTheUnreachablePanelsOnTheMapAndInTheCoverageLine) {
  const auto field = small_field();
  ReportStore store(db());
  store.record_mission(mission("m1", MissionState::completed));
  store.mark_panels_seen("m1", std::vector<PanelSighting>{{{1, 1}, 1.0, 0.03}, {{1, 2}, 2.0, 0.03}});
  MissionSummary summary = summarize(store, "m1");
  summary.unreachable = {{{2, 3}, "under no-fly zone 0"}, {{2, 4}, "beside no-fly zone 0"}};
  const std::string html = to_html(summary, field);
  EXPECT_EQ(occurrences(html, " unreachable\" points="), 2u);
  EXPECT_EQ(occurrences(html, "<polygon class=\"panel"), field::panel_count(field));
  EXPECT_THAT(html, HasSubstr("<title>R02-P03: unreachable, under no-fly zone 0</title>"));
  EXPECT_THAT(html, HasSubstr("<title>R02-P04: unreachable, beside no-fly zone 0</title>"));
  EXPECT_THAT(html, HasSubstr("2 of 8 panels seen (25.0 %), 2 unreachable: 1 beside no-fly zone 0, 1 under no-fly zone 0."));
  EXPECT_THAT(html, HasSubstr("panel unreachable (no-fly zone)"));
  summary.unreachable.pop_back();
  EXPECT_THAT(to_html(summary, field), HasSubstr("2 of 8 panels seen (25.0 %), 1 unreachable: under no-fly zone 0."));
}

}  // namespace
}  // namespace sunfleet::report_store
