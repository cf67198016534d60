#pragma once
// The inspection on DDS: CameraFrame samples in, AnomalyReport samples out, the station database
// written in between. The Fast DDS thread that receives a frame only converts and queues it
// (FrameQueue: bounded per vehicle, newest kept); one worker thread decodes, detects, merges and
// writes the store, in batches of what arrived during one flush period, and publishes the reports
// each batch changed. Drops and skipped frames are logged with the vehicle and frame.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <sunfleet/dds/participant.hpp>
#include <sunfleet/msg/sunfleet.h>

#include "sunfleet/detector/detector.hpp"
#include "sunfleet/field/field.hpp"
#include "sunfleet/inspection/frame.hpp"
#include "sunfleet/inspection/inspector.hpp"
#include "sunfleet/report_store/report_store.hpp"

namespace sunfleet::inspection {

/// The frame a CameraFrame sample carries.
Frame from_msg(const msg::CameraFrame& sample);
/// A report as the AnomalyReport topic carries it.
msg::AnomalyReport to_msg(const report_store::Report& report);
/// What an AnomalyReport sample tells of the report (of mission `mission_id`): no uv on the
/// panel, last sighting, extent or thumbnail; its ΔT when the sample's is a positive number. Throws std::invalid_argument naming the report for a panel
/// id that is not one.
report_store::Report from_msg(const msg::AnomalyReport& sample, const std::string& mission_id);

/// One frame as the inspection saw it, for a live view; valid during the callback only.
struct InspectedFrame {
  const std::string& vehicle_id;
  std::uint64_t frame_seq = 0;
  const cv::Mat& visible;  ///< decoded, BGR
  const std::vector<detector::Detection>& detections;
};

struct InspectionNodeConfig {
  int domain = 0;
  /// Participant profile of the QoS file; empty: the localhost default.
  std::string profile{};
  std::filesystem::path store;  ///< the station database, created when missing
  std::string mission_id;
  field::Field field;
  InspectorConfig inspector{};
  std::size_t frames_per_vehicle = 8;  ///< frames waiting per vehicle before the oldest is dropped
  std::chrono::milliseconds flush_period{250};
  /// Called on the worker after each batch with the reports it changed, as published.
  std::function<void(const std::vector<report_store::Report>&)> on_reports{};
  /// Called on the worker after each frame is inspected (not for frames it skipped), with the
  /// image and detections of the inspection itself.
  std::function<void(const InspectedFrame&)> on_frame{};
  /// DDS-Security identity (a station of the fleet PKI); empty: none.
  std::optional<dds_io::Security> security{};
};

struct InspectionStats {
  std::uint64_t received = 0;  ///< frames that reached the queue
  std::uint64_t used = 0;      ///< inspected
  std::uint64_t skipped = 0;   ///< undecodable (BadFrame)
  std::uint64_t dropped = 0;   ///< pushed out of the queue by newer frames of their vehicle
  std::uint64_t detections = 0;
  std::uint64_t sightings = 0;
  std::size_t reports = 0;  ///< confirmed, stored or about to be
  std::uint64_t store_failures = 0;
};

/// Thread-safe; not movable (DDS callbacks hold on to it).
class InspectionNode {
 public:
  /// Opens the store and takes up the mission's stored reports (publishing them again for readers
  /// that come late), then listens. Throws what ReportStore, Inspector and dds_io::Participant throw.
  explicit InspectionNode(InspectionNodeConfig config);
  /// stop().
  ~InspectionNode();
  InspectionNode(const InspectionNode&) = delete;
  InspectionNode& operator=(const InspectionNode&) = delete;

  /// Stops listening, inspects the frames already queued, writes and publishes the last batch and
  /// ends the worker. Idempotent.
  void stop();

  InspectionStats stats() const;
  int domain() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sunfleet::inspection
