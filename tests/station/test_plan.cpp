// Waypoint files: what is read, and every mistake named with its file and key ("waypoints[1].speed").
#include <gtest/gtest.h>

#include <filesystem>

#include <sunfleet/station/plan.hpp>

namespace {

using namespace sunfleet::station;

TEST(PlanFile, ReadsEveryFieldAndAppliesDefaults) {
  const Plan p = load_plan(std::filesystem::path(SUNFLEET_TEST_DATA_DIR) / "plan_square.json");
  EXPECT_EQ(p.plan_id, "square-10m");
  ASSERT_EQ(p.waypoints.size(), 4U);
  EXPECT_EQ(p.waypoints[1].position_m, Eigen::Vector3d(10.0, 0.0, 5.0));
  EXPECT_EQ(p.waypoints[1].yaw_rad, 1.5707963267948966);
  EXPECT_EQ(p.waypoints[1].speed_mps, 2.5);
  EXPECT_TRUE(p.waypoints[1].capture);
  EXPECT_EQ(p.waypoints[1].hold_s, 1.5);
  // Waypoint 2 gives only position and speed.
  EXPECT_EQ(p.waypoints[2].yaw_rad, Waypoint{}.yaw_rad);
  EXPECT_EQ(p.waypoints[2].speed_mps, 3.0);
  EXPECT_EQ(p.waypoints[2].capture, Waypoint{}.capture);
  EXPECT_EQ(p.waypoints[2].hold_s, Waypoint{}.hold_s);
  // Waypoint 3 gives no speed.
  EXPECT_EQ(p.waypoints[3].speed_mps, Waypoint{}.speed_mps);
  EXPECT_EQ(p.waypoints[3].position_m.z(), 5.5);
}

std::string error_of(const std::string& text) {
  try {
    parse_plan(text, "mission.json");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no exception>";
}

struct BadFile {
  const char* text;
  std::vector<const char*> mentions;
};

TEST(PlanFile, MistakesAreNamed) {
  const std::vector<BadFile> cases{
      {R"({"plan_id": "p", "waypoints": [)", {"mission.json", "not valid JSON"}},
      {R"([1, 2])", {"mission.json", "the waypoint file must be an object"}},
      {R"({"waypoints": [{"position": [0, 0, 1]}]})", {"mission.json", "key \"plan_id\" is missing"}},
      {R"({"plan_id": "", "waypoints": [{"position": [0, 0, 1]}]})", {"\"plan_id\"", "non-empty"}},
      {R"({"plan_id": "p", "waypoints": []})", {"\"waypoints\"", "non-empty"}},
      {R"({"plan_id": "p", "waypoint": []})", {"key \"waypoint\" is not a known key"}},
      {R"({"plan_id": "p", "waypoints": [{"position": [0, 0, 1]}, {"position": [0, 1]}]})",
       {"mission.json: key \"waypoints[1].position\"", "array of 3 numbers", "[0,1]"}},
      {R"({"plan_id": "p", "waypoints": [{"speed": 2}]})", {"waypoints[0]", "\"waypoints[0].position\" is missing"}},
      {R"({"plan_id": "p", "waypoints": [{"position": [0, "a", 1]}]})", {"waypoints[0]", "number"}},
      {R"({"plan_id": "p", "waypoints": [{"position": [0, 1e999, 1]}]})",
       {"mission.json", "1e999"}},
      {R"({"plan_id": "p", "waypoints": [{"position": [0, 0, 1]}, {"position": [0, 0, 1], "speed": -1}]})",
       {"waypoints[1]", "speed\"", "must be > 0"}},
      {R"({"plan_id": "p", "waypoints": [{"position": [0, 0, 1], "hold": -0.5}]})",
       {"waypoints[0]", "hold\""}},
      {R"({"plan_id": "p", "waypoints": [{"position": [0, 0, 1], "capture": 1}]})",
       {"waypoints[0]", "capture\""}},
      {R"({"plan_id": "p", "waypoints": [{"position": [0, 0, 1], "yaw_deg": 90}]})",
       {"waypoints[0]", "key \"waypoints[0].yaw_deg\" is not a known key"}},
  };
  for (const auto& c : cases) {
    const std::string what = error_of(c.text);
    for (const char* m : c.mentions)
      EXPECT_NE(what.find(m), std::string::npos) << c.text << "\n -> " << what;
  }
}

TEST(PlanFile, MissingFileIsNamed) {
  try {
    load_plan("/nonexistent/plan.json");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/plan.json"), std::string::npos) << e.what();
  }
}

}  // namespace
