// `sunfleet-replay reprocess` marks the panels the recorded mission could not reach, as the live
// summary did: from the list a mission's recording keeps (metadata "unreachable"), since a
// recording has no plan. Recordings made here with the recording Writer, the metadata written by
// the same function the mission session uses; the program run as an operator runs it.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include <sunfleet/field/generate.hpp>
#include <sunfleet/field/io.hpp>
#include <sunfleet/program_run.hpp>
#include <sunfleet/recording/writer.hpp>
#include <sunfleet/report_store/export.hpp>
#include <sunfleet/test_files.hpp>

namespace {

namespace fs = std::filesystem;
namespace sf = sunfleet::field;
namespace rs = sunfleet::report_store;

class ReprocessUnreachable : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(SUNFLEET_ARTIFACT_DIR) / "reprocess_unreachable" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // Row 1 of 4 panels, a zone over panels 3 and 4.
    field_ = sf::generate(1, 4, 0, 1).field;
    const sf::Panel p3 = sf::panel(field_, {1, 3});
    const sf::Panel p4 = sf::panel(field_, {1, 4});
    Eigen::AlignedBox2d box;
    for (const auto& c : p3.footprint()) box.extend(c);
    for (const auto& c : p4.footprint()) box.extend(c);
    field_.no_fly_zones.push_back({box.min(), {box.max().x(), box.min().y()}, box.max(), {box.min().x(), box.max().y()}});
  }

  fs::path record(const std::optional<std::vector<rs::UnreachablePanel>>& unreachable) {
    sunfleet::recording::Metadata m;
    m.mission_id = "m1";
    m.field_name = "field.json";
    m.field_json = sf::to_json(field_).dump();
    if (unreachable) m.extra[std::string(rs::kUnreachableKey)] = rs::unreachable_to_json(*unreachable).dump();
    const fs::path file = dir_ / "mission.sfrec";
    sunfleet::recording::Writer(file, m).close();
    return file;
  }

  sunfleet::test::ProgramRun reprocess(const fs::path& file, const std::string& out) {
    return sunfleet::test::run_program("sunfleet-replay", {"reprocess", file.string(), "--out", (dir_ / out).string()},
                                       dir_ / (out + ".log"));
  }

  fs::path dir_;
  sf::Field field_;
};

TEST_F(ReprocessUnreachable, TheSummaryAndCoverageMarkTheRecordedUnreachablePanels) {
  const auto run = reprocess(record(std::vector<rs::UnreachablePanel>{{.panel = {1, 3}, .reason = "under no-fly zone 0"},
                                                                      {.panel = {1, 4}, .reason = "under no-fly zone 0"}}),
                             "out");
  ASSERT_EQ(run.code, 0) << run.output;
  EXPECT_NE(run.output.find("coverage 0 of 4 panels, 2 unreachable"), std::string::npos) << run.output;
  const std::string html = sunfleet::test::read_all(dir_ / "out" / "summary.html");
  EXPECT_NE(html.find("R01-P03: unreachable, under no-fly zone 0</title>"), std::string::npos);
  EXPECT_NE(html.find("R01-P04: unreachable, under no-fly zone 0</title>"), std::string::npos);
  EXPECT_NE(html.find("2 unreachable: under no-fly zone 0"), std::string::npos);
  const std::string csv = sunfleet::test::read_all(dir_ / "out" / "coverage.csv");
  EXPECT_NE(csv.find("R01-P02,0,,,0,\r\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("R01-P03,0,,,0,under no-fly zone 0\r\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("R01-P04,0,,,0,under no-fly zone 0\r\n"), std::string::npos) << csv;
}

TEST_F(ReprocessUnreachable, ARecordingWithoutTheListSaysTheSummaryCannotMarkThem) {
  const auto run = reprocess(record(std::nullopt), "out");
  ASSERT_EQ(run.code, 0) << run.output;
  EXPECT_NE(run.output.find("recorded without its plan's unreachable panels"), std::string::npos) << run.output;
  EXPECT_EQ(sunfleet::test::read_all(dir_ / "out" / "coverage.csv").find("no-fly"), std::string::npos);
}

TEST_F(ReprocessUnreachable, AListThatIsNotOneIsBadInputNamingFileAndKey) {
  const fs::path file = record(std::nullopt);
  {
    // The metadata is a table of the file; a damaged value is written over it here.
    sunfleet::recording::Metadata m;
    m.field_json = sf::to_json(field_).dump();
    m.extra[std::string(rs::kUnreachableKey)] = R"([{"panel": "R01-P03"}])";
    fs::remove(file);
    sunfleet::recording::Writer(file, m).close();
  }
  const auto run = reprocess(file, "bad");
  EXPECT_EQ(run.code, 2) << run.output;
  EXPECT_NE(run.output.find(file.string() + ": metadata 'unreachable': entry 0 must be"), std::string::npos)
      << run.output;
}

}  // namespace
