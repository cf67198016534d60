#pragma once
// The station's inspection of camera frames, without DDS: a frame in, its anomalies detected,
// placed on the panels, merged into the mission's reports, and the panels it covered counted;
// what changed goes to the report store in one transaction per flush(). Not thread-safe: one
// thread ingests and flushes (InspectionNode's worker).

#include <chrono>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "sunfleet/detector/detector.hpp"
#include "sunfleet/field/field.hpp"
#include "sunfleet/field/index.hpp"
#include "sunfleet/inspection/coverage.hpp"
#include "sunfleet/inspection/frame.hpp"
#include "sunfleet/inspection/merge.hpp"
#include "sunfleet/report_store/report_store.hpp"

namespace sunfleet::inspection {

/// A detection of a frame placed on a panel.
struct Located {
  Sighting sighting;
  std::size_t detection = 0;  ///< its index in the frame's detections
};

/// The detections of `frame` that lie on a panel of `field` (`index` indexes it), at their
/// centroid. A detection whose box comes within `border_px` of the image's edge is cut off by it:
/// its centroid is not the anomaly's, so it is left out (overlapping frames see it whole).
std::vector<Located> locate(const field::Field& field, const field::FieldIndex& index, const Frame& frame,
                            std::span<const detector::Detection> detections, int border_px = 2);

struct InspectorConfig {
  detector::DetectorConfig detector{};
  MergeConfig merge{};
  CoverageConfig coverage{};
  int border_px = 2;         ///< see locate()
  int thumbnail_min_px = 64;  ///< see thumbnail()
};

/// What became of one frame.
struct FrameOutcome {
  bool used = false;
  std::string problem;  ///< why it was skipped (BadFrame::what()); empty when used
  std::size_t detections = 0;
  std::size_t sightings = 0;       ///< detections placed on a panel, merged
  std::size_t panels_covered = 0;  ///< at the required resolution
};

/// A used frame as the inspection decoded it and what it detected in it, for a live view;
/// valid during the call only.
using FrameSeen = std::function<void(const detector::Image& image, const std::vector<detector::Detection>& detections)>;

class Inspector {
 public:
  /// Inspects for mission `mission_id` of `field` into `store` (kept by reference). Records the
  /// mission (running, started now) when the store does not have it, and takes up the reports and
  /// the sightings not yet reported that the store already has for it. Throws std::invalid_argument for a field FieldIndex refuses or a bad
  /// config, what the store throws when it cannot be read.
  Inspector(const field::Field& field, std::string mission_id, report_store::ReportStore& store,
            InspectorConfig config = {});

  /// Decodes, detects, locates and merges; a frame that cannot be decoded (BadFrame) is logged
  /// with its vehicle and sequence number and skipped, changing nothing. A used frame is handed
  /// to `seen` (when set) with its image and detections, so that a viewer decodes nothing again.
  FrameOutcome ingest(const Frame& frame, const FrameSeen& seen = {});

  /// Writes what the frames since the last successful flush found, in one transaction: the
  /// vehicles heard, report summaries, their sightings, the sightings of reports not confirmed
  /// yet and the panels covered. Returns the reports
  /// it changed, as they now stand. When the store refuses, throws what it throws and keeps the
  /// batch for the next flush: nothing is lost. Frames::ended after the last frame: the merger
  /// decides what it left open while the camera was still over it (ReportMerger::take_changes).
  std::vector<report_store::Report> flush(Frames frames = Frames::more_to_come);

  /// The confirmed reports (stored or to be stored at the next flush), by id.
  std::vector<report_store::Report> reports() const { return merger_.reports(); }
  std::size_t report_count() const { return merger_.confirmed(); }
  const std::string& mission_id() const { return merger_.mission_id(); }

 private:
  const field::Field field_;
  const field::FieldIndex index_;
  report_store::ReportStore& store_;
  InspectorConfig config_;
  detector::Detector detector_;
  ReportMerger merger_;

  /// What the next flush writes.
  struct Batch {
    std::map<std::string, report_store::WallTime> vehicles;
    std::vector<report_store::Report> summaries;
    std::vector<report_store::Observation> observations;
    std::vector<report_store::PanelSighting> panels;
    std::vector<report_store::PendingSighting> unconfirmed;
    std::vector<std::string> settled;
    std::map<std::string, report_store::Report> changed;  ///< by id
  } batch_;
};

}  // namespace sunfleet::inspection
