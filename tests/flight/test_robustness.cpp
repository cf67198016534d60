#include <cmath>
#include <cstdio>
#include <memory>

#include <gtest/gtest.h>

#include "sunfleet/flight/gains.hpp"
#include "sunfleet/flight/simulation.hpp"

using namespace sunfleet::flight;

// 5 m/s wind with 1 m/s seeded gusts, on a plant 20 % heavier in mass and inertia than
// the one every controller was designed for.
TEST(Robustness, WindGustsAndMismatchSideBySide) {
  const std::string share = SUNFLEET_SHARE_DIR;
  const Params nominal;
  const Scenario robust = make_scenario("robust_ideal");
  const Scenario calm = make_scenario("sweep");
  std::printf("  %-8s %14s %14s %12s\n", "", "calm rms (m)", "robust rms (m)", "robust max");
  double ntsmc_rms = 1e9;
  for (const char* name : {"ntsmc", "smc", "pid"}) {
    const ControllerConfig c = load_controller_config(share + "/gains_" + name + ".json");
    const auto controller = make_controller(c, nominal);
    const Metrics m0 = simulate(nominal, *controller, calm);
    const Metrics m1 = simulate(nominal, *controller, robust);
    std::printf("  %-8s %14.4f %14.4f %12.4f %s\n", name, m0.rms_position_error, m1.rms_position_error,
                m1.max_position_error, m1.diverged ? "DIVERGED" : "");
    EXPECT_FALSE(m1.diverged) << name;
    if (std::string(name) == "ntsmc") ntsmc_rms = m1.rms_position_error;
  }
  EXPECT_LT(ntsmc_rms, 0.05);
}

// simulate_cost is what the tuner flies: the cost's sums exactly as simulate() gathers
// them, for every controller, with and without realism, from a tabulated reference and
// from one computed step by step, and for a run that diverges.
TEST(CostRun, GivesSimulatesCostToTheBit) {
  const std::string share = SUNFLEET_SHARE_DIR;
  const Params nominal;
  Scenario computed = make_scenario("offset");
  computed.name = "offset, computed";
  computed.trajectory = std::make_shared<Helix>(Eigen::Vector3d(0, 0, 2), 2.0, 0.6, 0.1, 20.0);
  computed.duration = 4.0;
  Scenario falling = make_scenario("offset");
  falling.name = "offset, 3x heavier";
  falling.mismatch.mass_scale = 3.0;
  for (const char* name : {"ntsmc", "smc", "pid"}) {
    const ControllerConfig c = load_controller_config(share + "/gains_" + name + ".json");
    for (const Scenario& s : {make_scenario("offset"), make_scenario("robust"), computed, falling}) {
      const auto a = make_controller(c, nominal);
      const auto b = make_controller(c, nominal);
      const Metrics whole = simulate(nominal, *a, s);
      const Metrics cost = simulate_cost(nominal, *b, s, 0.99);
      EXPECT_EQ(cost.j1, whole.j1) << name << " on " << s.name;
      EXPECT_EQ(cost.j2, whole.j2) << name << " on " << s.name;
      EXPECT_EQ(cost.duration, whole.duration) << name << " on " << s.name;
      EXPECT_EQ(cost.diverged, whole.diverged) << name << " on " << s.name;
      EXPECT_FALSE(cost.abandoned);
    }
  }
}

TEST(CostRun, StopsOnceItsCostReachesTheBoundWithALowerBoundOfTheWholeRun) {
  const Params nominal;
  const ControllerConfig c = load_controller_config(std::string(SUNFLEET_SHARE_DIR) + "/gains_ntsmc.json");
  const Scenario s = make_scenario("offset");
  const auto a = make_controller(c, nominal);
  const double whole = simulate(nominal, *a, s).cost(0.99);
  for (const double share : {0.2, 0.5, 0.9}) {
    const auto b = make_controller(c, nominal);
    const Metrics m = simulate_cost(nominal, *b, s, 0.99, share * whole);
    EXPECT_TRUE(m.abandoned) << share;
    EXPECT_FALSE(m.diverged) << share;
    EXPECT_GE(m.cost(0.99), share * whole) << share;
    EXPECT_LE(m.cost(0.99), whole) << share;
    EXPECT_LT(m.duration, s.duration) << "a run stopped at " << share << " of its cost flew to the end";
  }
  const auto b = make_controller(c, nominal);
  EXPECT_FALSE(simulate_cost(nominal, *b, s, 0.99, std::nextafter(whole, 1e300)).abandoned);
}
