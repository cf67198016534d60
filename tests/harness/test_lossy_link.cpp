// A mission over a bad link: the station in one network namespace, three drones in another,
// joined by a veth pair whose every packet, each way, is lost with probability 0.2 (iptables'
// statistic match) and held 100 ms (link_delay on an NFQUEUE; this kernel has no netem); the
// second case also blacks the link out for 2 s every 20 s. The impairment is measured with ping
// before the mission flies, and the mission must still end complete with every anomaly of the
// truth reported exactly once and no drone given up. Needs root; skipped, saying so, without it.
//
// The drones' host and the station's share the machine's /dev/shm, over which Fast DDS's
// shared-memory transport would carry the data past the link; the mission flies a copy of the
// LAN profile without it, and the bytes that crossed the link are checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include <sunfleet/field/generate.hpp>
#include <sunfleet/inspection/score.hpp>
#include <sunfleet/planner/fleet.hpp>
#include <sunfleet/process/child.hpp>
#include <sunfleet/report_store/report_store.hpp>

#include "sunfleet/test_files.hpp"
#include "sunfleet/test_support.hpp"
#include "sunfleet/two_hosts.hpp"

namespace {

namespace fs = std::filesystem;
namespace sp = sunfleet::process;
using namespace std::chrono_literals;
using sunfleet::test::read_all;
using Host = sunfleet::test::TwoHosts::Host;

constexpr const char* kIptables = "/usr/sbin/iptables-nft";
constexpr const char* kPing = "/usr/bin/ping";
constexpr double kLoss = 0.2;   // each way
constexpr int kDelayMs = 100;   // each way

/// What ping -D said.
struct PingRun {
  int sent = 0;
  std::map<int, double> answered;  ///< icmp_seq of each echo answered -> when the answer came, s
  double min_ms = 0.0, avg_ms = 0.0;

  /// The two answered echoes with the longest time between their answers (a blackout).
  std::pair<int, int> longest_silence() const {
    std::pair<int, int> longest{0, 0};
    double gap = -1.0;
    for (auto it = answered.begin(); it != answered.end() && std::next(it) != answered.end(); ++it) {
      const auto next = std::next(it);
      if (next->second - it->second > gap) {
        gap = next->second - it->second;
        longest = {it->first, next->first};
      }
    }
    return longest;
  }
  double silence_s(std::pair<int, int> between) const {
    return answered.contains(between.first) && answered.contains(between.second)
               ? answered.at(between.second) - answered.at(between.first)
               : 0.0;
  }
  /// The echoes lost, as a fraction of those sent; with `besides_silence`, the echoes sent in
  /// the longest silence (a blackout) left out.
  double loss(bool besides_silence = false) const {
    const auto [from, to] = longest_silence();
    const int asked = sent - (besides_silence && to > from ? to - from - 1 : 0);
    return asked <= 0 ? 1.0 : 1.0 - static_cast<double>(answered.size()) / asked;
  }
};

PingRun parse_ping(const std::string& text) {
  PingRun p;
  std::smatch m;
  if (std::regex_search(text, m, std::regex(R"((\d+) packets transmitted)"))) p.sent = std::stoi(m[1]);
  const std::regex reply(R"(\[([\d.]+)\] .*icmp_seq=(\d+) )");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), reply); it != std::sregex_iterator(); ++it) {
    p.answered[std::stoi((*it)[2])] = std::stod((*it)[1]);
  }
  if (std::regex_search(text, m, std::regex(R"(rtt min/avg/max/mdev = ([\d.]+)/([\d.]+)/)"))) {
    p.min_ms = std::stod(m[1]);
    p.avg_ms = std::stod(m[2]);
  }
  return p;
}

using sunfleet::test::json_lines;

class LossyLink : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!hosts_.make()) GTEST_SKIP() << "needs root to make network namespaces";
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    ASSERT_TRUE(fs::exists(kIptables)) << kIptables << " is missing: scripts/deps installs iptables";
    ASSERT_TRUE(fs::exists(kPing)) << kPing << " is missing: scripts/deps installs iputils-ping";
    generated_ = sunfleet::field::generate(6, 6, 6, 5);
    sunfleet::field::write_generated(dir_ / "field", generated_);
    // The shipped QoS file whose LAN profile has no shared-memory transport.
    std::string qos = read_all(fs::path(SUNFLEET_SHARE_DIR) / "sunfleet_qos.xml");
    const auto profile = qos.find("<participant profile_name=\"sunfleet_lan\">");
    ASSERT_NE(profile, std::string::npos) << "the LAN profile is gone";
    const std::string shm = "<transport_id>sunfleet_shm</transport_id>";
    const auto at = qos.find(shm, profile);
    ASSERT_LT(at, qos.find("</participant>", profile)) << "the LAN profile's transports moved";
    qos.erase(at, shm.size());
    std::ofstream(dir_ / "sunfleet_qos.xml") << qos;
  }

  /// Every packet across B's end of the link, in and out: lost with kLoss, the rest queued to
  /// link_delay (started first, for a queue without a reader drops every packet).
  void impair(const std::vector<std::string>& blackouts = {}) {
    std::vector<std::string> args{"--queue", "0", "--delay-ms", std::to_string(kDelayMs), "--lifetime-s", "280"};
    args.insert(args.end(), blackouts.begin(), blackouts.end());
    delay_.emplace(hosts_.start(Host::b, SUNFLEET_LINK_DELAY_BIN, args, "link_delay.log"));
    ASSERT_TRUE(sunfleet::test::eventually(
        [&] { return read_all(dir_ / "link_delay.log").find("ready") != std::string::npos; }, 10s))
        << read_all(dir_ / "link_delay.log");
    delay_started_ = std::chrono::steady_clock::now();
    const std::string link = hosts_.link(Host::b);
    for (const auto& [chain, direction] : {std::pair{"INPUT", "-i"}, std::pair{"OUTPUT", "-o"}}) {
      const auto rule = [&](std::vector<std::string> tail) {
        std::vector<std::string> args{"-A", chain, direction, link};
        args.insert(args.end(), tail.begin(), tail.end());
        const auto run = hosts_.run(Host::b, kIptables, args, "iptables.log");
        ASSERT_EQ(run.code, 0) << "iptables " << chain << ": " << run.output;
      };
      rule({"-m", "statistic", "--mode", "random", "--probability", std::to_string(kLoss), "-j", "DROP"});
      rule({"-j", "NFQUEUE", "--queue-num", "0"});
    }
  }

  /// Over the mission, each way: the packets the loss rule dropped against those it let on to the
  /// delay, which must be kLoss of all.
  void expect_loss_held() const {
    for (const std::string chain : {"INPUT", "OUTPUT"}) {
      const auto run = hosts_.run(Host::b, kIptables, {"-L", chain, "-v", "-x", "-n"}, "iptables_counters.log");
      ASSERT_EQ(run.code, 0) << run.output;
      long dropped = 0, queued = 0;
      const std::regex rule(R"(\n\s*(\d+)\s+\d+\s+(DROP|NFQUEUE)\s)");
      for (auto it = std::sregex_iterator(run.output.begin(), run.output.end(), rule); it != std::sregex_iterator();
           ++it) {
        ((*it)[2] == "DROP" ? dropped : queued) += std::stol((*it)[1]);
      }
      const double loss = static_cast<double>(dropped) / static_cast<double>(std::max(1L, dropped + queued));
      std::printf("%s: %ld packets dropped, %ld delayed: %.1f %% lost\n", chain.c_str(), dropped, queued, 100.0 * loss);
      EXPECT_GT(dropped + queued, 1000) << run.output;
      EXPECT_NEAR(loss, kLoss, 0.03) << run.output;
    }
  }

  /// Stops link_delay and returns how many packets it dropped in blackouts; none may have found
  /// its line full, which would be loss the test did not ask for.
  long stop_delay() {
    delay_->terminate();
    const std::string summary = read_all(dir_ / "link_delay.log");
    std::smatch m;
    if (!std::regex_search(summary, m, std::regex(R"(passed (\d+) dropped_dark (\d+) dropped_full (\d+))"))) {
      ADD_FAILURE() << "link_delay said nothing at its end:\n" << summary;
      return -1;
    }
    std::printf("link_delay: %s packets passed, %s dropped in blackouts, %s dropped for a full line\n",
                m[1].str().c_str(), m[2].str().c_str(), m[3].str().c_str());
    EXPECT_EQ(std::stol(m[3]), 0) << "the delay line overflowed";
    return std::stol(m[2]);
  }

  /// `count` echoes from A to B, one every `interval_s`.
  PingRun ping(int count, double interval_s) const {
    const auto run = hosts_.run(Host::a, kPing,
                                {"-n", "-D", "-i", std::to_string(interval_s), "-c", std::to_string(count), "-W", "2",
                                 hosts_.address(Host::b)},
                                "ping.log", std::chrono::seconds(static_cast<int>(count * interval_s) + 30));
    std::cout << run.output.substr(run.output.rfind("---") == std::string::npos ? 0 : run.output.rfind("---"));
    return parse_ping(run.output);
  }

  /// What the mission said and did.
  struct MissionRun {
    int code = -1;
    std::string log;
    nlohmann::json result;
    double wall_s = 0.0;
    std::chrono::steady_clock::time_point started, ended;
    long crossed_bytes = 0;  ///< received by both ends of the link during the mission
  };

  /// The station in A, three drones in B flying at `speed` times real time, over the LAN profile
  /// without shared memory.
  MissionRun fly(double speed) {
    const fs::path field = dir_ / "field" / "field.json", truth = dir_ / "field" / "truth.json";
    const std::string domain = std::to_string(sunfleet::test::random_domain());
    const std::map<std::string, std::string> env{{"SUNFLEET_QOS_FILE", (dir_ / "sunfleet_qos.xml").string()}};
    const long before = hosts_.received_bytes(Host::a) + hosts_.received_bytes(Host::b);
    const auto started = std::chrono::steady_clock::now();
    std::vector<sp::Child> drones;
    const auto homes = sunfleet::planner::spread_homes(generated_.field, 3);
    for (std::size_t i = 0; i < homes.size(); ++i) {
      const std::string id = "uav" + std::to_string(i + 1);
      drones.push_back(hosts_.start(Host::b, SUNFLEET_VEHICLE_BIN,
                                    {"--id", id, "--domain", domain, "--profile", "sunfleet_lan", "--field",
                                     field.string(), "--truth", truth.string(), "--speed", std::to_string(speed),
                                     "--home", std::to_string(homes[i].x()) + "," + std::to_string(homes[i].y())},
                                    id + ".log", env));
    }
    sp::Child station = hosts_.start(Host::a, SUNFLEET_STATION_BIN,
                                     {"mission", "--field", field.string(), "--truth", truth.string(), "--drones", "3",
                                      "--out", (dir_ / "out").string(), "--json", "--timeout", "150", "--wait-fleet",
                                      "30", "--domain", domain, "--profile", "sunfleet_lan"},
                                     "station.log", env);
    MissionRun run;
    const auto status = station.wait_for(200s);
    run.started = started;
    run.ended = std::chrono::steady_clock::now();
    run.wall_s = std::chrono::duration<double>(run.ended - started).count();
    for (auto& d : drones) d.terminate();
    run.log = read_all(dir_ / "station.log");
    run.code = status && status->kind == sp::ExitStatus::Kind::exited ? status->value : -1;
    for (const auto& line : json_lines(run.log)) {
      if (line.is_object() && line.value("type", "") == "result") run.result = line;
    }
    run.crossed_bytes = hosts_.received_bytes(Host::a) + hosts_.received_bytes(Host::b) - before;
    return run;
  }

  /// The mission must have ended complete, every anomaly reported once, no drone given up.
  void expect_complete(const MissionRun& run) {
    ASSERT_EQ(run.code, 0) << run.log;
    ASSERT_TRUE(run.result.is_object()) << run.log;
    EXPECT_EQ(run.result.value("outcome", ""), "complete") << run.log;
    EXPECT_EQ(run.result.value("panels_seen", -1), run.result.value("panels", -2)) << run.log;
    const sunfleet::report_store::ReportStore store(dir_ / "out" / "station.db",
                                                    sunfleet::report_store::OpenMode::read_only);
    const auto reports = store.reports(run.result.value("mission", "mission"));
    const auto score = sunfleet::inspection::score(generated_.field, generated_.truth, reports);
    // Given up: a drone the mission said it lost or that left, even when it came back at once
    // (a progress line, once a second, would miss that).
    std::set<std::string> given_up;
    const std::regex released(R"(^(\S+) (lost|left) \()");
    for (const auto& line : json_lines(run.log)) {
      std::smatch m;
      const std::string text = line.is_object() && line.value("type", "") == "note" ? line.value("text", "") : "";
      if (std::regex_search(text, m, released)) given_up.insert(m[1]);
    }
    int retried = 0;
    const std::regex attempts(R"(after (\d+) attempt\(s\))");
    for (auto it = std::sregex_iterator(run.log.begin(), run.log.end(), attempts); it != std::sregex_iterator(); ++it) {
      retried += std::stoi((*it)[1]) > 1;
    }
    std::printf("mission over the bad link: %.1f s wall, %.1f s sim, %d panels of %d, %zu reports for %zu anomalies "
                "(%d true, %d false or repeated, %d missed), %d plan(s) sent more than once, %zu drone(s) given up, "
                "%.1f MB across the link\n",
                run.wall_s, run.result.value("sim_s", 0.0), run.result.value("panels_seen", -1),
                run.result.value("panels", -1), reports.size(), generated_.truth.anomalies.size(),
                score.overall.true_positives, score.overall.false_positives, score.overall.false_negatives, retried,
                given_up.size(), static_cast<double>(run.crossed_bytes) / 1e6);
    EXPECT_EQ(score.overall.recall(), 1.0) << "an anomaly of the truth was not reported";
    EXPECT_EQ(score.overall.precision(), 1.0) << "a false or repeated report";
    EXPECT_EQ(reports.size(), generated_.truth.anomalies.size());
    EXPECT_TRUE(given_up.empty()) << "a drone was declared lost or left:\n" << run.log;
    // The camera frames crossed the link: a few MB, where discovery and telemetry alone are tens of kB.
    EXPECT_GT(run.crossed_bytes, 2'000'000) << "the data did not cross the link";
  }

  fs::path dir_ = fs::path(SUNFLEET_ARTIFACT_DIR) /
                  ("lossy_link_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  sunfleet::test::TwoHosts hosts_{{.tag = "ll", .subnet = "10.79.0", .multicast = true, .logs = dir_}};
  sunfleet::field::GeneratedField generated_;
  std::optional<sp::Child> delay_;
  std::chrono::steady_clock::time_point delay_started_;
};

/// Each way: a loss of kLoss and a delay of kDelayMs; ping sees both ways together.
void expect_lossy_and_slow(const PingRun& p, bool besides_silence = false) {
  const double loss = p.loss(besides_silence);
  const double one_way_loss = 1.0 - std::sqrt(1.0 - loss);
  std::printf("ping: %d sent, %.1f %% lost%s (%.1f %% each way), rtt min %.1f ms, avg %.1f ms\n", p.sent,
              100.0 * loss, besides_silence ? " besides the blackout" : "", 100.0 * one_way_loss, p.min_ms, p.avg_ms);
  // 300 echoes: the binomial's standard deviation of the round trip's loss is under 3 points.
  EXPECT_NEAR(one_way_loss, kLoss, 0.07);
  EXPECT_GE(p.min_ms, 2.0 * kDelayMs);
}

TEST_F(LossyLink, AMissionCompletesWithTwentyPercentLossAndAHundredMillisecondsEachWay) {
  const long before = hosts_.received(Host::b);
  ASSERT_NO_FATAL_FAILURE(impair());
  expect_lossy_and_slow(ping(300, 0.01));
  const MissionRun run = fly(4.0);
  expect_complete(run);
  expect_loss_held();
  EXPECT_EQ(stop_delay(), 0);
  EXPECT_GT(hosts_.received(Host::b) - before, 1000);
}

TEST_F(LossyLink, AMissionCompletesWithTwoSecondBlackoutsEveryTwentySecondsToo) {
  // The first blackout 3 s in, while ping measures it; the mission flies through the next ones.
  ASSERT_NO_FATAL_FAILURE(impair({"--first-blackout-ms", "3000", "--blackout-every-ms", "20000", "--blackout-ms",
                                  "2000"}));
  const PingRun p = ping(300, 0.02);
  expect_lossy_and_slow(p, true);
  const double silence_s = p.silence_s(p.longest_silence());
  std::printf("longest silence %.2f s\n", silence_s);
  EXPECT_GT(silence_s, 1.7);
  EXPECT_LT(silence_s, 2.8);
  // Slow enough that the flight outlasts two blackouts.
  const MissionRun run = fly(1.25);
  expect_complete(run);
  expect_loss_held();
  const std::string delay_log = read_all(dir_ / "link_delay.log");
  const std::regex blackout(R"(blackout \d+ at ([\d.]+) s)");
  int during = 0;
  for (auto it = std::sregex_iterator(delay_log.begin(), delay_log.end(), blackout); it != std::sregex_iterator(); ++it) {
    const auto began = delay_started_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                            std::chrono::duration<double>(std::stod((*it)[1])));
    during += began > run.started && began + 2s < run.ended;
  }
  std::printf("%d blackouts of 2 s during the mission\n", during);
  EXPECT_GE(during, 2) << "the mission flew through fewer than two blackouts:\n" << delay_log;
  EXPECT_GT(stop_delay(), 0) << "no packet was dropped in a blackout";
}

}  // namespace
