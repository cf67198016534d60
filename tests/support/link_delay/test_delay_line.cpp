// link_delay's decisions: packets go after the delay in arrival order, a full line refuses, and
// the blackout schedule is dark exactly when it says.
#include "delay_line.hpp"

#include <gtest/gtest.h>

namespace {

using namespace std::chrono_literals;
namespace ld = sunfleet::link_delay;

TEST(DelayLine, LetsEachPacketGoAfterTheDelayInArrivalOrder) {
  ld::DelayLine line(100ms, 8);
  const ld::Clock::time_point t0{};
  ASSERT_TRUE(line.push(7, t0));
  ASSERT_TRUE(line.push(3, t0 + 30ms));
  ASSERT_TRUE(line.push(9, t0 + 60ms));
  EXPECT_TRUE(line.due(t0 + 99ms).empty());
  EXPECT_EQ(line.next_release(), t0 + 100ms);
  EXPECT_EQ(line.due(t0 + 130ms), (std::vector<std::uint32_t>{7, 3}));
  EXPECT_EQ(line.size(), 1u);
  EXPECT_EQ(line.due(t0 + 1s), (std::vector<std::uint32_t>{9}));
  EXPECT_FALSE(line.next_release().has_value());
}

TEST(DelayLine, AFullLineRefusesAPacketUntilOneHasGone) {
  ld::DelayLine line(10ms, 2);
  const ld::Clock::time_point t0{};
  EXPECT_TRUE(line.push(1, t0));
  EXPECT_TRUE(line.push(2, t0));
  EXPECT_FALSE(line.push(3, t0));
  EXPECT_EQ(line.due(t0 + 10ms).size(), 2u);
  EXPECT_TRUE(line.push(3, t0 + 10ms));
}

TEST(DelayLine, RefusesANegativeDelayAndNoRoom) {
  EXPECT_THROW(ld::DelayLine(-1ms, 1), std::invalid_argument);
  EXPECT_THROW(ld::DelayLine(1ms, 0), std::invalid_argument);
}

TEST(Blackouts, AreDarkForTheirLengthOnceEveryPeriodFromTheFirst) {
  const ld::Blackouts b{.first = 2s, .period = 20s, .length = 2s};
  EXPECT_FALSE(b.dark(1999ms));
  EXPECT_TRUE(b.dark(2s));
  EXPECT_TRUE(b.dark(3999ms));
  EXPECT_FALSE(b.dark(4s));
  EXPECT_FALSE(b.dark(21999ms));
  EXPECT_TRUE(b.dark(22s));
  EXPECT_EQ(b.begun(1s), 0);
  EXPECT_EQ(b.begun(2s), 1);
  EXPECT_EQ(b.begun(21999ms), 1);
  EXPECT_EQ(b.begun(42s), 3);
}

TEST(Blackouts, NoneWithoutAPeriodOrALength) {
  EXPECT_FALSE((ld::Blackouts{.first = 0s, .period = 0s, .length = 2s}).dark(1s));
  EXPECT_FALSE((ld::Blackouts{.first = 0s, .period = 20s, .length = 0s}).dark(0s));
  EXPECT_EQ((ld::Blackouts{.first = 0s, .period = 0s, .length = 2s}).begun(1h), 0);
}

}  // namespace
