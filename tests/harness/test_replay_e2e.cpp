// sunfleet-replay as a process against real DDS processes: a live 3-drone mission recorded and
// replayed at 10x into a station on another domain; reprocessed twice, byte-identical; the recorded
// gaps kept at 1x and the order at 100x; a recorder SIGKILLed mid-run; damaged and foreign files;
// the MCAP export read back by @mcap/core.
#include <sunfleet/test_files.hpp>
#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include <sunfleet/dds/cdr.hpp>
#include <sunfleet/dds/participant.hpp>
#include <sunfleet/process/child.hpp>
#include <sunfleet/recording/reader.hpp>
#include <sunfleet/recording/writer.hpp>
#include <sunfleet/replay/decode.hpp>
#include <sunfleet/station/station_node.hpp>
#include <sunfleet/test_messages.hpp>
#include <sunfleet/test_support.hpp>

#include "fleet_fixture.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
namespace rec = sunfleet::recording;
namespace msg = sunfleet::msg;
namespace dds = sunfleet::dds_io;
using sunfleet::process::Child;
using sunfleet::process::ExitStatus;

using sunfleet::test::read_all;

struct ReplayRun {
  ExitStatus status;
  std::string output;
};

class Replay : public sunfleet::harness::FleetFixture {
 protected:
  /// Runs sunfleet-replay with `args` to its end (killed after `timeout`).
  ReplayRun replay(const std::vector<std::string>& args, std::chrono::milliseconds timeout = 120s) {
    const fs::path log = dir() / ("replay-" + std::to_string(++runs_) + ".log");
    Child child(sunfleet::process::sibling_program("sunfleet-replay"), {.args = args, .env = {}, .log_file = log});
    const auto status = child.wait_for(timeout);
    ReplayRun r{status ? *status : child.terminate(), read_all(log)};
    if (!status) ADD_FAILURE() << "sunfleet-replay " << args.front() << " did not end in time:\n" << r.output;
    return r;
  }

  Child start_replay(const std::vector<std::string>& args, const std::string& log_name) {
    return Child(sunfleet::process::sibling_program("sunfleet-replay"),
                 {.args = args, .env = {}, .log_file = dir() / log_name});
  }

  /// Waits until `file` holds at least `n` samples of `topic` (the recorder commits in batches).
  bool wait_recorded(const fs::path& file, int n, std::chrono::milliseconds timeout) {
    return sunfleet::test::eventually(
        [&] {
          if (!fs::exists(file)) return false;
          try {
            const rec::Reader r(file);
            for (const auto& t : r.summary().topics)
              if (t.topic.name == "sunfleet/telemetry" && t.samples >= n) return true;
          } catch (const std::exception&) {
          }
          return false;
        },
        timeout);
  }

 private:
  int runs_ = 0;
};

rec::Nanoseconds ms(int n) { return static_cast<rec::Nanoseconds>(n) * 1'000'000; }

/// A recording written directly: telemetry of two vehicles with uneven gaps, and commands in
/// between, every payload a real CDR sample whose stamp_s is its index in the file.
fs::path synthetic(const fs::path& file, int samples, std::uint32_t seed = 3) {
  rec::Writer w(file, {.mission_id = "synthetic"});
  const int telemetry = w.topic("sunfleet/telemetry", dds::type_name<msg::Telemetry>(), "vehicle_id");
  const int command = w.topic("sunfleet/command", dds::type_name<msg::Command>(), "vehicle_id");
  std::mt19937 gaps(seed);
  rec::Nanoseconds t = rec::now_ns() - ms(60'000);
  for (int i = 0; i < samples; ++i) {
    t += ms(5) + static_cast<rec::Nanoseconds>(gaps() % 30) * 1'000'000;
    rec::Sample s;
    s.receive_ns = t;
    s.source_ns = t;
    s.sequence = i + 1;
    if (i % 10 == 9) {
      msg::Command c;
      c.vehicle_id("uav1");
      c.command_seq(static_cast<std::uint64_t>(i));
      c.stamp_s(i);
      s.topic = command;
      s.key = "uav1";
      s.writer.fill(2);
      s.payload = dds::to_cdr(c);
    } else {
      const std::string id = i % 2 == 0 ? "uav1" : "uav2";
      msg::Telemetry m = sunfleet::test::sample_telemetry(id);
      m.stamp_s(i);
      s.topic = telemetry;
      s.key = id;
      s.instance.fill(id == "uav1" ? 11 : 12);
      s.writer.fill(id == "uav1" ? 21 : 22);
      s.payload = dds::to_cdr(m);
    }
    w.write(std::move(s));
  }
  w.close();
  return file;
}

/// Samples arriving on a domain, in arrival order, by their stamp_s (the synthetic index).
class Listener {
 public:
  explicit Listener(int domain) : participant_({.domain = domain}) {
    telemetry_.emplace(participant_.reader<msg::Telemetry>(
        {.on_sample = [this](const msg::Telemetry& t, const dds::SampleInfo&) { saw(t.stamp_s()); }}));
    command_.emplace(participant_.reader<msg::Command>(
        {.on_sample = [this](const msg::Command& c, const dds::SampleInfo&) { saw(c.stamp_s()); }}));
  }
  std::vector<std::pair<int, std::chrono::steady_clock::time_point>> arrivals() const {
    const std::lock_guard lock(mutex_);
    return arrivals_;
  }

 private:
  void saw(double stamp) {
    const std::lock_guard lock(mutex_);
    arrivals_.emplace_back(static_cast<int>(stamp), std::chrono::steady_clock::now());
  }
  dds::Participant participant_;
  std::optional<dds::Reader<msg::Telemetry>> telemetry_;
  std::optional<dds::Reader<msg::Command>> command_;
  mutable std::mutex mutex_;
  std::vector<std::pair<int, std::chrono::steady_clock::time_point>> arrivals_;
};

TEST_F(Replay, ALiveMissionIsRecordedReplayedAt10xAndReprocessedTheSame) {
  const fs::path file = dir() / "mission.sfrec";
  const std::string d = std::to_string(domain());
  // The live station's view, to compare the replay's with.
  sunfleet::station::StationNode& live = station();
  Child recorder = start_replay({"record", "--domain", d, "--out", file.string(), "--mission", "m1", "--field",
                                 (fs::path(SUNFLEET_SHARE_DIR) / "default_field.json").string(), "--json"},
                                "record.log");
  ASSERT_TRUE(sunfleet::test::eventually([&] { return fs::exists(file); }, 10s));
  const auto mission_log = dir() / "mission.log";
  Child mission(sunfleet::process::sibling_program("sunfleet-station"),
                {.args = {"mission", "--drones", "3", "--spawn", "--speed", "8", "--domain", d, "--mission-id", "m1",
                          "--out", (dir() / "live").string(), "--json", "--timeout", "240"},
                 .env = {},
                 .log_file = mission_log});
  const auto ended = mission.wait_for(250s);
  ASSERT_TRUE(ended) << read_all(mission_log);
  EXPECT_TRUE(ended->success()) << read_all(mission_log);
  std::this_thread::sleep_for(1s);
  ::kill(recorder.pid(), SIGINT);
  const auto recorded = recorder.wait_for(30s);
  ASSERT_TRUE(recorded && recorded->success()) << read_all(dir() / "record.log");
  const auto live_fleet = live.fleet().snapshot();

  // The recorder's closing statistics: nothing lost on the way, nothing dropped.
  nlohmann::json stats;
  std::istringstream lines(read_all(dir() / "record.log"));
  for (std::string line; std::getline(lines, line);)
    if (line.starts_with('{')) stats = nlohmann::json::parse(line);
  ASSERT_TRUE(stats.is_object()) << read_all(dir() / "record.log");
  EXPECT_EQ(stats["lost"], 0);
  EXPECT_EQ(stats["dropped"], 0);
  EXPECT_EQ(stats["written"], stats["samples"]);

  const rec::Reader reader(file);
  const rec::Summary summary = reader.summary();
  EXPECT_TRUE(summary.closed_cleanly);
  EXPECT_EQ(summary.vehicles, (std::vector<std::string>{"uav1", "uav2", "uav3"}));
  EXPECT_EQ(reader.metadata().mission_id, "m1");
  EXPECT_FALSE(reader.metadata().field_json.empty());
  EXPECT_FALSE(reader.metadata().idl.empty());
  std::map<std::string, std::int64_t> per_topic;
  for (const auto& t : summary.topics) per_topic[t.topic.name] = t.samples;
  EXPECT_GT(per_topic["sunfleet/telemetry"], 3 * 50 * 5);
  EXPECT_GT(per_topic["sunfleet/camera"], 10);
  // One plan for each drone with lines: the default field's sweep has two, so the third drone
  // gets none.
  EXPECT_GE(per_topic["sunfleet/plan"], 2);
  EXPECT_GE(per_topic["sunfleet/anomaly"], 1);

  // What the recording holds per vehicle: telemetry count and the last sample.
  std::map<std::string, std::int64_t> recorded_samples;
  std::map<std::string, msg::Telemetry> recorded_last;
  for (auto c = reader.cursor({.topics = {"sunfleet/telemetry"}}); auto s = c.next();) {
    if (s->kind != rec::SampleKind::data) continue;
    ++recorded_samples[s->key];
    recorded_last[s->key] = sunfleet::replay::decode_or_throw<msg::Telemetry>(reader, *s);
  }
  for (const auto& v : live_fleet) {
    ASSERT_TRUE(recorded_last.contains(v.telemetry.vehicle_id));
    EXPECT_EQ(v.telemetry.position_m, Eigen::Vector3d(recorded_last[v.telemetry.vehicle_id].position_m().data())) << v.telemetry.vehicle_id;
    EXPECT_EQ(v.telemetry.battery_percent, recorded_last[v.telemetry.vehicle_id].battery_percent()) << v.telemetry.vehicle_id;
  }

  // Replayed at 10x onto another domain into a station.
  const int other = sunfleet::test::random_domain();
  sunfleet::station::StationNode replayed({.domain = other});
  const ReplayRun play = replay({"play", file.string(), "--domain", std::to_string(other), "--speed", "10", "--quiet"});
  EXPECT_TRUE(play.status.success()) << play.output;
  const auto fleet = replayed.fleet().snapshot();
  ASSERT_EQ(fleet.size(), 3U) << play.output;
  for (const auto& v : fleet) {
    SCOPED_TRACE(v.telemetry.vehicle_id);
    EXPECT_EQ(static_cast<std::int64_t>(v.samples), recorded_samples[v.telemetry.vehicle_id]);
    EXPECT_EQ(v.telemetry.position_m, Eigen::Vector3d(recorded_last[v.telemetry.vehicle_id].position_m().data()));
    EXPECT_EQ(v.telemetry.battery_percent, recorded_last[v.telemetry.vehicle_id].battery_percent());
  }

  // Reprocessed twice: byte-identical reports, and the live ones found again.
  const ReplayRun first = replay({"reprocess", file.string(), "--out", (dir() / "re1").string(), "--json"});
  const ReplayRun second = replay({"reprocess", file.string(), "--out", (dir() / "re2").string(), "--json"});
  ASSERT_TRUE(first.status.success()) << first.output;
  ASSERT_TRUE(second.status.success()) << second.output;
  for (const char* name : {"reports.csv", "reports.geojson", "coverage.csv", "diff.csv"}) {
    EXPECT_EQ(read_all(dir() / "re1" / name), read_all(dir() / "re2" / name)) << name;
  }
  // The same frames cover the same panels as they did live.
  EXPECT_EQ(read_all(dir() / "re1" / "coverage.csv"), read_all(dir() / "live" / "coverage.csv"));
  const std::string diff = read_all(dir() / "re1" / "diff.csv");
  EXPECT_EQ(diff.find("\r\nlost,"), std::string::npos) << diff;
  std::cout << "reprocess: " << first.output.substr(first.output.find('{')) << '\n';
}

TEST_F(Replay, PlayKeepsTheRecordedGapsAt1xAndTheOrderAt100x) {
  const fs::path file = synthetic(dir() / "timing.sfrec", 200);
  std::vector<rec::Nanoseconds> recorded;
  {
    const rec::Reader r(file);
    for (auto c = r.cursor({.payload = false}); auto s = c.next();) recorded.push_back(s->receive_ns);
  }
  {
    const int d = sunfleet::test::random_domain();
    Listener listener(d);
    const ReplayRun run = replay({"play", file.string(), "--domain", std::to_string(d), "--quiet"});
    ASSERT_TRUE(run.status.success()) << run.output;
    const auto arrivals = listener.arrivals();
    ASSERT_GT(arrivals.size(), recorded.size() * 9 / 10) << run.output;
    std::vector<double> errors_ms;
    for (std::size_t i = 1; i < arrivals.size(); ++i) {
      const auto [a, ta] = arrivals[i - 1];
      const auto [b, tb] = arrivals[i];
      ASSERT_LT(a, b) << "out of order at 1x";
      const double played = std::chrono::duration<double, std::milli>(tb - ta).count();
      const double original = static_cast<double>(recorded[static_cast<std::size_t>(b)] -
                                                  recorded[static_cast<std::size_t>(a)]) * 1e-6;
      errors_ms.push_back(std::abs(played - original));
    }
    std::sort(errors_ms.begin(), errors_ms.end());
    const double median = errors_ms[errors_ms.size() / 2];
    std::cout << "1x: median gap error " << median << " ms, p90 " << errors_ms[errors_ms.size() * 9 / 10]
              << " ms over " << errors_ms.size() << " gaps\n";
    EXPECT_LT(median, 1.0);
  }
  {
    const int d = sunfleet::test::random_domain();
    Listener listener(d);
    const ReplayRun run = replay({"play", file.string(), "--domain", std::to_string(d), "--speed", "100", "--quiet"});
    ASSERT_TRUE(run.status.success()) << run.output;
    const auto arrivals = listener.arrivals();
    ASSERT_GT(arrivals.size(), recorded.size() / 2) << run.output;
    for (std::size_t i = 1; i < arrivals.size(); ++i) {
      EXPECT_LT(arrivals[i - 1].first, arrivals[i].first) << "out of order at 100x, arrival " << i;
    }
  }
}

TEST_F(Replay, ARecorderKilledMidRunLeavesAFileMissingAtMostTheLastSecond) {
  start_vehicle({.id = "uav1"});
  start_vehicle({.id = "uav2", .home = {5, 0}});
  const fs::path file = dir() / "killed.sfrec";
  Child recorder = start_replay({"record", "--domain", std::to_string(domain()), "--out", file.string()}, "kill.log");
  ASSERT_TRUE(wait_recorded(file, 200, 30s)) << read_all(dir() / "kill.log");
  std::this_thread::sleep_for(1s);
  const rec::Nanoseconds killed_at = rec::now_ns();
  ::kill(recorder.pid(), SIGKILL);
  ASSERT_TRUE(recorder.wait_for(10s));
  killed_a_process();

  const rec::Reader r(file);
  EXPECT_FALSE(r.summary().closed_cleanly);
  EXPECT_GE(r.last_ns(), killed_at - 1'000'000'000) << "more than the last second is missing";
  const ReplayRun info = replay({"info", file.string()});
  EXPECT_TRUE(info.status.success()) << info.output;
  EXPECT_NE(info.output.find("NOT cleanly"), std::string::npos) << info.output;
  const ReplayRun play = replay({"play", file.string(), "--domain", std::to_string(sunfleet::test::random_domain()),
                           "--speed", "max", "--quiet"});
  EXPECT_TRUE(play.status.success()) << play.output;
}

TEST_F(Replay, DamagedAndForeignFilesAreNamedAndWhatIsReadableIsPlayed) {
  const std::string other = std::to_string(sunfleet::test::random_domain());
  const auto published = [](const std::string& output) {
    const auto at = output.find("published ");
    return at == std::string::npos ? -1 : std::stoi(output.substr(at + 10));
  };
  // A sample that does not deserialize, and a topic of a type this build does not know.
  const fs::path odd = dir() / "odd.sfrec";
  {
    rec::Writer w(odd, {});
    const int t = w.topic("sunfleet/telemetry", dds::type_name<msg::Telemetry>(), "vehicle_id");
    const int u = w.topic("sunfleet/weather", "sunfleet::msg::Weather", "vehicle_id");
    for (int i = 0; i < 20; ++i) {
      rec::Sample s;
      s.topic = t;
      s.key = "uav1";
      s.instance.fill(1);
      s.payload = dds::to_cdr(sunfleet::test::sample_telemetry("uav1"));
      if (i == 7) s.payload.resize(20);
      w.write(s);
      s.topic = u;
      w.write(s);
    }
    w.close();
  }
  const ReplayRun odd_play = replay({"play", odd.string(), "--domain", other, "--speed", "max", "--quiet"});
  EXPECT_EQ(odd_play.status, (ExitStatus{ExitStatus::Kind::exited, 2})) << odd_play.output;
  EXPECT_EQ(published(odd_play.output), 19) << odd_play.output;
  EXPECT_NE(odd_play.output.find(odd.string() + ": sample 15 of topic 'sunfleet/telemetry' does not deserialize"),
            std::string::npos)
      << odd_play.output;
  EXPECT_NE(odd_play.output.find("'sunfleet::msg::Weather', which this sunfleet does not know"), std::string::npos)
      << odd_play.output;

  // Truncated: info and play name the file, and play still publishes what it can read.
  const fs::path big = synthetic(dir() / "big.sfrec", 20'000);
  const fs::path cut = dir() / "cut.sfrec";
  fs::copy_file(big, cut);
  fs::resize_file(cut, fs::file_size(big) / 2);
  const ReplayRun cut_info = replay({"info", cut.string()});
  EXPECT_EQ(cut_info.status.value, 2) << cut_info.output;
  EXPECT_NE(cut_info.output.find(cut.string()), std::string::npos) << cut_info.output;
  const ReplayRun cut_play = replay({"play", cut.string(), "--domain", other, "--speed", "max", "--quiet"});
  EXPECT_EQ(cut_play.status.value, 2) << cut_play.output;
  EXPECT_GT(published(cut_play.output), 1000) << cut_play.output;

  // A newer schema is refused with a message saying so.
  const fs::path newer = dir() / "newer.sfrec";
  fs::copy_file(synthetic(dir() / "small.sfrec", 10), newer);
  {
    sunfleet::process::Child sql("/usr/bin/sqlite3",
                                 {.args = {newer.string(), "INSERT INTO schema_version VALUES (7, 'future', 0)"}});
    ASSERT_TRUE(sql.wait_for(10s));
  }
  const ReplayRun newer_info = replay({"info", newer.string()});
  EXPECT_EQ(newer_info.status.value, 2) << newer_info.output;
  EXPECT_NE(newer_info.output.find(newer.string() + ": schema version 7 is newer"), std::string::npos)
      << newer_info.output;
}

TEST_F(Replay, McapExportReadsBackWithMcapCore) {
  const fs::path node = "/usr/bin/node";
  const fs::path modules = fs::path(SUNFLEET_NPM_DIR) / "node_modules" / "@mcap" / "core";
  if (!fs::exists(node)) GTEST_SKIP() << "node is not installed (scripts/deps installs nodejs): no MCAP read-back";
  ASSERT_TRUE(fs::exists(modules)) << "@mcap/core is missing from " << SUNFLEET_NPM_DIR
                                   << " (see npm.log there: the build's npm install failed)";
  const fs::path file = synthetic(dir() / "export.sfrec", 500);
  const fs::path out = dir() / "export.mcap";
  const ReplayRun run = replay({"export", file.string(), "--mcap", out.string()});
  ASSERT_TRUE(run.status.success()) << run.output;
  const fs::path log = dir() / "mcap_read.log";
  Child check(node, {.args = {SUNFLEET_MCAP_SCRIPT, out.string()},
                     .env = {{"NODE_PATH", (fs::path(SUNFLEET_NPM_DIR) / "node_modules").string()}},
                     .log_file = log});
  const auto status = check.wait_for(60s);
  ASSERT_TRUE(status && status->success()) << read_all(log);
  const auto read = nlohmann::json::parse(read_all(log));

  const rec::Reader r(file);
  std::map<std::string, std::int64_t> counts;
  std::vector<std::int64_t> times;
  for (auto c = r.cursor(); auto s = c.next();) {
    ++counts[r.topic(s->topic)->name];
    times.push_back(s->receive_ns);
  }
  EXPECT_EQ(read["profile"], "");
  EXPECT_EQ(read["messages"], times.size());
  for (const auto& [topic, n] : counts) EXPECT_EQ(read["counts"][topic], n) << topic;
  EXPECT_EQ(read["schema_encoding"], "omgidl");
  EXPECT_EQ(read["message_encoding"], "cdr");
  EXPECT_EQ(read["chunks"], 1);
  ASSERT_EQ(read["log_times"].size(), times.size());
  for (std::size_t i = 0; i < times.size(); ++i) {
    EXPECT_EQ(read["log_times"][i].get<std::string>(), std::to_string(times[i])) << i;
  }
  EXPECT_EQ(read["metadata"]["mission_id"], "synthetic");
}

}  // namespace
