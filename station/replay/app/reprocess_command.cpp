#include "reprocess_command.hpp"

#include <iostream>
#include <map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <sunfleet/field/io.hpp>
#include <sunfleet/field/truth.hpp>
#include <sunfleet/inspection/exports.hpp>
#include <sunfleet/inspection/score.hpp>
#include <sunfleet/report_store/export.hpp>
#include <sunfleet/reprocess/reprocess.hpp>
#include <sunfleet/cli/cli.hpp>

#include "cli.hpp"
#include "open_recording.hpp"

namespace sunfleet::replay_app {

namespace {

namespace fs = std::filesystem;
namespace rs = report_store;

}  // namespace

void add_reprocess_command(CLI::App& cli, ReprocessCommand& c) {
  c.command = cli.add_subcommand(
      "reprocess",
      "run today's detector, geolocation and merging over the recorded camera frames, in recorded order, into a "
      "fresh station database with its exports, and compare with the reports recorded live (diff.csv)");
  c.command->add_option("file", c.file, "recording")->required();
  c.command->add_option("--out", c.out, "folder for station.db, reports.csv, reports.geojson, coverage.csv, summary.html, diff.csv")
      ->required();
  c.command->add_option("--truth", c.truth, "ground truth to score the fresh reports against")
      ->check(CLI::ExistingFile);
  c.command->add_option("--field", c.field, "field file (default: the one embedded in the recording)")
      ->check(CLI::ExistingFile);
  c.command->add_option("--mission", c.mission, "mission id (default: the recorded one)");
  c.command->add_option("--required-gsd", c.required_gsd_m, "ground resolution a panel counts as seen at, m/px (default: the recorded mission's, else 0.03)")
      ->check(sunfleet::cli::positive());
  c.command->add_flag("--json", c.json, "the outcome as one JSON object");
}

int ReprocessCommand::run() const {
  const recording::Reader reader = open_recording(file);
  const field::Field f = field.empty() ? reprocess::recorded_field(reader) : field::load_field(field);
  const fs::path dir(out);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::invalid_argument(dir.string() + ": cannot be created: " + ec.message());
  std::vector<std::string> warnings;
  std::vector<rs::UnreachablePanel> unreachable = reprocess::recorded_unreachable(reader, f, warnings);
  reprocess::ReprocessResult r = reprocess::reprocess(
      reader, f,
      {.store = dir / "station.db",
       .mission_id = mission,
       .inspector = {.detector = {}, .merge = {}, .coverage = {.required_gsd_m = required_gsd_m.value_or(reprocess::recorded_gsd_m(reader))}}});
  r.warnings.insert(r.warnings.begin(), warnings.begin(), warnings.end());
  const rs::ReportStore store(dir / "station.db", rs::OpenMode::read_only);
  const inspection::MissionExports exports =
      inspection::write_exports(dir, store, r.mission_id, f, std::move(unreachable));
  const rs::MissionSummary& summary = exports.summary;
  std::vector<reprocess::Finding> fresh;
  for (const rs::Report& report : summary.reports) fresh.push_back(reprocess::finding(report));
  const auto changes = reprocess::diff(r.live, fresh);
  inspection::write_file(dir / "diff.csv", reprocess::diff_csv(changes));
  std::map<std::string, int> counts;
  for (const auto& c : changes) ++counts[std::string(reprocess::to_string(c.change))];

  nlohmann::json scored;
  if (!truth.empty()) {
    const inspection::Score s = inspection::score(f, field::load_truth(truth, f), summary.reports);
    scored = {{"precision", s.overall.precision()},
              {"recall", s.overall.recall()},
              {"f1", s.overall.f1()},
              {"median_error_m", s.median_error_m()}};
  }
  if (json) {
    std::cout << nlohmann::json{{"mission_id", r.mission_id}, {"frames", r.frames},     {"used", r.used},
                                {"skipped", r.skipped},       {"reports", summary.reports.size()},
                                {"live_reports", r.live.size()}, {"changes", counts},
                                {"coverage", {{"seen", exports.coverage.seen.size()}, {"panels", exports.coverage.panels}, {"unreachable", summary.unreachable.size()}}}, {"score", scored},
                                {"problems", r.problems},
                                {"warnings", r.warnings}}
                     .dump()
              << '\n';
  } else {
    std::cout << fmt::format("mission {}: {} camera frames, {} inspected, {} skipped\n", r.mission_id, r.frames,
                             r.used, r.skipped);
    std::cout << fmt::format("reports: {} now, {} recorded live; coverage {} of {} panels{} (coverage.csv)\n",
                             summary.reports.size(), r.live.size(), exports.coverage.seen.size(),
                             exports.coverage.panels,
                             summary.unreachable.empty() ? "" : fmt::format(", {} unreachable", summary.unreachable.size()));
    std::cout << fmt::format("against live: {} same, {} moved, {} reclassified, {} new, {} lost (diff.csv)\n",
                             counts["same"], counts["moved"], counts["reclassified"], counts["new"], counts["lost"]);
    if (!scored.is_null()) {
      std::cout << fmt::format("score against {}: precision {:.3f}, recall {:.3f}, F1 {:.3f}\n", truth,
                               scored["precision"].get<double>(), scored["recall"].get<double>(),
                               scored["f1"].get<double>());
    }
    std::cout << "written to " << dir.string() << '\n';
  }
  for (const auto& p : r.problems) std::cerr << "sunfleet-replay reprocess: " << p << '\n';
  return r.problems.empty() ? station_app::exit_code::ok : station_app::exit_code::usage;
}

}  // namespace sunfleet::replay_app
