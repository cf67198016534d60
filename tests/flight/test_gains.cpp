#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sunfleet/flight/gains.hpp"

namespace fs = std::filesystem;
using namespace sunfleet::flight;
using nlohmann::json;

namespace {

const fs::path kShare = SUNFLEET_SHARE_DIR;

json shipped(const std::string& name) {
  std::ifstream in(kShare / name);
  return json::parse(in);
}

/// The error message that parsing `j` produces, or "" when it parses.
std::string error_of(const json& j) {
  try {
    controller_config_from_json(j, "gains.json");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Gains, ShippedFilesLoadAndRoundTrip) {
  for (const char* name : {"gains_ntsmc.json", "gains_smc.json", "gains_pid.json", "paper_table1.json"}) {
    SCOPED_TRACE(name);
    const ControllerConfig c = load_controller_config(kShare / name);
    const ControllerConfig back = controller_config_from_json(to_json(c), "round trip");
    EXPECT_EQ(to_json(back), to_json(c));
  }
}

TEST(Gains, PaperTable1IsThePaper) {
  const ControllerConfig c = load_controller_config(kShare / "paper_table1.json");
  EXPECT_EQ(c.type, ControllerType::ntsmc);
  EXPECT_DOUBLE_EQ(c.sliding.k[3], 47.4752);  // k4, roll
  EXPECT_DOUBLE_EQ(c.sliding.lambda[3], 10.1978);  // λ7, roll
  EXPECT_DOUBLE_EQ(c.sliding.boundary_layer, 0.0);  // sign(S) as printed
}

TEST(Gains, PackAndUnpackAreInverse) {
  SlidingModeGains g;
  for (int i = 0; i < kChannels; ++i) {
    g.k[i] = 1.0 + i;
    g.lambda[i] = 0.1 * (i + 1);
  }
  const GainVector v = pack(g);
  EXPECT_DOUBLE_EQ(v[0], 1.0);
  EXPECT_DOUBLE_EQ(v[6], 0.1);
  const SlidingModeGains back = unpack(v, g);
  EXPECT_EQ(back.k, g.k);
  EXPECT_EQ(back.lambda, g.lambda);
}

TEST(Gains, NegativeLambdaIsNamed) {
  json j = shipped("gains_ntsmc.json");
  j["gains"]["lambda"]["theta"] = -0.5;
  EXPECT_NE(error_of(j).find("lambda.theta"), std::string::npos) << error_of(j);
}

TEST(Gains, AnAbsurdlyLargeGainIsNamed) {
  json j = shipped("gains_ntsmc.json");
  j["gains"]["k"]["x"] = 1e300;
  EXPECT_NE(error_of(j).find("gains.k.x\" must be in [0, 1e+06], got 1e+300"), std::string::npos) << error_of(j);
  j = shipped("gains_pid.json");
  j["gains"]["kd"]["z"] = 2e6;
  EXPECT_NE(error_of(j).find("kd.z"), std::string::npos) << error_of(j);
}

TEST(Gains, GammaOutsideOneTwoIsRejected) {
  json j = shipped("gains_ntsmc.json");
  j["gamma"] = {{"p", 7}, {"q", 3}};  // 7/3 > 2
  EXPECT_NE(error_of(j).find("(1, 2)"), std::string::npos) << error_of(j);
  j["gamma"] = {{"p", 3}, {"q", 5}};  // < 1
  EXPECT_NE(error_of(j).find("(1, 2)"), std::string::npos) << error_of(j);
}

TEST(Gains, EvenPOrQIsRejected) {
  json j = shipped("gains_ntsmc.json");
  j["gamma"] = {{"p", 4}, {"q", 3}};
  EXPECT_NE(error_of(j).find("odd"), std::string::npos) << error_of(j);
  j["gamma"] = {{"p", 7}, {"q", 4}};
  EXPECT_NE(error_of(j).find("odd"), std::string::npos) << error_of(j);
}

TEST(Gains, UnknownKeysAreNamed) {
  json j = shipped("gains_ntsmc.json");
  j["lamda"] = 1;
  EXPECT_NE(error_of(j).find("\"lamda\""), std::string::npos) << error_of(j);
  j = shipped("gains_ntsmc.json");
  j["gains"]["k"]["roll"] = 1;
  EXPECT_NE(error_of(j).find("k.roll"), std::string::npos) << error_of(j);
}

TEST(Gains, MissingChannelAndWrongTypesAreNamed) {
  json j = shipped("gains_smc.json");
  j["gains"]["c"].erase("psi");
  EXPECT_NE(error_of(j).find("gains.c.psi"), std::string::npos) << error_of(j);
  j = shipped("gains_pid.json");
  j["gains"]["kp"]["z"] = "six";
  EXPECT_NE(error_of(j).find("gains.kp.z"), std::string::npos) << error_of(j);
  j = shipped("gains_ntsmc.json");
  j["controller"] = "lqr";
  EXPECT_NE(error_of(j).find("lqr"), std::string::npos) << error_of(j);
  j = shipped("gains_ntsmc.json");
  j["attitude_reference"]["mode"] = "magic";
  EXPECT_NE(error_of(j).find("attitude_reference.mode"), std::string::npos) << error_of(j);
}

TEST(Gains, TruncatedAndMissingFilesNameTheFile) {
  const fs::path dir = fs::temp_directory_path() / "sunfleet_test_gains";
  fs::create_directories(dir);
  const fs::path truncated = dir / "truncated.json";
  {
    std::ifstream in(kShare / "gains_ntsmc.json");
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(truncated) << text.substr(0, text.size() / 2);
  }
  try {
    load_controller_config(truncated);
    FAIL() << "truncated file accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("truncated.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("JSON"), std::string::npos) << e.what();
  }
  try {
    load_controller_config(dir / "absent.json");
    FAIL() << "missing file accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("absent.json"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}
