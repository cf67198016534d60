#include <cstdio>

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
