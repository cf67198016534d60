#pragma once
// Re-inspection of a recorded mission: today's detector, geolocation and merging run over the
// recording's camera frames in recorded order, into a fresh station database, and the reports
// found compared with those the station published live (the recorded AnomalyReport samples).
// Deterministic: the same recording and build give the same reports, byte for byte.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <sunfleet/field/field.hpp>
#include <sunfleet/inspection/inspector.hpp>
#include <sunfleet/recording/reader.hpp>
#include <sunfleet/report_store/export.hpp>
#include <sunfleet/report_store/report_store.hpp>

namespace sunfleet::reprocess {

/// A report reduced to what the comparison looks at.
struct Finding {
  std::string id{};
  std::string anomaly_class{};  ///< "SOILING", "CRACK", ...
  std::string panel{};          ///< "R01-P03"
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< field frame, m
};

struct DiffConfig {
  /// A live and a fresh report on one panel within this distance are the same anomaly, m.
  double match_radius_m = 0.30;
  /// ... which has moved when they are further apart than this, m.
  double moved_m = 0.02;
};

enum class Change { same, moved, reclassified, added, lost };
std::string_view to_string(Change c);

struct DiffEntry {
  Change change = Change::same;
  std::string live_id{};   ///< empty for added
  std::string fresh_id{};  ///< empty for lost
  std::string panel{};
  std::string live_class{};
  std::string fresh_class{};
  double distance_m = 0.0;  ///< between the two; 0 for added / lost
};

/// Pairs the live reports with the fresh ones (same panel, nearest first, within
/// match_radius_m, one to one) and says what changed for each; sorted by panel, then ids. Pure.
std::vector<DiffEntry> diff(std::vector<Finding> live, std::vector<Finding> fresh, const DiffConfig& config = {});

/// diff() as CSV (RFC 4180, CRLF): change, panel, live_id, fresh_id, live_class, fresh_class,
/// distance_m.
std::string diff_csv(const std::vector<DiffEntry>& entries);

Finding finding(const report_store::Report& r);

struct ReprocessConfig {
  /// The fresh station database; it must not exist.
  std::filesystem::path store{};
  /// Empty: the mission id recorded in the file, or "replay".
  std::string mission_id{};
  inspection::InspectorConfig inspector{};
  /// Frames inspected between two flushes into the store.
  std::size_t flush_every = 32;
};

struct ReprocessResult {
  std::string mission_id{};
  std::size_t frames = 0;         ///< camera frames in the recording
  std::size_t used = 0;           ///< inspected
  std::size_t skipped = 0;        ///< undecodable samples or images (named in problems)
  std::vector<report_store::Report> reports{};  ///< fresh, by id
  std::vector<Finding> live{};      ///< the recorded reports, newest version of each
  std::vector<std::string> problems{};
  /// What was read but differs from the recording's own layout (reports recorded before
  /// delta_t_c), naming the file and topic; logged too. Not problems: nothing was lost.
  std::vector<std::string> warnings{};
};

/// Runs the inspection over `recording` for `field`. Throws std::invalid_argument when the store
/// exists, what the store and Inspector throw otherwise; damaged samples are skipped and named.
ReprocessResult reprocess(const recording::Reader& recording, const field::Field& field,
                          const ReprocessConfig& config);

/// The field a recording embeds; throws std::invalid_argument naming the file when it has none or
/// it does not parse.
field::Field recorded_field(const recording::Reader& recording);

/// The ground resolution the recorded mission counted a panel as seen at (metadata
/// required_gsd_m), m/px; 0.03, the planner's default, when the recording does not say, or (logged)
/// says something that is not a positive number.
double recorded_gsd_m(const recording::Reader& recording);

/// The panels the recorded mission's plan could not reach, with why (metadata "unreachable",
/// which a mission's recording keeps), that `field` has; a recorded panel the field lacks is
/// left out with a warning naming it. A recording without the key (from before it, or of
/// `sunfleet-replay record`) has none when the field has no no-fly zone (only zones make panels
/// unreachable), and otherwise none with a warning saying the summary cannot mark them. Warnings
/// are logged and appended to `warnings`. Throws std::invalid_argument naming the file and key
/// when the value is not such a list.
std::vector<report_store::UnreachablePanel> recorded_unreachable(const recording::Reader& recording,
                                                                 const field::Field& field,
                                                                 std::vector<std::string>& warnings);

}  // namespace sunfleet::reprocess
