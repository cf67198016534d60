#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "sunfleet/flight/channel_laws.hpp"
#include "sunfleet/flight/gains.hpp"
#include "sunfleet/flight/simulation.hpp"

using namespace sunfleet::flight;

namespace {

const std::string kShare = SUNFLEET_SHARE_DIR;

ControllerConfig shipped(const std::string& name) { return load_controller_config(kShare + "/" + name); }

struct Flight {
  Metrics metrics;
  double max_tilt = 0;  ///< rad
};

Flight fly(const ControllerConfig& c, const Scenario& s, const Params& p = {}) {
  const auto controller = make_controller(c, p);
  Flight f;
  f.metrics = simulate(p, *controller, s, [&](const Sample& k) {
    f.max_tilt = std::max({f.max_tilt, std::abs(k.x[idx::phi]), std::abs(k.x[idx::theta])});
  });
  return f;
}

void print_row(const char* label, const Metrics& m) {
  std::printf("  %-28s J(e) %-10.4g J(u) %-10.5g (floor %.5g)  rms %.4f m  max %.4f m  chatter %-9.4g %s\n", label,
              m.je, m.ju, m.ju_floor, m.rms_position_error, m.max_position_error, m.chattering,
              m.diverged ? "DIVERGED" : "");
}

}  // namespace

// Within three ulp of the long-double root, over the whole exponent range and across every
// piece of the mantissa's table.
TEST(Root, IsWithinThreeUlpOfTheLongDoubleRoot) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> exponent(-700, 700);
  for (int q : {3, 5, 7, 9}) {
    const OddRoot root(q);
    long double worst = 0;
    for (int i = 0; i < 200000; ++i) {
      const double a = std::exp(exponent(rng));
      const long double exact = std::pow(static_cast<long double>(a), 1.0L / q);
      worst = std::max(worst, std::abs(static_cast<long double>(root(a)) / exact - 1.0L));
    }
    EXPECT_LT(worst, 7e-16L) << "q = " << q;
  }
}

TEST(Root, MatchesLibmToFourteenDigits) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> exponent(-30, 10);
  for (int q : {3, 5, 7, 9}) {
    double worst = 0;
    for (int i = 0; i < 100000; ++i) {
      const double a = std::exp(exponent(rng));
      worst = std::max(worst, std::abs(root_nonnegative(a, q) / std::pow(a, 1.0 / q) - 1.0));
    }
    EXPECT_LT(worst, 1e-14) << "q = " << q;
  }
  EXPECT_EQ(cbrt_nonnegative(0.0), 0.0);
  EXPECT_DOUBLE_EQ(cbrt_nonnegative(27.0), 3.0);
  EXPECT_NEAR(cbrt_nonnegative(1e-310), std::cbrt(1e-310), 1e-115);  // subnormal
}

// The compile-time γ is a speed-up only: the same numbers as γ read at run time, bit for
// bit, across the band, the boundary layer and zero rate.
template <int P, int Q>
void expect_same_as_runtime_gamma() {
  SlidingModeGains g;
  g.p = P;
  g.q = Q;
  g.k << 3, 3.5, 4, 190, 200, 50;
  g.lambda << 0.28, 0.24, 0.31, 0.015, 0.019, 0.01;
  g.boundary_layer = 0.05;
  NtsmcLaw<P, Q> fixed(g);
  NtsmcLaw<> runtime(g);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> exponent(-12, 2), unit(-1, 1);
  for (int i = 0; i < 20000; ++i) {
    const int channel = i % kChannels;
    const double e = unit(rng), de = i % 97 == 0 ? 0.0 : std::copysign(std::exp(exponent(rng)), unit(rng));
    double s_fixed = 0, s_runtime = 0;
    ASSERT_EQ(fixed.accel(channel, e, de, 1e-3, s_fixed), runtime.accel(channel, e, de, 1e-3, s_runtime))
        << "gamma " << P << "/" << Q << ", e " << e << ", de " << de;
    ASSERT_EQ(s_fixed, s_runtime);
    ASSERT_EQ(fixed.surface(channel, e, de), runtime.surface(channel, e, de));
  }
}

TEST(Ntsmc, CompileTimeGammaComputesWhatTheRuntimeGammaDoes) {
  expect_same_as_runtime_gamma<5, 3>();
  expect_same_as_runtime_gamma<7, 5>();
  using SevenFifths = NtsmcLaw<7, 5>;
  EXPECT_THROW(SevenFifths(SlidingModeGains{}), std::invalid_argument);  // the default γ is 5/3
}

// One channel, a pure double integrator ë = v: the law must reach S = 0 and then
// bring e to zero in the finite time the sliding dynamics predict.
TEST(Ntsmc, OneChannelReachesTheSurfaceAndConvergesInFiniteTime) {
  SlidingModeGains g;
  g.k.setConstant(2.0);
  g.lambda.setConstant(0.5);
  NtsmcLaw law(g);
  const double gamma = 5.0 / 3.0, dt = 1e-5;
  double e = 1.0, de = 0.0, t = 0, t_surface = -1, t_zero = -1, e_at_surface = 0;
  while (t < 10.0) {
    double s = 0;
    const double a = law.accel(0, e, de, dt, s);
    de += a * dt;
    e += de * dt;
    t += dt;
    if (t_surface < 0 && std::abs(law.surface(0, e, de)) < 1e-3) {
      t_surface = t;
      e_at_surface = e;
    }
    if (t_surface > 0 && t_zero < 0 && std::abs(e) < 1e-4) t_zero = t;
  }
  ASSERT_GT(t_surface, 0) << "never reached S = 0";
  ASSERT_GT(t_zero, 0) << "never reached e = 0";
  // On S = 0: ė = −sign(e)(|e|/λ)^(1/γ), which reaches zero at
  // t = λ^(1/γ) |e|^(1 − 1/γ) / (1 − 1/γ) — finite, unlike any linear surface.
  const double predicted = std::pow(0.5, 1 / gamma) * std::pow(std::abs(e_at_surface), 1 - 1 / gamma) / (1 - 1 / gamma);
  std::printf("  surface reached at %.3f s (e = %.3f); e = 0 at %.3f s, sliding-phase prediction %.3f s\n",
              t_surface, e_at_surface, t_zero, t_surface + predicted);
  EXPECT_LT(t_zero, t_surface + 1.1 * predicted);
  EXPECT_LT(std::abs(e), 1e-4);
  EXPECT_LT(std::abs(de), 1e-3);
}

TEST(Smc, OneChannelConvergesExponentiallyOnTheSurface) {
  SlidingModeGains g;
  g.k.setConstant(2.0);
  g.lambda.setConstant(1.5);
  const SmcLaw law(g);
  double e = 1.0, de = 0.0, s = 0.0;
  const double dt = 1e-5;
  for (double t = 0; t < 8.0; t += dt) {
    de += law.accel(0, e, de, dt, s) * dt;
    e += de * dt;
  }
  EXPECT_LT(std::abs(e), 1e-3);
}

TEST(Cascade, DefaultGainsTrackTheSweepAndTheHelixWithBoundedAttitude) {
  const ControllerConfig c = shipped("gains_ntsmc.json");
  for (const char* name : {"sweep", "helix"}) {
    const Flight f = fly(c, make_scenario(name));
    print_row(name, f.metrics);
    std::printf("  %-28s max tilt %.3f rad\n", name, f.max_tilt);
    EXPECT_FALSE(f.metrics.diverged) << name;
    EXPECT_LT(f.metrics.rms_position_error, 0.02) << name;
    EXPECT_LT(f.metrics.max_position_error, 0.05) << name;
    EXPECT_LT(f.max_tilt, c.max_tilt + 0.05) << name;
  }
}

TEST(Cascade, EveryControllerFliesTheSweep) {
  for (const char* file : {"gains_ntsmc.json", "gains_smc.json", "gains_pid.json"}) {
    const Flight f = fly(shipped(file), make_scenario("sweep"));
    print_row(file, f.metrics);
    EXPECT_FALSE(f.metrics.diverged) << file;
    EXPECT_LT(f.metrics.rms_position_error, 0.05) << file;
  }
}

// The paper does not say where φ̇d, φ̈d, θ̇d, θ̈d come from. Flown over the sweep for
// the law as printed (sign(S)) and with the boundary layer, each with the shipped inner
// loop and one ten times softer (closer to the paper's Table 1 pitch gains):
// - the command filter flies every variant but the soft sign(S) one, which nothing flies;
// - finite differences of the non-smooth φd, θd blow the torques up under sign(S), and
//   with a boundary layer they track best while the inner loop is stiff;
// - zero derivatives leave the inner loop a lagging regulator that only a stiff inner
//   loop tolerates.
TEST(Cascade, AttitudeReferenceDerivativesDecideWhetherTheCascadeFlies) {
  const Scenario s = make_scenario("sweep");
  const char* modes[] = {"filter", "finite_difference", "zero"};
  Metrics m[2][2][3];  // [boundary layer][soft inner][mode]
  for (int bl = 0; bl < 2; ++bl) {
    for (int soft = 0; soft < 2; ++soft) {
      for (int mode = 0; mode < 3; ++mode) {
        ControllerConfig c = shipped("gains_ntsmc.json");
        c.sliding.boundary_layer = bl ? 0.05 : 0.0;
        if (soft) {
          c.sliding.k[3] = c.sliding.k[4] = 6.0;
          c.sliding.lambda[3] = c.sliding.lambda[4] = 0.8;
        }
        c.attitude_reference.mode = static_cast<ReferenceDerivatives>(mode);
        m[bl][soft][mode] = fly(c, s).metrics;
        const std::string label = std::string(bl ? "sat(S/Φ), " : "sign(S), ") + (soft ? "soft inner, " : "stiff inner, ") + modes[mode];
        print_row(label.c_str(), m[bl][soft][mode]);
      }
    }
  }
  const auto flies = [](const Metrics& x) { return !x.diverged && x.rms_position_error < 0.05; };
  // sign(S) as printed, stiff inner loop, filter: it flies, if roughly (10 cm with the
  // gains tuned for the boundary layer).
  EXPECT_TRUE(!m[0][0][0].diverged && m[0][0][0].rms_position_error < 0.15);
  EXPECT_TRUE(flies(m[1][0][0]));
  EXPECT_TRUE(flies(m[1][1][0]));
  // sign(S): finite differences are far worse than the filter.
  EXPECT_GT(m[0][0][1].rms_position_error, 5 * m[0][0][0].rms_position_error);
  EXPECT_GT(m[0][0][1].chattering, 20 * m[0][0][0].chattering);
  // A soft inner loop with zero derivatives does not track.
  for (int bl = 0; bl < 2; ++bl)
    EXPECT_TRUE(m[bl][1][2].diverged || m[bl][1][2].rms_position_error > 5 * m[1][1][0].rms_position_error);
}

TEST(Cascade, BoundaryLayerRemovesTheChattering) {
  ControllerConfig c = shipped("gains_ntsmc.json");
  c.sliding.boundary_layer = 0.0;
  const Metrics sign = fly(c, make_scenario("sweep")).metrics;
  c.sliding.boundary_layer = 0.05;
  const Metrics sat = fly(c, make_scenario("sweep")).metrics;
  print_row("sign(S)", sign);
  print_row("sat(S/0.05)", sat);
  EXPECT_GT(sign.chattering, 10 * sat.chattering);
}

// Hovering on an exact reference from 1 mm off, NTSMC used to settle into a ±0.25° roll
// limit cycle at about 4 Hz: the slope of its equivalent term |ė|^(2−γ), capped only at
// half the sampling rate, is a damping gain far above what the x, y loops can follow
// through the 25 rad/s command filter and the attitude loop, so the equilibrium is
// unstable and the oscillation grows until the gain falls with amplitude. Capped at half
// the filter's bandwidth, the hover is still, like SMC's and PID's.
TEST(Ntsmc, HoversOnAnExactReferenceWithoutALimitCycle) {
  Scenario s;
  s.name = "hover";
  s.trajectory = std::make_shared<TakeoffHover>(Eigen::Vector3d(0, 0, 2), 2.0, 1.0);
  s.duration = 10.0;
  s.initial_offset[idx::y] = 1e-3;
  for (const char* file : {"gains_ntsmc.json", "gains_smc.json", "gains_pid.json"}) {
    const auto controller = make_controller(shipped(file), Params{});
    double early = 0, late = 0;  // max |φ| over 5–7.5 s and 7.5–10 s, rad
    simulate(Params{}, *controller, s, [&](const Sample& k) {
      double& roll = k.t < 7.5 ? early : late;
      if (k.t > 5.0) roll = std::max(roll, std::abs(k.x[idx::phi]));
    });
    std::printf("  %-18s max |roll| 5-7.5 s %.3g deg, 7.5-10 s %.3g deg\n", file, early * 180 / M_PI, late * 180 / M_PI);
    EXPECT_LT(late, 0.8 * early) << file << ": the roll does not die out";
    if (std::string(file) == "gains_ntsmc.json") {
      EXPECT_LT(late * 180 / M_PI, 1e-3);
    }
  }
}

// The paper's Table 1 on this plant, reported as it is: its plant and trajectory are
// unpublished, so the gains need not fly here. The shipped PSO gains must do clearly
// better.
TEST(Paper, Table1AgainstThePsoGains) {
  const Scenario s = make_scenario("sweep");
  const Flight paper = fly(shipped("paper_table1.json"), s);
  const Flight pso = fly(shipped("gains_ntsmc.json"), s);
  print_row("paper Table 1", paper.metrics);
  print_row("PSO (shipped)", pso.metrics);
  EXPECT_FALSE(pso.metrics.diverged);
  EXPECT_TRUE(paper.metrics.diverged || pso.metrics.je * 10 < paper.metrics.je);
}

// The paper's Table 2 claim: NTSMC beats SMC on both J(e) and J(u). Each controller's
// shipped gains are the PSO optimum of the same cost on the same scenario set, so the
// claim that must hold is the one the swarm optimised: NTSMC reaches the lower J. Whether
// it also wins on both Table 2 columns is printed per scenario, as the paper's claim
// depends on its unpublished plant and trajectory.
TEST(Paper, Table2NtsmcAgainstSmc) {
  const ControllerConfig ntsmc = shipped("gains_ntsmc.json"), smc = shipped("gains_smc.json");
  const double alpha = 0.99;
  const Scenario tuning = make_scenario("offset");
  const Metrics tn = fly(ntsmc, tuning).metrics, ts = fly(smc, tuning).metrics;
  std::printf("  tuning cost J = αJ1 + (1−α)J2 on \"offset\": NTSMC %.6f, SMC %.6f\n", tn.cost(alpha), ts.cost(alpha));
  EXPECT_LT(tn.cost(alpha), ts.cost(alpha));
  for (const char* name : {"sweep", "offset", "helix", "robust_ideal"}) {
    const Metrics a = fly(ntsmc, make_scenario(name)).metrics;
    const Metrics b = fly(smc, make_scenario(name)).metrics;
    std::printf("  %s:\n", name);
    print_row("NTSMC", a);
    print_row("SMC", b);
    const bool je = a.je < b.je, ju = a.ju < b.ju;
    std::printf("  -> NTSMC %s SMC on both J(e) and J(u)%s\n", je && ju ? "beats" : "does NOT beat",
                je && ju ? "" : (je ? " (better J(e) only)" : (ju ? " (better J(u) only)" : " (worse on both)")));
    EXPECT_FALSE(a.diverged) << name;
  }
}
