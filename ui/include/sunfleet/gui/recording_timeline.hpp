#pragma once
// A recording read as the fleet it shows at any moment, straight from the file (no DDS): the
// vehicles with their latest telemetry and the telemetry behind it (trails, plots), the plans in
// force, the reports as they stood, the panels the camera frames had covered, and each vehicle's
// latest camera frame. The GUI's replay puts one Moment into the same sources the live station
// feeds, so every view shows a recording exactly as it shows the live fleet.
//
// Seeking costs a few indexed look-ups (recording::Reader::latest and a time-bounded cursor per
// vehicle), not a pass over the file: the one pass is made on opening, over the camera frames'
// poses for the coverage and the first sighting of each report. No Qt; not thread-safe.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <sunfleet/field/field.hpp>
#include <sunfleet/gui/fleet_history.hpp>
#include <sunfleet/inspection/frame.hpp>
#include <sunfleet/recording/reader.hpp>
#include <sunfleet/report_store/export.hpp>
#include <sunfleet/report_store/report_store.hpp>
#include <sunfleet/station/fleet.hpp>
#include <sunfleet/station/plan.hpp>

namespace sunfleet::gui {

using recording::Nanoseconds;

struct TimelineConfig {
  /// Telemetry of each vehicle kept behind the moment (trails and plots), s of receive time.
  double history_s = 20.0;
  /// One telemetry sample of each vehicle kept per this much receive time, s: the live poll's
  /// period, so that trails and plots look as they do live.
  double sample_period_s = 0.05;
  /// A vehicle whose latest telemetry is older than this at the moment is shown lost, s (the
  /// station's stale timeout).
  double stale_s = 1.5;
};

/// The fleet at one moment of a recording.
struct Moment {
  Nanoseconds t = 0;  ///< receive time, ns since the epoch
  std::vector<station::VehicleStatus> vehicles;  ///< by id
  std::map<std::string, std::vector<Sample>> samples;  ///< each vehicle's, oldest first, up to t
  std::map<std::string, station::Plan> plans;          ///< the last plan sent to each vehicle
  std::vector<report_store::Report> reports;           ///< as last published, by id
  std::vector<report_store::PanelSeen> seen;           ///< panels covered by the frames up to t
};

class RecordingTimeline {
 public:
  /// Opens `file` and makes the one pass over its camera frames. Throws std::runtime_error naming
  /// the file for one recording::Reader refuses, std::invalid_argument for an embedded field
  /// field::field_from_json refuses. Samples that do not decode are skipped and listed in
  /// problems(), as is a list of unreachable panels that does not parse.
  explicit RecordingTimeline(const std::filesystem::path& file, TimelineConfig config = {});

  const std::filesystem::path& path() const { return reader_.path(); }
  const recording::Reader& reader() const { return reader_; }
  /// The field embedded in the recording; none when it was recorded without one.
  const std::optional<field::Field>& field() const { return field_; }
  const std::string& mission_id() const { return reader_.metadata().mission_id; }
  /// The recorded mission as the station database would hold it: named by its id, over the
  /// embedded field, started and ended when the recording was; running, since a recording does
  /// not say how the mission ended.
  report_store::Mission mission() const;
  Nanoseconds begin_ns() const { return reader_.first_ns(); }
  Nanoseconds end_ns() const { return reader_.last_ns(); }

  /// The fleet at `t` (clamped to the recording).
  Moment at(Nanoseconds t) const;
  /// The latest camera frame of `vehicle_id` received at or before `t`.
  std::optional<inspection::Frame> frame(const std::string& vehicle_id, Nanoseconds t) const;
  /// When the report was first sighted: the receive time of the frame of its first observation
  /// (its vehicle and capture time), else of its first sample.
  std::optional<Nanoseconds> first_sighting(const std::string& report_id) const;
  /// Camera frames seen on opening.
  std::size_t frames() const { return frames_; }
  /// The panels the recorded mission's plan could not reach, with why
  /// (reprocess::recorded_unreachable): what its summary marks. None without an embedded field.
  const std::vector<report_store::UnreachablePanel>& unreachable() const { return unreachable_; }
  /// What the operator must know of the file to read it right, one line each: report topics
  /// recorded before a hot spot's ΔT (replay::report_topics_lacking_delta_t), a mission over
  /// no-fly zones recorded without its unreachable panels.
  const std::vector<std::string>& warnings() const { return warnings_; }

  /// What could not be read: the reader's damaged regions and the samples that did not decode.
  std::vector<std::string> problems() const;

 private:
  struct Covered {
    Nanoseconds t = 0;
    report_store::PanelSighting sighting;
  };

  recording::Reader reader_;
  TimelineConfig config_;
  std::optional<field::Field> field_;
  std::vector<Covered> covered_;                  ///< by time
  std::map<std::string, Nanoseconds> sighted_;    ///< report id: first sighting
  std::size_t frames_ = 0;
  std::vector<report_store::UnreachablePanel> unreachable_;
  std::vector<std::string> warnings_;
  mutable std::vector<std::string> problems_;
};

}  // namespace sunfleet::gui
