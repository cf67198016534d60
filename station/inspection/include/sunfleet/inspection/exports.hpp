#pragma once
// The files a mission leaves beside its station database for people and GIS tools, written the
// same way by a live mission and by a reprocess of its recording: reports.csv, reports.geojson
// (fields with a WGS84 origin), coverage.csv and summary.html.

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sunfleet/field/field.hpp"
#include "sunfleet/inspection/coverage.hpp"
#include "sunfleet/report_store/export.hpp"
#include "sunfleet/report_store/report_store.hpp"

namespace sunfleet::inspection {

struct MissionExports {
  report_store::MissionSummary summary;
  Coverage coverage;
};

/// Writes `text` beside `file` and renames it over, so that a reader never sees half a file;
/// throws std::runtime_error naming the file when it cannot be written.
void write_file(const std::filesystem::path& file, const std::string& text);

/// Every panel of `field`, in row then index order, with whether and how well it was seen:
/// panel_id, seen (0/1), first_seen_s, best_gsd_m_per_px, times_seen, unreachable (why no line
/// could reach it, "under no-fly zone 1", for the plan's `unreachable` panels; empty for the
/// others); CRLF line ends.
std::string coverage_csv(const field::Field& field, const Coverage& coverage,
                         std::span<const report_store::UnreachablePanel> unreachable = {});

/// Writes the exports of `mission_id` into `dir` (which must exist), the summary marking the
/// `unreachable` panels (the plan's; the store does not keep them). Each file goes through
/// write_file. Throws std::runtime_error naming
/// the file that cannot be written, std::invalid_argument when the store has no such mission.
MissionExports write_exports(const std::filesystem::path& dir, const report_store::ReportStore& store,
                             std::string_view mission_id, const field::Field& field,
                             std::vector<report_store::UnreachablePanel> unreachable = {});

}  // namespace sunfleet::inspection
