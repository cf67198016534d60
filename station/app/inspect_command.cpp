#include "inspect_command.hpp"

#include <atomic>
#include <chrono>
#include <csignal>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "sunfleet/field/io.hpp"
#include "sunfleet/field/truth.hpp"
#include "sunfleet/inspection/coverage.hpp"
#include "sunfleet/inspection/inspection_node.hpp"
#include "sunfleet/inspection/score.hpp"
#include "sunfleet/report_store/report_store.hpp"
#include <sunfleet/process/stop_signal.hpp>
#include "cli.hpp"

namespace sunfleet::station_app {

namespace {

namespace fs = std::filesystem;
namespace rs = report_store;
using nlohmann::json;

json vector_json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

void print_report(const rs::Report& r, bool as_json) {
  if (as_json) {
    std::cout << json{{"type", "report"},
                      {"report_id", r.id},
                      {"class", field::to_string(r.anomaly_class)},
                      {"panel_id", field::to_string(r.panel)},
                      {"position_m", vector_json(r.position)},
                      {"confidence", r.confidence},
                      {"observations", r.observations},
                      {"vehicle", r.first_vehicle},
                      {"first_seen_s", r.first_seen_s}}
                     .dump()
              << std::endl;
    return;
  }
  std::cout << fmt::format("report {}: {} on {} at ({:.2f}, {:.2f}, {:.2f}) m, confidence {:.2f}, {} observations",
                           r.id, field::to_string(r.anomaly_class), field::to_string(r.panel), r.position.x(),
                           r.position.y(), r.position.z(), r.confidence, r.observations)
            << std::endl;
}

/// Opens the store once to name a bad file as bad input (exit 2), before DDS is started.
void check_store(const fs::path& file, rs::OpenMode mode) {
  try {
    rs::ReportStore store(file, mode);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(e.what());
  }
}

int inspect(const InspectCommands& c, int domain, bool as_json, const std::string& profile,
            const std::optional<dds_io::Security>& security) {
  const field::Field field = field::load_field(c.field_file);
  check_store(c.store_file, rs::OpenMode::read_write);
  std::set<std::string> printed;  // touched by the worker only
  inspection::InspectionNodeConfig config{
      .domain = domain,
      .profile = profile,
      .store = c.store_file,
      .mission_id = c.mission,
      .field = field,
      .inspector = {.detector = {},
                    .merge = {.min_observations = c.min_observations},
                    .coverage = {.required_gsd_m = c.required_gsd_m}},
      .on_reports =
          [&printed, as_json](const std::vector<rs::Report>& changed) {
            for (const rs::Report& r : changed) {
              if (printed.insert(r.id).second) print_report(r, as_json);
            }
          },
      .on_frame = {},
      .security = security};
  process::catch_stop_signals();
  inspection::InspectionNode node(std::move(config));
  const auto end = c.duration_s ? std::chrono::steady_clock::now() +
                                      std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                          std::chrono::duration<double>(*c.duration_s))
                                : std::chrono::steady_clock::time_point::max();
  while (!process::stop_requested() && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  node.stop();
  const inspection::InspectionStats s = node.stats();
  const inspection::Coverage coverage =
      inspection::mission_coverage(rs::ReportStore(c.store_file, rs::OpenMode::read_only), c.mission, field);
  if (as_json) {
    std::cout << json{{"type", "result"},
                      {"outcome", process::stop_requested() ? "interrupted" : "done"},
                      {"mission", c.mission},
                      {"frames_received", s.received},
                      {"frames_inspected", s.used},
                      {"frames_skipped", s.skipped},
                      {"frames_dropped", s.dropped},
                      {"detections", s.detections},
                      {"reports", s.reports},
                      {"panels_seen", coverage.seen.size()},
                      {"panels", coverage.panels},
                      {"exit_code", 0}}
                     .dump()
              << std::endl;
  } else {
    std::cout << fmt::format(
                     "{}: mission {}: {} frames received, {} inspected, {} skipped (undecodable), {} dropped "
                     "(inspection behind); {} detections, {} reports; {} of {} panels seen at {} m/px or finer",
                     process::stop_requested() ? "interrupted" : "done", c.mission, s.received, s.used, s.skipped, s.dropped,
                     s.detections, s.reports, coverage.seen.size(), coverage.panels, c.required_gsd_m)
              << std::endl;
  }
  return 0;
}


/// The reports of one mission from a station database or a CSV export.
std::vector<rs::Report> load_reports(const fs::path& file, const std::string& wanted_mission) {
  std::vector<rs::Report> reports;
  std::set<std::string> missions;
  const std::string text = read_text(file);
  if (text.starts_with("report_id")) {
    reports = inspection::reports_from_csv(text, file.string());
    for (const auto& r : reports) missions.insert(r.mission_id);
  } else {
    try {
      const rs::ReportStore store(file, rs::OpenMode::read_only);
      for (const rs::Mission& m : store.missions()) missions.insert(m.id);
      const std::string mission =
          !wanted_mission.empty() ? wanted_mission : (missions.size() == 1 ? *missions.begin() : std::string());
      if (!mission.empty() && missions.contains(mission)) reports = store.reports(mission);
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument(file.string() + " is neither a station database nor a CSV export of reports (" +
                                  e.what() + ")");
    }
  }
  std::string all;
  for (const auto& m : missions) all += (all.empty() ? "" : ", ") + m;
  if (wanted_mission.empty()) {
    if (missions.size() > 1) {
      throw std::invalid_argument(file.string() + " holds missions " + all + ": choose one with --mission");
    }
    return reports;
  }
  if (!missions.contains(wanted_mission)) {
    throw std::invalid_argument(file.string() + " has no mission '" + wanted_mission + "'" +
                                (all.empty() ? std::string(" (it has none)") : " (it has " + all + ")"));
  }
  std::erase_if(reports, [&](const rs::Report& r) { return r.mission_id != wanted_mission; });
  return reports;
}

json class_json(const inspection::ClassScore& s) {
  return {{"true_positives", s.true_positives}, {"false_positives", s.false_positives},
          {"false_negatives", s.false_negatives}, {"precision", s.precision()},
          {"recall", s.recall()}, {"f1", s.f1()}};
}

std::string class_line(std::string_view name, const inspection::ClassScore& s) {
  return fmt::format("{:<9} {:>4} {:>4} {:>4}  {:>9.3f} {:>7.3f} {:>6.3f}", name, s.true_positives,
                     s.false_positives, s.false_negatives, s.precision(), s.recall(), s.f1());
}

/// The anomalies no report found and the reports that found none, for the engineer to look at.
json findings_json(const inspection::Score& s, const field::Truth& truth, const std::vector<rs::Report>& reports) {
  json missed = json::array(), wrong = json::array();
  for (const std::size_t a : s.missed) {
    const field::Anomaly& x = truth.anomalies[a];
    missed.push_back({{"id", x.id}, {"class", field::to_string(x.anomaly_class)}, {"panel", field::to_string(x.panel)},
                      {"u_m", x.position.x()}, {"v_m", x.position.y()}});
  }
  for (const inspection::Score::FalseReport& f : s.false_reports) {
    const rs::Report& r = reports[f.report];
    json nearest = nullptr;
    if (f.nearest) {
      const field::Anomaly& x = truth.anomalies[*f.nearest];
      nearest = {{"id", x.id}, {"class", field::to_string(x.anomaly_class)}, {"distance_m", f.nearest_m}};
    }
    wrong.push_back({{"report_id", r.id}, {"class", field::to_string(r.anomaly_class)}, {"panel", field::to_string(r.panel)},
                     {"u_m", r.panel_uv.x()}, {"v_m", r.panel_uv.y()}, {"confidence", r.confidence},
                     {"observations", r.observations}, {"nearest", nearest}});
  }
  return {{"missed", missed}, {"false_reports", wrong}};
}

int score(const InspectCommands& c) {
  const fs::path truth_file = c.truth_file;
  // Without --field: field.json beside the truth (a generated field's folder), or the field named
  // as the truth is with "truth" for "field" (the shipped default_truth.json and default_field.json).
  fs::path field_file = c.score_field_file;
  if (field_file.empty()) {
    std::string sibling = truth_file.filename().string();
    if (const auto at = sibling.rfind("truth"); at != std::string::npos) sibling.replace(at, 5, "field");
    const fs::path candidates[] = {truth_file.parent_path() / "field.json", truth_file.parent_path() / sibling};
    for (const fs::path& candidate : candidates) {
      if (fs::exists(candidate) && field_file.empty()) field_file = candidate;
    }
    if (field_file.empty()) {
      throw std::invalid_argument("no --field given and no " + candidates[0].filename().string() + " or " +
                                  candidates[1].filename().string() + " beside the truth file " +
                                  truth_file.string());
    }
  }
  const field::Field field = field::load_field(field_file);
  const field::Truth truth = field::load_truth(truth_file, field);
  const std::vector<rs::Report> reports = load_reports(c.reports_file, c.score_mission);
  const inspection::Score s = inspection::score(field, truth, reports, {.tolerance_m = c.tolerance_m});
  if (c.score_json) {
    json classes = json::object();
    for (const auto& [cls, cs] : s.by_class) classes[std::string(field::to_string(cls))] = class_json(cs);
    json out{{"type", "score"},       {"truth", c.truth_file},          {"reports", c.reports_file},
             {"anomalies", truth.anomalies.size()}, {"report_count", reports.size()},
             {"tolerance_m", c.tolerance_m},       {"classes", classes}, {"overall", class_json(s.overall)},
             {"matches", s.errors_m.size()}};
    out.update(findings_json(s, truth, reports));
    out["median_error_m"] = s.errors_m.empty() ? json(nullptr) : json(s.median_error_m());
    out["p95_error_m"] = s.errors_m.empty() ? json(nullptr) : json(s.p95_error_m());
    std::cout << out.dump() << std::endl;
    return 0;
  }
  std::cout << fmt::format("{} reports against {} anomalies ({}); a match: same panel and class, within {} m of the "
                           "anomaly's rectangle\n",
                           reports.size(), truth.anomalies.size(), c.truth_file, c.tolerance_m);
  std::cout << fmt::format("{:<9} {:>4} {:>4} {:>4}  {:>9} {:>7} {:>6}\n", "class", "TP", "FP", "FN", "precision",
                           "recall", "F1");
  for (const auto& [cls, cs] : s.by_class) std::cout << class_line(field::to_string(cls), cs) << '\n';
  std::cout << class_line("overall", s.overall) << '\n';
  if (s.errors_m.empty()) {
    std::cout << "localisation error: no match\n";
  } else {
    std::cout << fmt::format("localisation error: median {:.3f} m, p95 {:.3f} m over {} matches\n",
                             s.median_error_m(), s.p95_error_m(), s.errors_m.size());
  }
  for (const std::size_t a : s.missed) {
    const field::Anomaly& x = truth.anomalies[a];
    std::cout << fmt::format("missed {} {} on {} at ({:.2f}, {:.2f}) m\n", x.id, field::to_string(x.anomaly_class),
                             field::to_string(x.panel), x.position.x(), x.position.y());
  }
  for (const inspection::Score::FalseReport& f : s.false_reports) {
    const rs::Report& r = reports[f.report];
    std::string nearest = "no anomaly on its panel";
    if (f.nearest) {
      const field::Anomaly& x = truth.anomalies[*f.nearest];
      nearest = fmt::format("nearest {} {} {:.2f} m away", x.id, field::to_string(x.anomaly_class), f.nearest_m);
    }
    std::cout << fmt::format("false {} {} on {} at ({:.2f}, {:.2f}) m, confidence {:.2f}, {} observation{}; {}\n", r.id,
                             field::to_string(r.anomaly_class), field::to_string(r.panel), r.panel_uv.x(),
                             r.panel_uv.y(), r.confidence, r.observations, r.observations == 1 ? "" : "s", nearest);
  }
  return 0;
}

}  // namespace

int InspectCommands::run(int domain, bool json, const std::string& profile,
                         const std::optional<dds_io::Security>& security) const {
  if (score->parsed()) return station_app::score(*this);
  return station_app::inspect(*this, domain, json, profile, security);
}

}  // namespace sunfleet::station_app
