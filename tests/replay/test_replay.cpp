// The playback clock (recording time onto wall time) and the live / reprocessed report
// comparison: pure value types and functions.
#include <gtest/gtest.h>

#include <sunfleet/replay/playback_clock.hpp>
#include <sunfleet/reprocess/reprocess.hpp>

namespace {

using namespace std::chrono_literals;
using sunfleet::replay::PlaybackClock;
namespace rp = sunfleet::reprocess;

const PlaybackClock::Steady::time_point kWall{std::chrono::seconds(1000)};
constexpr std::int64_t kS = 1'000'000'000;

TEST(PlaybackClock, ScalesRecordedTimeBySpeed) {
  PlaybackClock c(10 * kS, kWall, 4.0, false);
  EXPECT_EQ(*c.due(14 * kS, kWall), kWall + 1s);
  EXPECT_EQ(c.position(kWall + 2s), 18 * kS);
  c.set_speed(0.5, kWall + 2s);
  EXPECT_EQ(*c.due(19 * kS, kWall + 2s), kWall + 4s);
}

TEST(PlaybackClock, PauseHoldsThePositionAndResumeGoesOnFromIt) {
  PlaybackClock c(0, kWall, 1.0, false);
  c.pause(kWall + 3s);
  EXPECT_FALSE(c.due(5 * kS, kWall + 10s));
  EXPECT_EQ(c.position(kWall + 10s), 3 * kS);
  c.resume(kWall + 10s);
  EXPECT_EQ(*c.due(5 * kS, kWall + 10s), kWall + 12s);
}

TEST(PlaybackClock, SeekJumpsBothWaysAndMaxSpeedNeverWaits) {
  PlaybackClock c(0, kWall, 2.0, false);
  c.seek(100 * kS, kWall + 1s);
  EXPECT_EQ(c.position(kWall + 1s), 100 * kS);
  c.seek(40 * kS, kWall + 2s);
  EXPECT_EQ(*c.due(42 * kS, kWall + 2s), kWall + 3s);
  PlaybackClock max(0, kWall, 0.0, false);
  EXPECT_EQ(*max.due(3600 * kS, kWall + 5s), kWall + 5s);
  max.advance_to(7 * kS);
  EXPECT_EQ(max.position(kWall + 99s), 7 * kS);
}

TEST(PlaybackClock, RefusesSpeedsOutsideTheRange) {
  EXPECT_THROW(PlaybackClock(0, kWall, 0.05, false), std::invalid_argument);
  EXPECT_THROW(PlaybackClock(0, kWall, 101.0, false), std::invalid_argument);
  PlaybackClock c(0, kWall, 1.0, false);
  EXPECT_THROW(c.set_speed(-1.0, kWall), std::invalid_argument);
}

rp::Finding f(std::string id, std::string cls, std::string panel, double x) {
  return {std::move(id), std::move(cls), std::move(panel), Eigen::Vector3d(x, 0, 0)};
}

TEST(ReportDiff, SaysWhatBecameOfEachReport) {
  const std::vector<rp::Finding> live{f("L1", "CRACK", "R01-P01", 1.0), f("L2", "BIRD", "R01-P02", 5.0),
                                      f("L3", "SOILING", "R01-P03", 9.0), f("L4", "CRACK", "R02-P01", 2.0)};
  const std::vector<rp::Finding> fresh{f("F1", "CRACK", "R01-P01", 1.005), f("F2", "BIRD", "R01-P02", 5.1),
                                       f("F3", "HOT_SPOT", "R01-P03", 9.0), f("F5", "CRACK", "R03-P01", 2.0)};
  const auto d = rp::diff(live, fresh);
  ASSERT_EQ(d.size(), 5U);
  std::map<std::string, rp::Change> by;
  for (const auto& e : d) by[e.live_id + "/" + e.fresh_id] = e.change;
  EXPECT_EQ(by["L1/F1"], rp::Change::same);
  EXPECT_EQ(by["L2/F2"], rp::Change::moved);
  EXPECT_EQ(by["L3/F3"], rp::Change::reclassified);
  EXPECT_EQ(by["L4/"], rp::Change::lost);
  EXPECT_EQ(by["/F5"], rp::Change::added);
  // The input order does not matter, so the CSV is deterministic.
  const std::vector<rp::Finding> shuffled{fresh[3], fresh[1], fresh[0], fresh[2]};
  EXPECT_EQ(rp::diff_csv(d), rp::diff_csv(rp::diff(live, shuffled)));
  EXPECT_TRUE(rp::diff_csv(d).starts_with("change,panel,live_id,fresh_id,live_class,fresh_class,distance_m\r\n"));
}

TEST(ReportDiff, PairsOneToOneClosestFirst) {
  const auto d = rp::diff({f("L1", "CRACK", "P", 0.0), f("L2", "CRACK", "P", 0.2)}, {f("F1", "CRACK", "P", 0.19)});
  ASSERT_EQ(d.size(), 2U);
  for (const auto& e : d) {
    if (e.change == rp::Change::lost) {
      EXPECT_EQ(e.live_id, "L1");
    }
    if (e.change == rp::Change::same) {
      EXPECT_EQ(e.live_id, "L2");
    }
  }
}

}  // namespace
