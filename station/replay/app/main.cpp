// sunfleet-replay: records a fleet's DDS traffic into one file, describes it, plays it back onto a
// domain, re-runs today's inspection over its camera frames and exports it as MCAP.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <sunfleet/dds/participant.hpp>
#include <sunfleet/process/stop_signal.hpp>
#include <sunfleet/recording/reader.hpp>
#include <sunfleet/replay/decode.hpp>
#include <sunfleet/replay/player.hpp>
#include <sunfleet/replay/recorder.hpp>

#include <sunfleet/cli/cli.hpp>

#include "cli.hpp"
#include "export_command.hpp"
#include "keyboard.hpp"
#include "open_recording.hpp"
#include "reprocess_command.hpp"

namespace {

using namespace std::chrono_literals;
using sunfleet::recording::Nanoseconds;
namespace exit_code = sunfleet::station_app::exit_code;
namespace replay = sunfleet::replay;
namespace recording = sunfleet::recording;

/// What the exit codes mean for this program in particular.
constexpr const char* exit_notes =
    "\nFor a damaged recording, 2 comes after playing or reading all that could be read (what was skipped\n"
    "is named on stderr). For record, SIGINT / SIGTERM is the normal way to stop: 0.\n";

double seconds(Nanoseconds ns) { return static_cast<double>(ns) * 1e-9; }

std::string utc(Nanoseconds ns) {
  const auto t = static_cast<std::time_t>(ns / 1'000'000'000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S", &tm);
  return fmt::format("{}.{:03d} UTC", text, static_cast<int>((ns / 1'000'000) % 1000));
}

// --- record -----------------------------------------------------------------------------------

struct RecordOptions {
  int domain = 0;
  std::string out{};
  std::vector<std::string> topics{};
  std::optional<double> duration_s{};
  std::string mission{};
  std::string field{};
  std::vector<std::string> fleet{};
  std::string secure{};
  std::string identity = "recorder";
  std::string profile{};
  bool json = false;
};

void print_stats(const replay::RecorderStats& s, bool json) {
  if (json) {
    nlohmann::json topics = nlohmann::json::array();
    for (const auto& t : s.topics) {
      topics.push_back({{"topic", t.topic},
                        {"samples", t.samples},
                        {"bytes", t.bytes},
                        {"lost", t.lost},
                        {"dds_lost", t.dds_lost},
                        {"undecodable", t.undecodable}});
    }
    std::cout << nlohmann::json{{"file", s.file.string()},   {"seconds", s.seconds}, {"samples", s.samples},
                                {"written", s.written},       {"lost", s.lost},       {"dropped", s.dropped},
                                {"topics", topics}}
                     .dump()
              << '\n';
    return;
  }
  std::cout << fmt::format("recorded {} samples in {:.1f} s into {}\n", s.samples, s.seconds, s.file.string());
  std::cout << fmt::format("  {:<22} {:>10} {:>12} {:>6} {:>9} {:>11}\n", "topic", "samples", "bytes", "lost",
                           "dds lost", "undecodable");
  for (const auto& t : s.topics) {
    std::cout << fmt::format("  {:<22} {:>10} {:>12} {:>6} {:>9} {:>11}\n", t.topic, t.samples, t.bytes, t.lost,
                             t.dds_lost, t.undecodable);
  }
  std::cout << fmt::format("  written {}, lost on the way {}, dropped by the recorder {}\n", s.written, s.lost,
                           s.dropped);
}

int record(const RecordOptions& o) {
  sunfleet::process::catch_stop_signals();
  replay::Recorder recorder({.domain = o.domain,
                             .profile = o.profile,
                             .file = o.out,
                             .topics = o.topics,
                             .metadata = {.mission_id = o.mission, .fleet = o.fleet},
                             .field_file = o.field,
                             .security = sunfleet::dds_io::security_from(o.secure, o.identity)});
  const auto start = std::chrono::steady_clock::now();
  while (!sunfleet::process::stop_requested()) {
    if (o.duration_s && std::chrono::steady_clock::now() - start >= std::chrono::duration<double>(*o.duration_s)) {
      break;
    }
    std::this_thread::sleep_for(50ms);
  }
  const replay::RecorderStats stats = recorder.stop();
  print_stats(stats, o.json);
  return exit_code::ok;
}

// --- info -------------------------------------------------------------------------------------

/// Samples a second over the whole recording: a topic of a few samples close together (two plans
/// dispatched at once) would show an absurd rate over its own span.
double mean_rate_hz(std::int64_t samples, double duration_s) {
  return duration_s > 0 ? static_cast<double>(samples) / duration_s : 0.0;
}

int info(const std::string& file, bool json) {
  const recording::Reader reader = sunfleet::replay_app::open_recording(file);
  const recording::Summary s = reader.summary();
  const recording::Metadata& m = reader.metadata();
  const double duration = seconds(s.last_ns - s.first_ns);
  const auto problems = reader.problems();
  std::vector<std::string> warnings;
  for (const replay::ReportsLackingDeltaT& old : replay::report_topics_lacking_delta_t(reader)) warnings.push_back(old.warning);
  if (json) {
    nlohmann::json topics = nlohmann::json::array();
    for (const auto& t : s.topics) {
      topics.push_back({{"name", t.topic.name},
                        {"type", t.topic.type},
                        {"samples", t.samples},
                        {"bytes", t.bytes},
                        {"rate_hz", mean_rate_hz(t.samples, duration)},
                        {"keys", t.keys}});
    }
    std::cout << nlohmann::json{{"file", file},
                                {"schema_version", s.schema_version},
                                {"closed_cleanly", s.closed_cleanly},
                                {"samples", s.samples},
                                {"duration_s", duration},
                                {"start_ns", s.first_ns},
                                {"end_ns", s.last_ns},
                                {"file_bytes", s.file_bytes},
                                {"mission_id", m.mission_id},
                                {"field", m.field_name},
                                {"fleet", m.fleet},
                                {"vehicles", s.vehicles},
                                {"software_version", m.software_version},
                                {"domain", m.domain},
                                {"topics", topics},
                                {"problems", problems},
                                {"warnings", warnings}}
                     .dump()
              << '\n';
  } else {
    std::cout << fmt::format("file      {} ({:.1f} MB, schema {})\n", file, static_cast<double>(s.file_bytes) / 1e6,
                             s.schema_version);
    std::cout << fmt::format("closed    {}\n", s.closed_cleanly
                                                   ? "cleanly at " + utc(*m.end_ns)
                                                   : std::string("NOT cleanly (the recorder was killed or crashed)"));
    if (s.samples > 0) {
      std::cout << fmt::format("time      {} to {} ({:.3f} s)\n", utc(s.first_ns), utc(s.last_ns), duration);
    }
    std::cout << fmt::format("mission   {}\n", m.mission_id.empty() ? "-" : m.mission_id);
    std::cout << fmt::format("field     {}\n", m.field_name.empty() ? "-" : m.field_name);
    std::cout << fmt::format("vehicles  {}\n", fmt::join(s.vehicles, ", "));
    std::cout << fmt::format("recorded  by sunfleet {} on domain {}\n", m.software_version, m.domain);
    std::cout << fmt::format("samples   {}\n", s.samples);
    std::cout << fmt::format("  {:<22} {:<30} {:>9} {:>12} {:>9} {:>6}\n", "topic", "type", "samples", "bytes",
                             "rate Hz", "keys");
    for (const auto& t : s.topics) {
      std::cout << fmt::format("  {:<22} {:<30} {:>9} {:>12} {:>9.1f} {:>6}\n", t.topic.name, t.topic.type,
                               t.samples, t.bytes, mean_rate_hz(t.samples, duration),
                               t.keys.size());
    }
    for (const auto& p : problems) std::cout << "problem   " << p << '\n';
    for (const auto& w : warnings) std::cout << "warning   " << w << '\n';
  }
  return problems.empty() ? exit_code::ok : exit_code::usage;
}

// --- play -------------------------------------------------------------------------------------

struct PlayArgs {
  std::string file{};
  int domain = 0;
  std::string speed = "1";
  std::optional<double> from_s{};
  std::optional<double> to_s{};
  std::vector<std::string> topics{};
  std::vector<std::string> vehicles{};
  bool loop = false;
  bool paused = false;
  bool quiet = false;
  std::string profile{};
};

double parse_speed(const std::string& text) {
  if (text == "max") return 0.0;
  std::size_t used = 0;
  double speed = 0.0;
  try {
    speed = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(speed >= 0.1 && speed <= 100.0)) {
    throw std::invalid_argument("--speed " + text + ": give a factor from 0.1 to 100, or max");
  }
  return speed;
}

std::chrono::nanoseconds to_ns(double s) {
  return std::chrono::nanoseconds(static_cast<std::int64_t>(std::llround(s * 1e9)));
}

int play(const PlayArgs& a) {
  sunfleet::process::catch_stop_signals();
  const recording::Reader reader = sunfleet::replay_app::open_recording(a.file);
  const bool terminal = ::isatty(STDIN_FILENO) != 0 && ::isatty(STDERR_FILENO) != 0;
  replay::PlayOptions options{.domain = a.domain,
                              .profile = a.profile,
                              .speed = parse_speed(a.speed),
                              .from = a.from_s ? std::optional(to_ns(*a.from_s)) : std::nullopt,
                              .to = a.to_s ? std::optional(to_ns(*a.to_s)) : std::nullopt,
                              .topics = a.topics,
                              .vehicles = a.vehicles,
                              .loop = a.loop,
                              .paused = a.paused};
  const Nanoseconds origin = reader.first_ns();
  options.on_progress = [&, last = std::chrono::steady_clock::time_point{}](const replay::PlayProgress& p) mutable {
    const auto now = std::chrono::steady_clock::now();
    if (a.quiet || (!terminal && now - last < 1s)) return;
    last = now;
    const std::string speed = p.speed == 0.0 ? "max" : fmt::format("{:g}x", p.speed);
    const std::string line =
        fmt::format("{} {:8.1f} / {:.1f} s  {:>5}  {} samples{}", p.paused ? "paused " : "playing",
                    seconds(p.position - origin), seconds(p.to - origin), speed, p.published,
                    p.loop > 0 ? fmt::format("  loop {}", p.loop + 1) : "");
    if (terminal) {
      std::cerr << "\r\033[K" << line << std::flush;
    } else {
      std::cerr << line << '\n';
    }
  };
  replay::Player player(reader, std::move(options));
  std::optional<sunfleet::replay_app::Keyboard> keyboard{};
  if (terminal) {
    keyboard.emplace([&](sunfleet::replay_app::Key key) {
      using sunfleet::replay_app::Key;
      switch (key) {
        case Key::space: player.toggle_pause(); break;
        case Key::left: player.seek_by(-10s); break;
        case Key::right: player.seek_by(10s); break;
        case Key::plus: player.change_speed(true); break;
        case Key::minus: player.change_speed(false); break;
        case Key::quit: player.stop(); break;
      }
    });
    std::cerr << "space pause/resume, left/right -/+10 s, +/- speed, q quit\n";
  }
  std::atomic<bool> finished{false};
  std::thread stopper([&] {
    while (!finished.load()) {
      if (sunfleet::process::stop_requested()) {
        player.stop();
        return;
      }
      std::this_thread::sleep_for(50ms);
    }
  });
  const replay::PlayStats stats = player.run();
  finished = true;
  stopper.join();
  keyboard.reset();
  if (terminal && !a.quiet) std::cerr << '\n';
  std::cout << fmt::format("published {} samples ({} skipped) covering {:.1f} s of recording in {:.1f} s{}\n",
                           stats.published, stats.skipped, seconds(stats.played_ns), stats.wall_s,
                           stats.loops > 0 ? fmt::format(", {} loops", stats.loops) : "");
  for (const auto& p : stats.problems) std::cerr << "sunfleet-replay play: " << p << '\n';
  if (sunfleet::process::stop_requested()) return exit_code::interrupted;
  return stats.problems.empty() ? exit_code::ok : exit_code::usage;
}

int run(int argc, char** argv) {
  CLI::App cli{"sunfleet-replay: record a sunfleet fleet's DDS traffic, describe and play recordings, "
               "re-inspect their camera frames, export them as MCAP"};
  cli.footer(sunfleet::cli::exit_codes_help() + exit_notes);
  cli.require_subcommand(1);
  const int default_domain = sunfleet::dds_io::domain_from_env_or(0);

  RecordOptions rec{.domain = default_domain};
  auto* record_cmd = cli.add_subcommand(
      "record", "record every sunfleet topic of a domain until SIGINT/SIGTERM or --duration");
  record_cmd->add_option("--domain", rec.domain, "DDS domain id (default: $SUNFLEET_DOMAIN or 0)")
      ->check(CLI::Range(0, sunfleet::dds_io::max_domain));
  record_cmd->add_option("--out", rec.out, "recording file to create (it must not exist)")->required();
  record_cmd->add_option("--topics", rec.topics, "topics to record (default: all), e.g. sunfleet/telemetry")
      ->delimiter(',');
  record_cmd->add_option("--duration", rec.duration_s, "seconds to record")->check(sunfleet::cli::positive());
  record_cmd->add_option("--mission", rec.mission, "mission id stored in the recording");
  record_cmd->add_option("--field", rec.field, "field file embedded in the recording")->check(CLI::ExistingFile);
  record_cmd->add_option("--fleet", rec.fleet, "vehicle ids of the fleet, stored in the recording")
      ->delimiter(',')
      ->check(sunfleet::cli::vehicle_id());
  record_cmd->add_option("--secure", rec.secure, "DDS-Security with this fleet PKI (scripts/fleet-pki)")
      ->check(CLI::ExistingDirectory);
  record_cmd->add_option("--identity", rec.identity,
                         "a recorder or station identity of the --secure PKI (default: recorder)");
  record_cmd->add_option("--profile", rec.profile,
                         "participant profile of the QoS file (sunfleet_lan, sunfleet_discovery_client, ...)");
  record_cmd->add_flag("--json", rec.json, "the closing statistics as one JSON object");

  std::string info_file{};
  bool info_json = false;
  auto* info_cmd = cli.add_subcommand(
      "info", "duration, topics with counts and rates, vehicles, mission, size, clean close");
  info_cmd->add_option("file", info_file, "recording")->required();
  info_cmd->add_flag("--json", info_json, "one JSON object");

  PlayArgs pa{.domain = default_domain};
  auto* play_cmd = cli.add_subcommand(
      "play", "republish a recording onto a domain with its timing (keyboard control on a terminal)");
  play_cmd->add_option("file", pa.file, "recording")->required();
  play_cmd->add_option("--domain", pa.domain, "DDS domain id (default: $SUNFLEET_DOMAIN or 0); use a domain "
                                               "without live vehicles: plans and commands are replayed too")
      ->check(CLI::Range(0, sunfleet::dds_io::max_domain));
  play_cmd->add_option("--speed", pa.speed, "time factor 0.1 to 100, or max (default 1)");
  play_cmd->add_option("--from", pa.from_s, "start, seconds after the recording's first sample")
      ->check(sunfleet::cli::non_negative());
  play_cmd->add_option("--to", pa.to_s, "end, seconds after the recording's first sample")
      ->check(sunfleet::cli::non_negative());
  play_cmd->add_option("--topics", pa.topics, "topics to play (default: all)")->delimiter(',');
  play_cmd->add_option("--vehicles", pa.vehicles, "vehicles to play (default: all; reports are kept)")
      ->delimiter(',');
  play_cmd->add_flag("--loop", pa.loop, "start again at the end, until interrupted");
  play_cmd->add_flag("--paused", pa.paused, "start paused (space resumes)");
  play_cmd->add_flag("--quiet", pa.quiet, "no progress line");
  play_cmd->add_option("--profile", pa.profile, "participant profile of the QoS file (default: sunfleet_udp_only, which keeps the recorded order)");

  sunfleet::replay_app::ReprocessCommand reprocess{};
  sunfleet::replay_app::add_reprocess_command(cli, reprocess);
  sunfleet::replay_app::ExportCommand exporter{};
  sunfleet::replay_app::add_export_command(cli, exporter);

  if (const auto code = sunfleet::cli::parse(cli, argc, argv)) return *code;
  if (record_cmd->parsed()) return record(rec);
  if (info_cmd->parsed()) return info(info_file, info_json);
  if (play_cmd->parsed()) return play(pa);
  if (reprocess.command->parsed()) return reprocess.run();
  return exporter.run();
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::invalid_argument& e) {
    std::cerr << "sunfleet-replay: " << e.what() << '\n';
    return exit_code::usage;
  } catch (const std::exception& e) {
    std::cerr << "sunfleet-replay: " << e.what() << '\n';
    return exit_code::failure;
  }
}
