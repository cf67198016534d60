// `sunfleet-station field generate | validate`, run as the operator runs them.

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sunfleet/program_run.hpp"

namespace fs = std::filesystem;

namespace {

sunfleet::test::ProgramRun station(const std::vector<std::string>& args, const fs::path& log) {
  return sunfleet::test::run_program("sunfleet-station", args, log);
}

}  // namespace

TEST(FieldCli, GeneratesAFieldThatValidatesAndNamesEveryProblemOfABrokenOne) {
  const fs::path dir = fs::path(SUNFLEET_ARTIFACT_DIR) / "field_cli";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto gen = station({"field", "generate", "--rows", "3", "--panels", "5", "--anomalies", "6", "--seed", "4",
                           "--out", (dir / "gen").string()},
                          dir / "generate.log");
  ASSERT_EQ(gen.code, 0) << gen.output;
  const auto ok = station({"field", "validate", (dir / "gen/field.json").string(), "--truth",
                          (dir / "gen/truth.json").string()},
                         dir / "validate_ok.log");
  EXPECT_EQ(ok.code, 0) << ok.output;
  EXPECT_NE(ok.output.find("no problems"), std::string::npos) << ok.output;

  nlohmann::json f = nlohmann::json::parse(std::ifstream(dir / "gen/field.json"));
  f["rows"][1]["origin"] = f["rows"][0]["origin"];  // two rows on top of each other
  f["rows"][2]["tilt"] = 3.0;                        // and a tilt past vertical
  std::ofstream(dir / "bad.json") << f.dump(2);
  const auto bad = station({"field", "validate", (dir / "bad.json").string()}, dir / "validate_bad.log");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("rows R01 and R02 overlap"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("rows[2].tilt"), std::string::npos) << bad.output;
}
