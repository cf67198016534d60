// DDS-Security with real vehicle processes: a fleet PKI made by scripts/fleet-pki, a secure
// station in this process, and participants that try what the permissions forbid (no
// certificate, a foreign CA, a drone speaking as a station or as another drone, an expired or a
// revoked certificate); then a whole secure mission against the plain one.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>

#include <sunfleet/test_files.hpp>
#include <sunfleet/dds/participant.hpp>
#include <sunfleet/recording/reader.hpp>
#include <sunfleet/field/generate.hpp>
#include <sunfleet/process/child.hpp>
#include <sunfleet/report_store/report_store.hpp>
#include <sunfleet/test_messages.hpp>
#include <sunfleet/test_support.hpp>

#include "fleet_fixture.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
namespace sd = sunfleet::dds_io;
namespace msg = sunfleet::msg;
namespace st = sunfleet::station;
namespace rs = sunfleet::report_store;
using sunfleet::harness::CliRun;
using sunfleet::harness::FleetFixture;
using sunfleet::test::eventually;
using sunfleet::test::read_all;

/// Runs scripts/fleet-pki with `args`; its output goes to `log`.
void fleet_pki(const std::vector<std::string>& args, const fs::path& log) {
  sunfleet::process::Child pki(fs::path(SUNFLEET_SOURCE_DIR) / "scripts" / "fleet-pki",
                               {.args = args, .env = {}, .log_file = log});
  const auto status = pki.wait_for(60s);
  ASSERT_TRUE(status) << "fleet-pki did not finish in 60 s";
  ASSERT_EQ(status->kind, sunfleet::process::ExitStatus::Kind::exited) << read_all(log);
  ASSERT_EQ(status->value, 0) << read_all(log);
}

msg::MissionPlan plan_for(const std::string& vehicle, const std::string& plan_id) {
  msg::MissionPlan plan;
  plan.vehicle_id(vehicle);
  plan.plan_id(plan_id);
  msg::Waypoint w;
  w.position_m({10.0, 10.0, 5.0});
  w.speed_mps(2.0);
  plan.waypoints().push_back(w);
  return plan;
}

class Secure : public FleetFixture {
 protected:
  void SetUp() override {
    FleetFixture::SetUp();
    pki_ = dir() / "pki";
    ASSERT_NO_FATAL_FAILURE(fleet_pki({pki_.string(), "fleet", "2"}, dir() / "pki.log"));
  }

  sd::Security identity(const std::string& name) const { return {.dir = pki_, .identity = name}; }

  /// uav1 as a secure vehicle process, and the secure station seeing it.
  void start_secure_fleet() {
    start_vehicle({.id = "uav1",
                   .home = {2.0, 2.0},
                   .speed = 4.0,
                   .field = fs::path(SUNFLEET_SOURCE_DIR) / "tests" / "harness" / "data" / "field_harness.json",
                   .truth = {},
                   .extra_args = {"--secure", pki_.string()}});
    station({.domain = domain(), .security = identity("station")});
    ASSERT_TRUE(wait_online({"uav1"}, 30s));
  }

  /// The plan the station last saw uav1 fly ("" for none).
  std::string uav1_plan() {
    const auto v = station().fleet().find("uav1");
    return v ? v->telemetry.plan_id : std::string();
  }

  /// A participant writing plans for uav1 and reading telemetry, `config` on the test's domain:
  /// true when it matched any fleet endpoint or got a plan flown within `listen`.
  ::testing::AssertionResult intrudes(sd::ParticipantConfig config, std::chrono::milliseconds listen) {
    config.domain = domain();
    const sd::Participant intruder(std::move(config));
    auto plans = intruder.writer<msg::MissionPlan>();
    auto telemetry = intruder.reader<msg::Telemetry>();
    const auto end = std::chrono::steady_clock::now() + listen;
    while (std::chrono::steady_clock::now() < end) {
      plans.write(plan_for("uav1", "intruder"));
      if (plans.matched_readers() > 0 || telemetry.matched_writers() > 0 || !telemetry.take().empty()) {
        return ::testing::AssertionFailure() << "it matched the fleet's endpoints";
      }
      if (uav1_plan() == "intruder") return ::testing::AssertionFailure() << "uav1 flies its plan";
      std::this_thread::sleep_for(100ms);
    }
    return ::testing::AssertionSuccess();
  }

  fs::path pki_;
};

TEST_F(Secure, AParticipantWithoutAValidCertificateDiscoversNothingAndCannotInjectAPlan) {
  start_secure_fleet();
  EXPECT_TRUE(intrudes({.domain = 0}, 4s)) << "no certificate at all";

  // A fleet of the same names under another CA: its certificates are well formed but not ours.
  const fs::path foreign = dir() / "foreign-pki";
  ASSERT_NO_FATAL_FAILURE(fleet_pki({foreign.string(), "fleet", "1"}, dir() / "foreign-pki.log"));
  EXPECT_TRUE(intrudes({.domain = 0, .security = sd::Security{.dir = foreign, .identity = "station"}}, 4s))
      << "a certificate of a foreign CA";

  // The real station still commands uav1: the refusals above were not a broken fleet.
  ASSERT_EQ(station().dispatch("uav1", {.plan_id = "p1", .waypoints = {{.position_m = {10, 10, 5}}}}).outcome,
            st::DispatchOutcome::accepted);
  EXPECT_EQ(read_all(dir() / "uav1.log").find("intruder"), std::string::npos) << "uav1 heard the intruder";
}

TEST_F(Secure, ADroneCertificateCannotCommandNorSpeakForAnotherDrone) {
  start_secure_fleet();
  const sd::Participant uav2({.domain = domain(), .security = identity("uav2")});
  EXPECT_THROW(uav2.writer<msg::Command>(), std::runtime_error) << "a drone may not command";
  EXPECT_THROW(uav2.writer<msg::MissionPlan>(), std::runtime_error) << "a drone may not plan";
  EXPECT_THROW(uav2.reader<msg::Telemetry>(), std::runtime_error) << "a drone may not watch others";

  // In its own partition uav2 may publish, but only as itself: samples naming uav1, or a drone
  // that does not exist, are dropped by the station; its own get through.
  auto telemetry = uav2.writer<msg::Telemetry>();
  auto forged = sunfleet::test::sample_telemetry("uav1");
  forged.position_m({40.0, 20.0, 30.0});
  auto ghost = sunfleet::test::sample_telemetry("uav9");
  auto own = sunfleet::test::sample_telemetry("uav2");
  ASSERT_TRUE(eventually(
      [&] {
        telemetry.write(forged);
        telemetry.write(ghost);
        telemetry.write(own);
        return station().fleet().find("uav2").has_value();
      },
      20s))
      << "uav2's own telemetry never reached the station";
  for (int i = 0; i < 20; ++i) {
    telemetry.write(forged);
    telemetry.write(ghost);
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_FALSE(station().fleet().find("uav9")) << "a drone invented another";
  const auto uav1 = station().fleet().find("uav1");
  ASSERT_TRUE(uav1);
  EXPECT_LT(uav1->telemetry.position_m.z(), 20.0) << "uav2's forged position of uav1 was taken";

  // uav2's credentials filed under uav1's name: the partition uav1 is not in its permissions.
  const fs::path impostor = dir() / "impostor-pki";
  fs::create_directories(impostor / "identities");
  fs::copy(pki_ / "ca", impostor / "ca", fs::copy_options::recursive);
  fs::copy(pki_ / "governance.p7s", impostor / "governance.p7s");
  fs::copy(pki_ / "identities" / "uav2", impostor / "identities" / "uav1", fs::copy_options::recursive);
  const sd::Participant as_uav1({.domain = domain(), .security = sd::Security{.dir = impostor, .identity = "uav1"}});
  EXPECT_THROW(as_uav1.writer<msg::Telemetry>(), std::runtime_error);
}

TEST_F(Secure, AnExpiredOrRevokedCertificateIsRefused) {
  ASSERT_NO_FATAL_FAILURE(fleet_pki({pki_.string(), "drone", "old", "--start", "20200101000000Z", "--end",
                                     "20200102000000Z"},
                                    dir() / "pki-old.log"));
  EXPECT_THROW(sd::Participant({.domain = domain(), .security = identity("old")}), std::runtime_error);

  // uav2 keeps a copy of the PKI from before its revocation, so it still starts; the fleet,
  // which has the new CRL, refuses it in the handshake.
  const fs::path stale = dir() / "stale-pki";
  fs::copy(pki_, stale, fs::copy_options::recursive);
  ASSERT_NO_FATAL_FAILURE(fleet_pki({pki_.string(), "revoke", "uav2"}, dir() / "pki-revoke.log"));
  EXPECT_THROW(sd::Participant({.domain = domain(), .security = identity("uav2")}), std::runtime_error)
      << "its own CRL lists it";

  start_secure_fleet();
  const sd::Participant revoked({.domain = domain(), .security = sd::Security{.dir = stale, .identity = "uav2"}});
  auto telemetry = revoked.writer<msg::Telemetry>();
  const auto end = std::chrono::steady_clock::now() + 4s;
  while (std::chrono::steady_clock::now() < end) {
    telemetry.write(sunfleet::test::sample_telemetry("uav2"));
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_EQ(telemetry.matched_readers(), 0);
  EXPECT_FALSE(station().fleet().find("uav2")) << "the station took a revoked drone's telemetry";
}

TEST_F(Secure, ARecorderIdentityRecordsASecureFleetAndAPlainRecorderHearsNothing) {
  ASSERT_NO_FATAL_FAILURE(fleet_pki({pki_.string(), "recorder", "rec1"}, dir() / "pki-rec.log"));
  start_secure_fleet();
  const auto record = [&](const std::string& name, std::vector<std::string> extra) {
    const fs::path file = dir() / (name + ".sfrec");
    std::vector<std::string> args{"record", "--domain", std::to_string(domain()), "--out", file.string(),
                                  "--duration", "4", "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    sunfleet::process::Child recorder(sunfleet::process::sibling_program("sunfleet-replay"),
                                      {.args = args, .env = {}, .log_file = dir() / (name + ".log")});
    const auto status = recorder.wait_for(60s);
    EXPECT_TRUE(status && status->success()) << read_all(dir() / (name + ".log"));
    std::map<std::string, std::int64_t> per_topic;
    for (const auto& t : sunfleet::recording::Reader(file).summary().topics) per_topic[t.topic.name] = t.samples;
    return per_topic;
  };
  const auto secure = record("secure", {"--secure", pki_.string(), "--identity", "rec1"});
  EXPECT_GT(secure.at("sunfleet/telemetry"), 50) << "4 s of uav1 at 50 Hz";
  EXPECT_EQ(record("plain", {}).at("sunfleet/telemetry"), 0) << "a recorder without a certificate heard the fleet";
}

/// The reports of a mission, as (class, panel) pairs.
std::set<std::tuple<int, std::string>> findings(const fs::path& db) {
  const rs::ReportStore store(db, rs::OpenMode::read_only);
  std::set<std::tuple<int, std::string>> out;
  for (const rs::Report& r : store.reports("mission")) {
    out.emplace(static_cast<int>(r.anomaly_class), sunfleet::field::to_string(r.panel));
  }
  return out;
}

TEST_F(Secure, ASecureMissionCompletesWithTheReportsOfThePlainOne) {
  // The field of the harness's mission tests: 6 rows of 6 panels with 6 anomalies.
  const auto generated = sunfleet::field::generate(6, 6, 6, 5);
  sunfleet::field::write_generated(dir() / "field", generated);
  const auto fly = [&](const std::string& name, std::vector<std::string> extra) {
    std::vector<std::string> args{"mission", "--field", (dir() / "field" / "field.json").string(), "--truth",
                                  (dir() / "field" / "truth.json").string(), "--drones", "3", "--spawn", "--speed",
                                  "8", "--out", (dir() / name).string(), "--json", "--timeout", "90"};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_station_cli(args, 180s);
  };
  // A third drone joins the PKI; the identities already issued stay as they are.
  const std::string uav1_cert = read_all(pki_ / "identities" / "uav1" / "cert.pem");
  ASSERT_NO_FATAL_FAILURE(fleet_pki({pki_.string(), "fleet", "3"}, dir() / "pki-uav3.log"));
  EXPECT_EQ(read_all(pki_ / "identities" / "uav1" / "cert.pem"), uav1_cert);
  const CliRun plain = fly("plain", {});
  const CliRun secure = fly("secure", {"--secure", pki_.string()});
  for (const CliRun* run : {&plain, &secure}) {
    ASSERT_EQ(run->status.kind, sunfleet::process::ExitStatus::Kind::exited) << run->output;
    EXPECT_EQ(run->status.value, 0) << run->output;
  }
  const auto plain_findings = findings(dir() / "plain" / "station.db");
  EXPECT_FALSE(plain_findings.empty());
  EXPECT_EQ(findings(dir() / "secure" / "station.db"), plain_findings);
  EXPECT_NE(read_all(dir() / "secure" / "vehicles" / "uav1.log").find("sunfleet_secure"), std::string::npos)
      << "the spawned drones did not run secure";
  // The secure mission is recorded as the plain one is: telemetry, camera, plans and reports.
  const sunfleet::recording::Reader recording(dir() / "secure" / "mission.sfrec");
  std::map<std::string, std::int64_t> per_topic;
  for (const auto& t : recording.summary().topics) per_topic[t.topic.name] = t.samples;
  EXPECT_GT(per_topic["sunfleet/telemetry"], 100);
  EXPECT_GT(per_topic["sunfleet/camera"], 10);
  EXPECT_GE(per_topic["sunfleet/plan"], 2);
  EXPECT_GE(per_topic["sunfleet/anomaly"], 1);
}

}  // namespace
