#include "sunfleet/inspection/exports.hpp"

#include <fstream>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

namespace sunfleet::inspection {

namespace fs = std::filesystem;

void write_file(const fs::path& file, const std::string& text) {
  const fs::path part = file.string() + ".part";
  {
    std::ofstream out(part, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out.flush()) throw std::runtime_error(file.string() + ": cannot be written");
  }
  std::error_code ec;
  fs::rename(part, file, ec);
  if (ec) throw std::runtime_error(file.string() + ": cannot be written: " + ec.message());
}

std::string coverage_csv(const field::Field& field, const Coverage& coverage,
                         std::span<const report_store::UnreachablePanel> unreachable) {
  std::string out = "panel_id,seen,first_seen_s,best_gsd_m_per_px,times_seen,unreachable\r\n";
  std::map<field::PanelId, report_store::PanelSeen> seen;
  for (const auto& p : coverage.seen) seen.emplace(p.panel, p);
  std::map<field::PanelId, std::string> why;
  for (const auto& u : unreachable) why.emplace(u.panel, report_store::csv_field(u.reason));
  for (std::size_t r = 0; r < field.rows.size(); ++r) {
    for (int i = 1; i <= field.rows[r].panels; ++i) {
      const field::PanelId id{static_cast<int>(r) + 1, i};
      const auto it = seen.find(id);
      const auto reason = why.find(id);
      out += it == seen.end() ? fmt::format("{},0,,,0,", field::to_string(id))
                              : fmt::format("{},1,{},{},{},", field::to_string(id), it->second.first_seen_s,
                                            it->second.best_gsd_m_per_px, it->second.times_seen);
      out += (reason == why.end() ? std::string() : reason->second) + "\r\n";
    }
  }
  return out;
}

MissionExports write_exports(const fs::path& dir, const report_store::ReportStore& store,
                             std::string_view mission_id, const field::Field& field,
                             std::vector<report_store::UnreachablePanel> unreachable) {
  MissionExports e{.summary = report_store::summarize(store, mission_id),
                   .coverage = mission_coverage(store, mission_id, field)};
  e.summary.unreachable = std::move(unreachable);
  write_file(dir / "reports.csv", report_store::to_csv(e.summary.reports, field.wgs84_origin));
  if (field.wgs84_origin) {
    write_file(dir / "reports.geojson", report_store::to_geojson(e.summary.reports, field).dump(2) + "\n");
  }
  write_file(dir / "coverage.csv", coverage_csv(field, e.coverage, e.summary.unreachable));
  write_file(dir / "summary.html", report_store::to_html(e.summary, field));
  return e;
}

}  // namespace sunfleet::inspection
