// Field and truth files: loading, saving, and a message naming every kind of problem.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>

#include "sunfleet/field/generate.hpp"
#include "sunfleet/field/io.hpp"
#include "sunfleet/field/truth.hpp"

namespace sunfleet::field {
namespace {

using nlohmann::json;
using ::testing::AllOf;
using ::testing::Contains;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

/// Two rows of six 1 m × 2 m panels tilted 0.5 rad, 0.1 m gaps, inside an L-shaped fence
/// (x ≤ 12 above y = 8), a no-fly zone east of them.
json base_field() {
  return json::parse(R"({
    "name": "test",
    "wgs84_origin": {"lat": 31.95, "lon": 5.33, "alt": 140},
    "home": [-3, -3],
    "geofence": [[-5, -5], [30, -5], [30, 8], [12, 8], [12, 20], [-5, 20]],
    "no_fly_zones": [[[20, 0], [25, 0], [25, 5], [20, 5]]],
    "altitude_limits": {"min": 1, "max": 40},
    "rows": [
      {"origin": [0, 0], "direction": 0, "panels": 6, "panel_width": 1, "panel_length": 2,
       "tilt": 0.5, "gap": 0.1, "height": 0.5},
      {"origin": [0, 5], "direction": 0, "panels": 6, "panel_width": 1, "panel_length": 2,
       "tilt": 0.5, "gap": 0.1, "height": 0.5}
    ]
  })");
}

json base_truth() {
  return json::parse(R"({
    "field": "test",
    "anomalies": [
      {"id": "a01", "class": "CRACK", "panel": "R01-P02", "position": [0.5, 1.0],
       "size": [0.3, 0.04], "severity": 0.5},
      {"id": "a02", "class": "HOT_SPOT", "panel": "R02-P06", "position": [0.2, 0.2],
       "size": [0.1, 0.1], "severity": 0.9}
    ]
  })");
}

class Files : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("sunfleet-field-files-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto file = dir_ / name;
    std::ofstream(file, std::ios::binary) << text;
    return file;
  }
  std::filesystem::path write(const std::string& name, const json& j) const {
    return write(name, j.dump(2));
  }
  /// The problems of a field file, each with the file's prefix taken off (and checked).
  std::vector<std::string> field_problems(const json& j) const {
    return unprefixed(check_field_file(write("field.json", j)), "field.json");
  }
  std::vector<std::string> truth_problems(const json& j, const json& field = base_field()) const {
    const Field f = field_from_json(field, "field.json");
    return unprefixed(check_truth_file(write("truth.json", j), f), "truth.json");
  }
  std::vector<std::string> unprefixed(std::vector<std::string> problems,
                                      const std::string& name) const {
    const std::string prefix = (dir_ / name).string() + ": ";
    for (std::string& p : problems) {
      EXPECT_EQ(p.rfind(prefix, 0), 0u) << p;
      p.erase(0, prefix.size());
    }
    return problems;
  }

  std::filesystem::path dir_;
};

TEST_F(Files, TheBaseFilesLoadAndRoundTrip) {
  EXPECT_THAT(field_problems(base_field()), ElementsAre());
  EXPECT_THAT(truth_problems(base_truth()), ElementsAre());
  const Field f = load_field(write("field.json", base_field()));
  EXPECT_EQ(f.name, "test");
  EXPECT_EQ(f.rows.size(), 2u);
  EXPECT_EQ(f.geofence.size(), 6u);
  EXPECT_EQ(f.home, Eigen::Vector3d(-3, -3, 0));
  EXPECT_EQ(f.altitude_limits.max, 40.0);
  save_field(dir_ / "again.json", f);
  EXPECT_EQ(to_json(load_field(dir_ / "again.json")), to_json(f));
  // What a vehicle reads of the file keeps its shape: [x, y] home, {min, max} limits.
  EXPECT_EQ(to_json(f)["home"], json::parse("[-3.0, -3.0]"));
  EXPECT_EQ(to_json(f)["altitude_limits"], json::parse(R"({"min": 1.0, "max": 40.0})"));

  const Truth t = load_truth(write("truth.json", base_truth()), f);
  ASSERT_EQ(t.anomalies.size(), 2u);
  EXPECT_EQ(t.anomalies[0].anomaly_class, AnomalyClass::crack);
  EXPECT_EQ(t.anomalies[1].panel, (PanelId{2, 6}));
  save_truth(dir_ / "truth-again.json", t);
  EXPECT_EQ(to_json(load_truth(dir_ / "truth-again.json", f)), to_json(t));

  // Optional row keys default to 0; a home may stand on a pad.
  json j = base_field();
  for (const char* key : {"direction", "gap", "height"}) j["rows"][0].erase(key);
  j["home"] = {-3, -3, 1.5};
  const Field g = field_from_json(j, "field.json");
  EXPECT_EQ(g.rows[0].gap, 0.0);
  EXPECT_EQ(g.rows[0].height, 0.0);
  EXPECT_EQ(g.home.z(), 1.5);
  EXPECT_EQ(to_json(g)["home"].size(), 3u);
}

TEST_F(Files, OverlappingRowsAreNamedWithWhereTheyOverlap) {
  json j = base_field();
  j["rows"][1]["origin"] = {3, 1};
  // Row 1 covers x 0..6.5, y 0..2 cos 0.5; row 2 from (3, 1): the common part's centre is
  // (4.75, (1 + 1.755) / 2).
  EXPECT_THAT(field_problems(j), ElementsAre("rows R01 and R02 overlap at (4.75, 1.38)"));
}

TEST_F(Files, RowsPiledAtOnePlaceAreListedUpToALimitAndCheckedInLinearTime) {
  // Each row overlaps every other: 2·10^8 pairs, which a pairwise check would list one by one.
  json j = base_field();
  j["rows"] = json::array();
  for (int i = 0; i < 20000; ++i) j["rows"].push_back(base_field()["rows"][0]);
  const auto start = std::chrono::steady_clock::now();
  const auto problems = field_problems(j);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20));
  ASSERT_EQ(problems.size(), 51u);
  EXPECT_THAT(problems.front(), HasSubstr("rows R01 and R02 overlap"));
  EXPECT_EQ(problems.back(), "more rows overlap; only the first 50 overlaps are listed");

  j["rows"] = json::array();
  for (int i = 0; i < 100001; ++i) j["rows"].push_back(base_field()["rows"][0]);
  EXPECT_THAT(field_problems(j), ElementsAre("the field has 100001 rows, more than the limit of 100000"));
}

TEST_F(Files, AFenceOfMoreVerticesThanAnAutopilotTakesIsRefused) {
  json j = base_field();
  j["geofence"] = json::array();
  for (int k = 0; k < 1001; ++k) {
    const double a = 2.0 * M_PI * k / 1001;
    j["geofence"].push_back({6 + 40 * std::cos(a), 6 + 40 * std::sin(a)});
  }
  EXPECT_THAT(field_problems(j), ElementsAre("geofence has 1001 vertices, more than the limit of 1000: simplify it"));
}

TEST_F(Files, PanelsOutsideTheConcaveFenceAreNamedAsARun) {
  json j = base_field();
  // Above y = 8 the fence ends at x = 12: from (7, 10) panel 5 spans x 11.4..12.4, panel 6
  // 12.5..13.5.
  j["rows"][1]["origin"] = {7, 10};
  EXPECT_THAT(field_problems(j), ElementsAre("panels R02-P05 to R02-P06 lie outside the geofence"));
  j["rows"][1]["origin"] = {6.5, 10};
  EXPECT_THAT(field_problems(j), ElementsAre("panel R02-P06 lies outside the geofence"));
}

TEST_F(Files, PanelsUnderOrBesideANoFlyZoneAreAccepted) {
  json j = base_field();
  // A power line's corridor over the end of panel 2 (1.1..2.1) and the start of panel 3 (2.2..3.2).
  j["no_fly_zones"][0] = json::parse("[[2, 0.5], [2.5, 0.5], [2.5, 1], [2, 1]]");
  EXPECT_THAT(field_problems(j), IsEmpty());
  // A substation over the whole of row R02, and one beside row R01's end.
  j["no_fly_zones"] = json::parse("[[[-1, 4.5], [8, 4.5], [8, 8], [-1, 8]], [[6.6, 0], [8, 0], [8, 2], [6.6, 2]]]");
  EXPECT_THAT(field_problems(j), IsEmpty());
}

TEST_F(Files, AZoneStillRefusesAHomeInItAndABadShape) {
  json j = base_field();
  j["no_fly_zones"][0] = json::parse("[[2, 0.5], [2.5, 0.5], [2.5, 1], [2, 1]]");
  j["home"] = {2.25, 0.75};
  EXPECT_THAT(field_problems(j), ElementsAre("home (2.25, 0.75) lies in no_fly_zones[0]",
                                             "home (2.25, 0.75) lies under row R01"));
  j = base_field();
  j["no_fly_zones"][0] = json::parse("[[2, 0], [4, 2], [4, 0], [2, 2]]");
  EXPECT_THAT(field_problems(j), Contains(HasSubstr("no_fly_zones[0] is not simple")));
}

TEST_F(Files, AMisplacedHomeIsNamed) {
  json j = base_field();
  j["home"] = {40, 40};
  EXPECT_THAT(field_problems(j), ElementsAre("home (40.00, 40.00) lies outside the geofence"));
  j["home"] = {2, 1};
  EXPECT_THAT(field_problems(j), ElementsAre("home (2.00, 1.00) lies under row R01"));
  j["home"] = {22, 2};
  EXPECT_THAT(field_problems(j), ElementsAre("home (22.00, 2.00) lies in no_fly_zones[0]"));
}

TEST_F(Files, BadNumbersAreNamedWithTheirKeyAndAllowedRange) {
  const auto with = [](const std::string& pointer, const json& value) {
    json j = base_field();
    j[json::json_pointer(pointer)] = value;
    return j;
  };
  EXPECT_THAT(field_problems(with("/rows/1/tilt", 3)),
              ElementsAre("key \"rows[1].tilt\" (row R02) must be in [0, 1.2] rad, got 3"));
  EXPECT_THAT(field_problems(with("/rows/0/panel_width", -1)),
              ElementsAre("key \"rows[0].panel_width\" (row R01) must be in (0, 10] m, got -1"));
  EXPECT_THAT(field_problems(with("/rows/0/panels", 0)),
              ElementsAre("key \"rows[0].panels\" (row R01) must be in [1, 100000], got 0"));
  EXPECT_THAT(field_problems(with("/rows/0/panels", 2.5)),
              ElementsAre("key \"rows[0].panels\" must be a whole number, got 2.5"));
  EXPECT_THAT(field_problems(with("/rows/0/tilt", "steep")),
              ElementsAre("key \"rows[0].tilt\" must be a number, got \"steep\""));
  EXPECT_THAT(field_problems(with("/rows/0/origin", json::parse("[1]"))),
              ElementsAre("key \"rows[0].origin\" must be a pair [a, b] of numbers, got [1]"));
  EXPECT_THAT(field_problems(with("/wgs84_origin/lat", 95)),
              ElementsAre("key \"wgs84_origin.lat\" must be in [-90, 90] deg, got 95"));
  EXPECT_THAT(field_problems(with("/altitude_limits/max", 0.5)),
              ElementsAre("key \"altitude_limits.max\" must be above altitude_limits.min (1 m), got 0.5",
                          HasSubstr("key \"altitude_limits.max\" must be above the highest panel "
                                    "edge (1.45885 m")));
  EXPECT_THAT(field_problems(with("/geofence", json::parse("[[0, 0], [9, 9], [9, 0], [0, 9]]"))),
              Contains("geofence is not simple: its edges from vertex 0 and from vertex 2 meet"));
  // A number beyond a double does not parse.
  std::string text = base_field().dump();
  text.replace(text.find("140"), 3, "1e999");
  const auto overflow = check_field_file(write("field.json", text));
  ASSERT_EQ(overflow.size(), 1u);
  EXPECT_THAT(overflow[0], HasSubstr("field.json: not valid JSON"));
  EXPECT_THAT(overflow[0], HasSubstr("1e999"));
}

TEST_F(Files, UnknownAndMissingKeysAreNamed) {
  json j = base_field();
  j["rows"][0]["tlit"] = 0.5;
  EXPECT_THAT(field_problems(j),
              ElementsAre("key \"rows[0].tlit\" is not a known key (origin, direction, panels, "
                          "panel_width, panel_length, tilt, gap, height)"));
  j = base_field();
  j["geofense"] = j["geofence"];
  j.erase("geofence");
  EXPECT_THAT(field_problems(j), ElementsAre(HasSubstr("key \"geofense\" is not a known key"),
                                             "key \"geofence\" is missing"));
  j = base_field();
  j["rows"][1].erase("tilt");
  EXPECT_THAT(field_problems(j), ElementsAre("key \"rows[1].tilt\" is missing"));
  EXPECT_THAT(field_problems(json::parse("[1, 2]")),
              ElementsAre("the field file must be an object, got [1,2]"));
}

TEST_F(Files, ATruncatedOrMissingFileIsNamed) {
  const std::string text = base_field().dump(2);
  const auto truncated = write("field.json", text.substr(0, text.size() * 3 / 5));
  const auto problems = check_field_file(truncated);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_THAT(problems[0], HasSubstr(truncated.string() + ": not valid JSON (the file ends early: "
                                                          "truncated?)"));
  EXPECT_THROW(load_field(truncated), std::invalid_argument);

  const auto missing = dir_ / "nowhere.json";
  EXPECT_THAT(check_field_file(missing),
              ElementsAre(missing.string() + ": cannot open: No such file or directory"));
  EXPECT_THROW(load_field(missing), std::runtime_error);
  EXPECT_THAT(check_truth_file(missing, field_from_json(base_field(), "f")),
              ElementsAre(HasSubstr("nowhere.json: cannot open")));
}

TEST_F(Files, AFileWithSeveralProblemsReportsEachOfThem) {
  json j = base_field();
  j["rows"][0]["tilt"] = 3;
  j["rows"][1]["origin"] = {7, 10};
  j["colour"] = "blue";
  const auto problems = field_problems(j);
  EXPECT_THAT(problems, ElementsAre(HasSubstr("key \"colour\" is not a known key"),
                                    "key \"rows[0].tilt\" (row R01) must be in [0, 1.2] rad, got 3",
                                    "panels R02-P05 to R02-P06 lie outside the geofence"));
  // load_field throws them all, one a line, each naming the file.
  const auto file = write("field.json", j);
  try {
    load_field(file);
    FAIL() << "nothing thrown";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_EQ(std::count(what.begin(), what.end(), '\n'), 2);
    EXPECT_THAT(what, HasSubstr(file.string() + ": key \"rows[0].tilt\""));
    EXPECT_THAT(what, HasSubstr("\n" + file.string() + ": panels R02-P05"));
  }
}

TEST_F(Files, AnomaliesPiledOnOnePanelAreBoundedAndTheirOverlapsListedUpToALimit) {
  json t = base_truth();
  t["anomalies"] = json::array();
  const auto add_crack = [&](int i) {
    json a = base_truth()["anomalies"][0];
    // Built by inserting: GCC 12 at -O3 warns falsely (-Wrestrict) on a literal + to_string.
    std::string id = std::to_string(i);
    id.insert(0, 1, 'c');
    a["id"] = id;
    t["anomalies"].push_back(a);
  };
  for (int i = 0; i < 60; ++i) add_crack(i);
  const auto listed = truth_problems(t);
  ASSERT_EQ(listed.size(), 51u);
  EXPECT_EQ(listed.front(), "anomalies c0 and c1 overlap on panel R01-P02");
  EXPECT_EQ(listed.back(), "more anomalies overlap; only the first 50 overlaps are listed");

  for (int i = 60; i < 1001; ++i) add_crack(i);
  EXPECT_THAT(truth_problems(t), ElementsAre("panel R01-P02 holds 1001 anomalies, more than the limit of 1000"));
}

TEST_F(Files, TruthProblemsAreNamedByAnomaly) {
  const auto with = [](const std::string& pointer, const json& value) {
    json j = base_truth();
    j[json::json_pointer(pointer)] = value;
    return j;
  };
  json j = with("/anomalies/0/panel", "R09-P02");
  j["anomalies"][0]["id"] = "a12";
  EXPECT_THAT(truth_problems(j),
              ElementsAre("key \"anomalies[0].panel\" (anomaly a12) refers to panel R09-P02 which does not "
                          "exist (the field has 2 rows)"));
  EXPECT_THAT(truth_problems(with("/anomalies/0/panel", "R01-P40")),
              ElementsAre("key \"anomalies[0].panel\" (anomaly a01) refers to panel R01-P40 which does not "
                          "exist (row R01 has 6 panels)"));
  EXPECT_THAT(truth_problems(with("/anomalies/0/class", "SAND")),
              ElementsAre("key \"anomalies[0].class\" must be an anomaly class (SOILING, CRACK, "
                          "BIRD, HOT_SPOT, OTHER), got \"SAND\""));
  EXPECT_THAT(truth_problems(with("/anomalies/0/panel", "R1-P2")),
              ElementsAre("key \"anomalies[0].panel\" must be a panel id like R03-P17, got \"R1-P2\""));
  // Onto the next panel of the row is fine (sand over two panels); past the row's end or a
  // panel's low or high edge is not.
  EXPECT_THAT(truth_problems(with("/anomalies/0/position", {0.95, 1.0})), IsEmpty());
  json last = with("/anomalies/0/panel", "R01-P06");
  last["anomalies"][0]["position"] = {0.95, 1.0};
  EXPECT_THAT(truth_problems(last),
              ElementsAre("anomaly a01 (0.3 x 0.04 m at u 0.95, v 1) reaches beyond panel R01-P06 "
                          "(1 x 2 m) past the ends of its row or its low or high edge"));
  EXPECT_THAT(truth_problems(with("/anomalies/0/position", {0.5, 1.99})),
              ElementsAre(HasSubstr("reaches beyond panel R01-P02")));
  // Far beyond the row, past what an int holds (fuzz_truth found the overflow): named the same.
  EXPECT_THAT(truth_problems(with("/anomalies/0/position", {1e104, 1.0})),
              ElementsAre(HasSubstr("reaches beyond panel R01-P02")));
  EXPECT_THAT(truth_problems(with("/anomalies/0/position", {-1e104, 1.0})),
              ElementsAre(HasSubstr("reaches beyond panel R01-P02")));
  EXPECT_THAT(truth_problems(with("/anomalies/0/severity", 2)),
              ElementsAre("key \"anomalies[0].severity\" (anomaly a01) must be in [0, 1], got 2"));
  EXPECT_THAT(truth_problems(with("/anomalies/1/id", "a01")),
              ElementsAre("key \"anomalies[1].id\" must differ from the id of anomalies[0], got \"a01\""));
  EXPECT_THAT(truth_problems(with("/field", "elsewhere")),
              ElementsAre("key \"field\" must be the field's name \"test\", got \"elsewhere\""));
  EXPECT_THAT(truth_problems(with("/anomalies/0/shape", "round")),
              ElementsAre(AllOf(HasSubstr("key \"anomalies[0].shape\" must be a shape (line, "),
                                HasSubstr("got \"round\""))));
  EXPECT_THAT(truth_problems(with("/anomalies/0/shape", "nest")),
              ElementsAre("key \"anomalies[0].shape\" (anomaly a01) must be a shape of class CRACK (line, "
                          "branching, star, shattered), got \"nest\""));
  EXPECT_THAT(truth_problems(with("/anomalies/1/rise_c", 90)),
              ElementsAre("key \"anomalies[1].rise_c\" (anomaly a02) must be in (0, 80] °C, got 90"));
  EXPECT_THAT(truth_problems(with("/anomalies/0/look", {{"colour", {300, 0, 0}}})),
              ElementsAre("key \"anomalies[0].look.colour\" (anomaly a01) must be 3 numbers in [0, 255], "
                          "got [300, 0, 0]"));
  EXPECT_THAT(truth_problems(with("/anomalies/0/look", {{"shine", 1}})),
              ElementsAre(HasSubstr("key \"anomalies[0].look.shine\" is not a known key")));

  // A hot spot under a crack is two findings, not a mistake.
  j = base_truth();
  j["anomalies"][1]["panel"] = "R01-P02";
  j["anomalies"][1]["position"] = {0.6, 1.0};
  EXPECT_THAT(truth_problems(j), IsEmpty());

  // Two at once: an overlap of one class on one panel (across the gap from the next panel) and a
  // missing panel.
  j = base_truth();
  j["anomalies"][1]["class"] = "CRACK";
  j["anomalies"][1]["panel"] = "R01-P03";
  j["anomalies"][1]["position"] = {-0.45, 1.0};  // on R01-P02 at u 0.65 (the gap is 0.1 m)
  j["anomalies"].push_back({{"id", "a03"},
                            {"class", "BIRD"},
                            {"panel", "R03-P01"},
                            {"position", {0.5, 0.5}},
                            {"size", {0.1, 0.1}},
                            {"severity", 0.3}});
  EXPECT_THAT(truth_problems(j),
              ElementsAre("key \"anomalies[2].panel\" (anomaly a03) refers to panel R03-P01 which does not "
                          "exist (the field has 2 rows)",
                          "anomalies a01 and a02 overlap on panel R01-P02"));
}

TEST(DefaultField, ShipsCleanAndIsTheGeneratorsOutput) {
  const std::filesystem::path share(SUNFLEET_SHARE_DIR);
  EXPECT_TRUE(check_field_file(share / "default_field.json").empty());
  const Field field = load_field(share / "default_field.json");
  EXPECT_TRUE(check_truth_file(share / "default_truth.json", field).empty());
  const Truth truth = load_truth(share / "default_truth.json", field);
  EXPECT_EQ(field.rows.size(), 4u);
  EXPECT_EQ(panel_count(field), 48u);
  EXPECT_EQ(truth.anomalies.size(), 10u);
  std::set<AnomalyClass> classes;
  for (const Anomaly& a : truth.anomalies) classes.insert(a.anomaly_class);
  EXPECT_EQ(classes.size(), 4u);
  // common/field/CMakeLists.txt says how the files were made; they must still be that.
  const GeneratedField g = generate(4, 12, 10, 1);
  EXPECT_EQ(to_json(field), to_json(g.field));
  EXPECT_EQ(to_json(truth), to_json(g.truth));
}

}  // namespace
}  // namespace sunfleet::field
