// Recordings made before AnomalyReport gained delta_t_c (its last member, a hot spot's ΔT), made as
// the old recorder made them (sunfleet/old_recording.hpp): decoded, played, reprocessed and listed.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include <sunfleet/dds/participant.hpp>
#include <sunfleet/field/generate.hpp>
#include <sunfleet/inspection/inspection_node.hpp>
#include <sunfleet/msg/idl_text.hpp>
#include <sunfleet/msg/sunfleet.h>
#include <sunfleet/recording/reader.hpp>
#include <sunfleet/replay/decode.hpp>
#include <sunfleet/replay/player.hpp>
#include <sunfleet/reprocess/reprocess.hpp>
#include <sunfleet/old_recording.hpp>
#include <sunfleet/program_run.hpp>
#include <sunfleet/test_support.hpp>

namespace {

namespace fs = std::filesystem;
namespace sd = sunfleet::dds_io;
namespace msg = sunfleet::msg;
namespace rec = sunfleet::recording;
namespace replay = sunfleet::replay;
using namespace std::chrono_literals;
using sunfleet::test::eventually;
using sunfleet::test::random_domain;

constexpr const char* kTopic = "sunfleet/anomaly";
constexpr int kReports = 4;

/// `prefix` then `n`; appended rather than prefix + ...: GCC 12 -O3 warns falsely (-Wrestrict).
std::string numbered(std::string prefix, int n) {
  prefix += std::to_string(n);
  return prefix;
}

msg::AnomalyReport report(int i) {
  msg::AnomalyReport r;
  r.report_id(numbered("r", i));
  r.anomaly_class(i % 2 == 0 ? msg::ANOMALY_CLASS_HOT_SPOT : msg::ANOMALY_CLASS_CRACK);
  r.panel_id(numbered("R01-P0", i + 1));
  r.position_m({1.0 + i, 2.0, 0.5});
  r.confidence(0.9);
  r.observations(3);
  r.vehicle_id(numbered("uav", i));
  r.stamp_s(10.0 + i);
  r.delta_t_c(i % 2 == 0 ? 14.5 : 0.0);
  return r;
}

class OldRecording : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(SUNFLEET_ARTIFACT_DIR) / "old_recordings" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::vector<msg::AnomalyReport> reports;
    for (int i = 0; i < kReports; ++i) reports.push_back(report(i));
    sunfleet::test::record_reports(dir_ / "today.sfrec", reports, {.mission_id = "m1"});
  }

  /// `today` rewritten as a recorder of before delta_t_c wrote it; `cut` bytes off each report
  /// (8: the old layout exactly).
  fs::path as_old(const std::string& idl, std::size_t cut = 8, const std::string& name = "old.sfrec") {
    const fs::path file = dir_ / name;
    sunfleet::test::rewrite_as_old(dir_ / "today.sfrec", file, idl, cut);
    return file;
  }

  fs::path dir_;
};

TEST_F(OldRecording, ReportsDecodeWithTheirDeltaTNotMeasured) {
  const rec::Reader today(dir_ / "today.sfrec");
  EXPECT_FALSE(replay::reports_lack_delta_t(today));
  const rec::Reader old(as_old(sunfleet::test::idl_before_delta_t()));
  ASSERT_TRUE(replay::reports_lack_delta_t(old));
  auto cursor = old.cursor();
  int n = 0;
  while (auto s = cursor.next()) {
    const auto r = replay::decode_or_throw<msg::AnomalyReport>(old, *s);
    const msg::AnomalyReport expected = report(n++);
    EXPECT_EQ(r.report_id(), expected.report_id());
    EXPECT_EQ(r.panel_id(), expected.panel_id());
    EXPECT_EQ(r.stamp_s(), expected.stamp_s());
    EXPECT_EQ(r.delta_t_c(), 0.0);
    // In the station's terms: a hot spot whose ΔT was not measured, not one of 0 °C.
    EXPECT_FALSE(sunfleet::inspection::from_msg(r, "m1").delta_t_c.has_value());
  }
  EXPECT_EQ(n, kReports);
}

TEST_F(OldRecording, APayloadNeitherLayoutReadsIsNamedByFileTopicAndSample) {
  // A report cut short in a recording of today's layout, and one cut further than the old layout.
  for (const auto& [idl, cut, name] :
       {std::tuple{std::string(msg::idl_text), std::size_t{8}, "today-short.sfrec"},
        std::tuple{sunfleet::test::idl_before_delta_t(), std::size_t{12}, "old-short.sfrec"}}) {
    const fs::path file = as_old(idl, cut, name);
    const rec::Reader r(file);
    auto cursor = r.cursor();
    const auto s = cursor.next();
    ASSERT_TRUE(s);
    try {
      (void)replay::decode_or_throw<msg::AnomalyReport>(r, *s);
      ADD_FAILURE() << "a short payload decoded";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(file.string()), std::string::npos) << what;
      EXPECT_NE(what.find("sample " + std::to_string(s->id) + " of topic sunfleet/anomaly"), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
}

TEST_F(OldRecording, PlaysEveryReportInTodaysLayoutWithOneWarning) {
  const fs::path file = as_old(sunfleet::test::idl_before_delta_t());
  const rec::Reader old(file);
  const int domain = random_domain();
  const sd::Participant station({.domain = domain});
  auto reader = station.reader<msg::AnomalyReport>();
  replay::Player player(old, {.domain = domain, .speed = 0.0});
  const replay::PlayStats stats = player.run();
  EXPECT_EQ(stats.published, kReports);
  EXPECT_EQ(stats.skipped, 0);
  EXPECT_TRUE(stats.problems.empty()) << stats.problems.front();
  ASSERT_EQ(stats.warnings.size(), 1U);
  EXPECT_NE(stats.warnings[0].find(file.string()), std::string::npos) << stats.warnings[0];
  EXPECT_NE(stats.warnings[0].find(kTopic), std::string::npos) << stats.warnings[0];
  std::set<std::string> ids;
  ASSERT_TRUE(eventually(
      [&] {
        reader.wait(50ms);
        for (const auto& s : reader.take()) {
          EXPECT_EQ(s.data.delta_t_c(), 0.0) << s.data.report_id();
          ids.insert(s.data.report_id());
        }
        return ids.size() == kReports;
      },
      10s))
      << "received " << ids.size() << " of " << kReports << " reports";
}

TEST_F(OldRecording, ReprocessComparesWithEveryLiveReport) {
  const fs::path file = as_old(sunfleet::test::idl_before_delta_t());
  const rec::Reader old(file);
  const auto field = sunfleet::field::generate(1, 6, 0, 1).field;
  const auto result = sunfleet::reprocess::reprocess(old, field, {.store = dir_ / "station.db"});
  EXPECT_EQ(result.live.size(), static_cast<std::size_t>(kReports));
  EXPECT_TRUE(result.problems.empty()) << result.problems.front();
  ASSERT_EQ(result.warnings.size(), 1U);
  EXPECT_NE(result.warnings[0].find(file.string()), std::string::npos) << result.warnings[0];
  EXPECT_NE(result.warnings[0].find(kTopic), std::string::npos) << result.warnings[0];
}

/// `sunfleet-replay info` says which topic of the file holds reports of the old layout, and says
/// nothing of the kind for a file of today's.
TEST_F(OldRecording, InfoWarnsOfTheOldReportsAndOnlyOfThem) {
  const fs::path file = as_old(sunfleet::test::idl_before_delta_t());
  for (const auto& [recording, warned] : {std::pair{file, true}, std::pair{dir_ / "today.sfrec", false}}) {
    const auto run = sunfleet::test::run_program("sunfleet-replay", {"info", "--json", recording.string()},
                                                 dir_ / (recording.stem().string() + "_info.log"));
    ASSERT_EQ(run.code, 0) << run.output;
    const nlohmann::json info = nlohmann::json::parse(run.output.substr(run.output.rfind('{', run.output.find("\"file\""))));
    ASSERT_TRUE(info.contains("warnings")) << run.output;
    ASSERT_EQ(info["warnings"].size(), warned ? 1U : 0U) << run.output;
    if (warned) {
      const std::string w = info["warnings"][0].get<std::string>();
      EXPECT_NE(w.find(recording.string()), std::string::npos) << w;
      EXPECT_NE(w.find(kTopic), std::string::npos) << w;
    }
  }
}

}  // namespace
