// Dispatcher with a fake clock and injected answers: accepted, rejected, retried, timed out.
#include <gtest/gtest.h>

#include <sunfleet/station/dispatcher.hpp>

namespace {

using namespace sunfleet::station;
using namespace std::chrono_literals;

const TimePoint t0 = TimePoint{} + 50s;

Plan plan(const std::string& id, int waypoints = 2) {
  Plan p{.plan_id = id, .waypoints = {}};
  for (int i = 0; i < waypoints; ++i) p.waypoints.push_back({.position_m = {1.0 * i, 0.0, 5.0}});
  return p;
}

PlanAck ack(const std::string& vehicle, const std::string& plan_id, bool accepted,
            const std::string& reason = "") {
  return {.vehicle_id = vehicle, .plan_id = plan_id, .accepted = accepted, .reason = reason};
}

TEST(Dispatcher, AcceptedOnTheFirstAttempt) {
  Dispatcher d({.ack_timeout = 500ms, .attempts = 3});
  d.begin("uav1", plan("p1"), t0);
  EXPECT_TRUE(d.pending("uav1"));
  EXPECT_EQ(d.next_deadline(), t0 + 500ms);
  EXPECT_FALSE(d.take_result("uav1"));

  EXPECT_TRUE(d.on_ack(ack("uav1", "p1", true), t0 + 120ms));
  EXPECT_FALSE(d.pending("uav1"));
  EXPECT_FALSE(d.next_deadline());
  const auto r = d.take_result("uav1");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->outcome, DispatchOutcome::accepted);
  EXPECT_EQ(r->plan_id, "p1");
  EXPECT_EQ(r->attempts, 1);
  EXPECT_TRUE(r->reason.empty());
  EXPECT_EQ(r->finished - r->started, 120ms);
  EXPECT_FALSE(d.take_result("uav1")) << "a result is handed out once";
}

TEST(Dispatcher, RejectionCarriesTheVehiclesReason) {
  Dispatcher d;
  d.begin("uav2", plan("bad"), t0);
  EXPECT_TRUE(d.on_ack(ack("uav2", "bad", false, "waypoint 1 outside the geofence"), t0 + 10ms));
  const auto r = d.take_result("uav2");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->outcome, DispatchOutcome::rejected);
  EXPECT_EQ(r->reason, "waypoint 1 outside the geofence");
}

TEST(Dispatcher, RetriesAfterEachTimeoutThenGivesUp) {
  const DispatchPolicy policy{.ack_timeout = 400ms, .attempts = 3};
  Dispatcher d(policy);
  d.begin("uav1", plan("p1", 4), t0);

  int writes = 1;  // begin() asks for the first
  for (TimePoint now = t0; now <= t0 + 2s && d.pending("uav1"); now += 1ms) {
    for (const PlanWrite& w : d.poll(now)) {
      EXPECT_EQ(w.vehicle_id, "uav1");
      EXPECT_EQ(w.plan.waypoints.size(), 4U);
      // Each resend happens exactly one ack_timeout after the previous write.
      EXPECT_EQ(now, t0 + writes * policy.ack_timeout);
      ++writes;
    }
  }
  EXPECT_EQ(writes, policy.attempts);
  const auto r = d.take_result("uav1");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->outcome, DispatchOutcome::timed_out);
  EXPECT_EQ(r->attempts, policy.attempts);
  EXPECT_EQ(r->finished - r->started, policy.attempts * policy.ack_timeout);

  EXPECT_FALSE(d.on_ack(ack("uav1", "p1", true), t0 + 3s)) << "too late";
  EXPECT_FALSE(d.take_result("uav1"));
}

TEST(Dispatcher, AnswerToARetryCountsItsAttempts) {
  Dispatcher d({.ack_timeout = 1s, .attempts = 5});
  d.begin("uav1", plan("p1"), t0);
  EXPECT_EQ(d.poll(t0 + 1s).size(), 1U);
  EXPECT_EQ(d.poll(t0 + 2s).size(), 1U);
  EXPECT_TRUE(d.on_ack(ack("uav1", "p1", true), t0 + 2500ms));
  const auto r = d.take_result("uav1");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->outcome, DispatchOutcome::accepted);
  EXPECT_EQ(r->attempts, 3);
  EXPECT_TRUE(d.poll(t0 + 10s).empty());
}

TEST(Dispatcher, AnswersToOtherPlansAndVehiclesAreIgnored) {
  Dispatcher d;
  d.begin("uav1", plan("new"), t0);
  EXPECT_FALSE(d.on_ack(ack("uav1", "old", false, "superseded"), t0 + 1ms));
  EXPECT_FALSE(d.on_ack(ack("uav2", "new", true), t0 + 1ms));
  EXPECT_TRUE(d.pending("uav1"));
  EXPECT_TRUE(d.on_ack(ack("uav1", "new", true), t0 + 2ms));
  EXPECT_FALSE(d.on_ack(ack("uav1", "new", false, "repeat"), t0 + 3ms));
  EXPECT_EQ(d.take_result("uav1")->outcome, DispatchOutcome::accepted);
}

TEST(Dispatcher, TelemetryHoldingThePlanAcceptsItWhenTheAnswerIsLost) {
  Dispatcher d({.ack_timeout = 1s, .attempts = 3});
  d.begin("uav1", plan("new"), t0);
  EXPECT_FALSE(d.on_plan_held("uav1", "old", t0 + 100ms)) << "still the plan it flew before";
  EXPECT_FALSE(d.on_plan_held("uav1", "", t0 + 100ms));
  EXPECT_FALSE(d.on_plan_held("uav2", "new", t0 + 100ms));
  EXPECT_EQ(d.poll(t0 + 1s).size(), 1U);
  EXPECT_TRUE(d.on_plan_held("uav1", "new", t0 + 1500ms));
  EXPECT_FALSE(d.pending("uav1"));
  EXPECT_TRUE(d.poll(t0 + 10s).empty());
  const auto r = d.take_result("uav1");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->outcome, DispatchOutcome::accepted);
  EXPECT_EQ(r->attempts, 2);
  EXPECT_NE(r->reason.find("telemetry"), std::string::npos) << r->reason;
  EXPECT_FALSE(d.on_ack(ack("uav1", "new", true), t0 + 1600ms)) << "the late answer finds nothing pending";
}

TEST(Dispatcher, VehiclesAreIndependent) {
  Dispatcher d({.ack_timeout = 1s, .attempts = 1});
  d.begin("uav1", plan("a"), t0);
  d.begin("uav2", plan("b"), t0 + 300ms);
  EXPECT_EQ(d.next_deadline(), t0 + 1s);
  EXPECT_TRUE(d.poll(t0 + 1s).empty());  // one attempt: uav1 gives up, nothing to resend
  EXPECT_EQ(d.take_result("uav1")->outcome, DispatchOutcome::timed_out);
  EXPECT_TRUE(d.pending("uav2"));
  EXPECT_EQ(d.next_deadline(), t0 + 1300ms);
  EXPECT_TRUE(d.on_ack(ack("uav2", "b", true), t0 + 1200ms));
  EXPECT_EQ(d.take_result("uav2")->outcome, DispatchOutcome::accepted);
}

TEST(Dispatcher, OneDispatchPerVehicleAtATime) {
  Dispatcher d;
  d.begin("uav1", plan("a"), t0);
  try {
    d.begin("uav1", plan("b"), t0);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'a'"), std::string::npos) << e.what();
  }
  d.on_ack(ack("uav1", "a", true), t0);
  EXPECT_NO_THROW(d.begin("uav1", plan("b"), t0));
  EXPECT_FALSE(d.take_result("uav1")) << "a new dispatch clears the old result";
  d.cancel("uav1");
  EXPECT_FALSE(d.pending("uav1"));
}

TEST(Dispatcher, BadInputIsRejected) {
  EXPECT_THROW(Dispatcher({.ack_timeout = 0ms, .attempts = 1}), std::invalid_argument);
  EXPECT_THROW(Dispatcher({.ack_timeout = 1s, .attempts = 0}), std::invalid_argument);
  Dispatcher d;
  EXPECT_THROW(d.begin("", plan("a"), t0), std::invalid_argument);
  EXPECT_THROW(d.begin("uav1", plan(""), t0), std::invalid_argument);
}

}  // namespace
