#include <sunfleet/reprocess/reprocess.hpp>

#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <sunfleet/field/io.hpp>
#include <sunfleet/field/truth.hpp>
#include <sunfleet/inspection/inspection_node.hpp>
#include <sunfleet/log/log.hpp>
#include <sunfleet/msg/sunfleet.h>
#include <sunfleet/replay/decode.hpp>

namespace sunfleet::reprocess {

namespace {

std::string class_name(msg::AnomalyClass c) {
  switch (c) {
    case msg::ANOMALY_CLASS_SOILING: return std::string(field::to_string(field::AnomalyClass::soiling));
    case msg::ANOMALY_CLASS_CRACK: return std::string(field::to_string(field::AnomalyClass::crack));
    case msg::ANOMALY_CLASS_BIRD: return std::string(field::to_string(field::AnomalyClass::bird));
    case msg::ANOMALY_CLASS_HOT_SPOT: return std::string(field::to_string(field::AnomalyClass::hot_spot));
    case msg::ANOMALY_CLASS_OTHER: break;
  }
  return std::string(field::to_string(field::AnomalyClass::other));
}

constexpr std::string_view kCamera = "sunfleet/camera";
constexpr std::string_view kAnomaly = "sunfleet/anomaly";

}  // namespace

Finding finding(const report_store::Report& r) {
  return {r.id, std::string(field::to_string(r.anomaly_class)), field::to_string(r.panel), r.position};
}

field::Field recorded_field(const recording::Reader& recording) {
  const std::string& text = recording.metadata().field_json;
  const std::string source =
      fmt::format("{} (embedded field {})", recording.path().string(), recording.metadata().field_name);
  if (text.empty()) {
    throw std::invalid_argument(fmt::format("{}: no field is embedded; give --field", recording.path().string()));
  }
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) throw std::invalid_argument(fmt::format("{}: not JSON", source));
  return field::field_from_json(j, source);
}

double recorded_gsd_m(const recording::Reader& recording) {
  const auto& extra = recording.metadata().extra;
  const auto it = extra.find("required_gsd_m");
  if (it == extra.end()) return inspection::CoverageConfig{}.required_gsd_m;
  char* end = nullptr;
  const double gsd = std::strtod(it->second.c_str(), &end);
  if (end != it->second.c_str() && *end == '\0' && std::isfinite(gsd) && gsd > 0.0) return gsd;
  log::get("reprocess")->warn("{}: metadata required_gsd_m '{}' is not a positive number; 0.03 m/px is used",
                              recording.path().string(), it->second);
  return inspection::CoverageConfig{}.required_gsd_m;
}

std::vector<report_store::UnreachablePanel> recorded_unreachable(const recording::Reader& recording,
                                                                 const field::Field& field,
                                                                 std::vector<std::string>& warnings) {
  const auto warn = [&](std::string message) {
    log::get("reprocess")->warn("{}", message);
    warnings.push_back(std::move(message));
  };
  const auto& extra = recording.metadata().extra;
  const auto it = extra.find(std::string(report_store::kUnreachableKey));
  if (it == extra.end()) {
    if (!field.no_fly_zones.empty()) {
      warn(fmt::format("{}: recorded without its plan's unreachable panels (metadata '{}'); the field has no-fly "
                       "zones, but the summary and coverage.csv can mark no panel unreachable",
                       recording.path().string(), report_store::kUnreachableKey));
    }
    return {};
  }
  const std::string source = fmt::format("{}: metadata '{}'", recording.path().string(), report_store::kUnreachableKey);
  const auto j = nlohmann::json::parse(it->second, nullptr, false);
  if (j.is_discarded()) throw std::invalid_argument(source + ": not JSON");
  std::vector<report_store::UnreachablePanel> out;
  for (report_store::UnreachablePanel& u : report_store::unreachable_from_json(j, source)) {
    if (field::has_panel(field, u.panel)) {
      out.push_back(std::move(u));
    } else {
      warn(fmt::format("{}: unreachable panel {} ({}) is not in field '{}'; left out", source,
                       field::to_string(u.panel), u.reason, field.name));
    }
  }
  return out;
}

ReprocessResult reprocess(const recording::Reader& recording, const field::Field& field,
                          const ReprocessConfig& config) {
  if (std::error_code ec; std::filesystem::exists(config.store, ec)) {
    throw std::invalid_argument(
        fmt::format("{}: already exists; reprocess writes a fresh database", config.store.string()));
  }
  ReprocessResult result;
  result.mission_id = !config.mission_id.empty()               ? config.mission_id
                      : !recording.metadata().mission_id.empty() ? recording.metadata().mission_id
                                                                 : "replay";
  report_store::ReportStore store(config.store);
  inspection::Inspector inspector(field, result.mission_id, store, config.inspector);
  recording::Cursor frames = recording.cursor({.topics = {std::string(kCamera)}});
  std::size_t since_flush = 0;
  while (auto s = frames.next()) {
    if (s->kind != recording::SampleKind::data) continue;
    ++result.frames;
    const auto frame = replay::decode<msg::CameraFrame>(recording, *s);
    if (!frame) {
      ++result.skipped;
      result.problems.push_back(
          fmt::format("{}: camera sample {} does not deserialize; skipped", recording.path().string(), s->id));
      continue;
    }
    const inspection::FrameOutcome outcome = inspector.ingest(inspection::from_msg(*frame));
    if (outcome.used) {
      ++result.used;
    } else {
      ++result.skipped;
      result.problems.push_back(fmt::format("{}: frame {} of {} (sample {}): {}", recording.path().string(),
                                            frame->frame_seq(), frame->vehicle_id().to_string(), s->id, outcome.problem));
    }
    if (++since_flush >= config.flush_every) {
      inspector.flush();
      since_flush = 0;
    }
  }
  inspector.flush(inspection::Frames::ended);
  result.reports = inspector.reports();
  for (const replay::ReportsLackingDeltaT& old : replay::report_topics_lacking_delta_t(recording)) {
    if (old.topic->name != kAnomaly) continue;
    result.warnings.push_back(old.warning);
    log::get("reprocess")->warn("{}", old.warning);
  }
  for (const recording::Sample& s : recording.latest(kAnomaly, recording.last_ns())) {
    if (s.kind != recording::SampleKind::data) continue;
    if (const auto r = replay::decode<msg::AnomalyReport>(recording, s)) {
      const auto& p = r->position_m();
      result.live.push_back({r->report_id(), class_name(r->anomaly_class()), r->panel_id(), {p[0], p[1], p[2]}});
    } else {
      result.problems.push_back(
          fmt::format("{}: report sample {} does not deserialize; left out of the comparison",
                      recording.path().string(), s.id));
    }
  }
  for (std::string& p : recording.problems()) result.problems.push_back(std::move(p));
  return result;
}

}  // namespace sunfleet::reprocess
