#include "sunfleet/flight/params.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace sunfleet::flight {
namespace {

using nlohmann::json;

void expect_same(const Params& a, const Params& b) {
  EXPECT_EQ(a.mass, b.mass);
  EXPECT_EQ(a.inertia, b.inertia);
  EXPECT_EQ(a.rotor_inertia, b.rotor_inertia);
  EXPECT_EQ(a.arm_length, b.arm_length);
  EXPECT_EQ(a.thrust_factor, b.thrust_factor);
  EXPECT_EQ(a.drag_factor, b.drag_factor);
  EXPECT_EQ(a.translational_friction, b.translational_friction);
  EXPECT_EQ(a.rotational_drag, b.rotational_drag);
  EXPECT_EQ(a.gravity, b.gravity);
  EXPECT_EQ(a.rotor_speed_max, b.rotor_speed_max);
}

/// What `f` throws as an `Error`; a failure if it throws nothing.
template <typename Error, typename F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "nothing thrown";
  return {};
}

std::string rejection(const json& j) {
  return message_of<std::invalid_argument>([&] { params_from_json(j, "params.json"); });
}

TEST(Params, DefaultFileHoldsEveryKeyAndEqualsTheDefaults) {
  const std::string file = std::string(SUNFLEET_SHARE_DIR) + "/default_params.json";
  expect_same(load_params(file), Params{});
  // Every key is spelled out in the file a user copies, none left to the code defaults.
  const json written = to_json(Params{});
  std::ifstream in(file);
  const json in_file = json::parse(in);
  for (const auto& [key, value] : written.items()) EXPECT_TRUE(in_file.contains(key)) << key;
  EXPECT_EQ(in_file.size(), written.size());
}

TEST(Params, RoundTripsThroughJson) {
  Params p;
  p.mass = 1.3;
  p.inertia = {0.01, 0.012, 0.02};
  p.rotor_inertia = 0.0;
  p.arm_length = 0.3;
  p.thrust_factor = 5e-6;
  p.drag_factor = 2e-7;
  p.translational_friction = {0.01, 0.02, 0.0};
  p.rotational_drag = {1e-3, 2e-3, 3e-3};
  p.gravity = 9.80665;
  p.rotor_speed_max = 900.0;
  const json j = to_json(p);
  const std::set<std::string> keys{"mass", "inertia", "rotor_inertia", "arm_length",
                                   "thrust_factor", "drag_factor", "translational_friction",
                                   "rotational_drag", "gravity", "rotor_speed_max"};
  std::set<std::string> written;
  for (const auto& [key, value] : j.items()) written.insert(key);
  EXPECT_EQ(written, keys);
  expect_same(params_from_json(json::parse(j.dump()), "round trip"), p);
}

TEST(Params, MissingKeysKeepTheirDefaults) {
  const Params p = params_from_json(json{{"mass", 0.6}}, "params.json");
  EXPECT_EQ(p.mass, 0.6);
  Params expected;
  expected.mass = 0.6;
  expect_same(p, expected);
}

TEST(Params, RejectsBadValuesNamingTheKey) {
  const std::string negative = rejection(json{{"mass", -1}});
  EXPECT_NE(negative.find("params.json"), std::string::npos) << negative;
  EXPECT_NE(negative.find("\"mass\""), std::string::npos) << negative;
  EXPECT_NE(negative.find("-1"), std::string::npos) << negative;

  const std::string zero_inertia = rejection(json{{"inertia", {0.005, 0.0, 0.009}}});
  EXPECT_NE(zero_inertia.find("\"inertia\""), std::string::npos) << zero_inertia;

  EXPECT_NE(rejection(json{{"gravity", nullptr}}).find("\"gravity\""), std::string::npos);
  EXPECT_NE(rejection(json{{"arm_length", "0.25"}}).find("\"arm_length\""), std::string::npos);
  EXPECT_NE(rejection(json{{"rotor_inertia", -1e-5}}).find("\"rotor_inertia\""),
            std::string::npos);
  EXPECT_NE(rejection(json{{"rotational_drag", {0.0, 0.0, nullptr}}}).find("\"rotational_drag\""),
            std::string::npos);

  const std::string short_array = rejection(json{{"translational_friction", {0.1, 0.1}}});
  EXPECT_NE(short_array.find("\"translational_friction\""), std::string::npos) << short_array;
  EXPECT_NE(short_array.find("array of 3"), std::string::npos) << short_array;
  EXPECT_NE(rejection(json{{"inertia", 0.005}}).find("array of 3"), std::string::npos);

  const std::string unknown = rejection(json{{"mas", 0.5}});
  EXPECT_NE(unknown.find("key \"mas\" is not a known key"), std::string::npos) << unknown;

  EXPECT_NE(rejection(json::array({1, 2})).find("the parameter file must be an object"), std::string::npos);
}

TEST(Params, RejectsAVehicleThatCannotHover) {
  // 4 b ω_max² = 4 · 2.98e-6 · 100² = 0.119 N against m g = 4.77 N.
  const std::string msg = rejection(json{{"rotor_speed_max", 100.0}});
  EXPECT_NE(msg.find("hover"), std::string::npos) << msg;
  EXPECT_NE(msg.find("rotor_speed_max"), std::string::npos) << msg;
  // Just above the weight is accepted: ω_max² = 1.01 m g / (4 b).
  const Params d;
  const double enough = std::sqrt(1.01 * d.mass * d.gravity / (4.0 * d.thrust_factor));
  EXPECT_NO_THROW(params_from_json(json{{"rotor_speed_max", enough}}, "params.json"));
}

TEST(Params, FileErrorsNameTheFile) {
  const std::string dir = SUNFLEET_TEST_DATA_DIR;
  const auto load_error = [&](const std::string& name) {
    return message_of<std::invalid_argument>([&] { load_params(dir + "/" + name); });
  };
  const std::string truncated = load_error("truncated_params.json");
  EXPECT_NE(truncated.find("truncated_params.json"), std::string::npos) << truncated;
  EXPECT_NE(truncated.find("byte"), std::string::npos) << truncated;

  const std::string negative = load_error("negative_mass_params.json");
  EXPECT_NE(negative.find("negative_mass_params.json"), std::string::npos) << negative;
  EXPECT_NE(negative.find("\"mass\""), std::string::npos) << negative;

  const std::string overflow = load_error("overflow_params.json");
  EXPECT_NE(overflow.find("overflow_params.json"), std::string::npos) << overflow;

  const std::string missing =
      message_of<std::runtime_error>([&] { load_params(dir + "/no_such_params.json"); });
  EXPECT_NE(missing.find("no_such_params.json"), std::string::npos) << missing;
}

TEST(Params, MismatchScalesMassAndInertiaOnly) {
  const Params nominal;
  const Params real = apply(nominal, Mismatch{1.2, 0.8});
  EXPECT_DOUBLE_EQ(real.mass, 1.2 * nominal.mass);
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(real.inertia[i], 0.8 * nominal.inertia[i]);
  Params unchanged = real;
  unchanged.mass = nominal.mass;
  unchanged.inertia = nominal.inertia;
  expect_same(unchanged, nominal);

  EXPECT_NE(message_of<std::invalid_argument>([&] { apply(nominal, Mismatch{0.0, 1.0}); })
                .find("mass_scale"),
            std::string::npos);
  EXPECT_NE(message_of<std::invalid_argument>([&] { apply(nominal, Mismatch{NAN, 1.0}); })
                .find("mass_scale"),
            std::string::npos);
  EXPECT_NE(message_of<std::invalid_argument>([&] { apply(nominal, Mismatch{1.0, -0.5}); })
                .find("inertia_scale"),
            std::string::npos);
}

}  // namespace
}  // namespace sunfleet::flight
