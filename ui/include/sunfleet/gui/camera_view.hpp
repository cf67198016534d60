#pragma once
// The live camera feed of the selected drone with the detector's boxes. The inspection's worker
// thread hands every inspected frame to a CameraFeed (the newest per vehicle, behind a mutex);
// the CameraView takes the selected drone's newest one on the GUI thread, at its own rate, and
// only there turns it into a QImage.

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <QImage>
#include <QWidget>

#include <opencv2/core.hpp>

#include <sunfleet/detector/detector.hpp>
#include <sunfleet/inspection/inspection_node.hpp>

class QLabel;
class QTimer;

namespace sunfleet::gui {

/// Thread-safe: put() from the inspection's worker, newest() from the GUI thread.
class CameraFeed {
 public:
  struct Frame {
    std::uint64_t frame_seq = 0;
    cv::Mat visible;  ///< BGR, owned
    std::vector<detector::Detection> detections;
    std::uint64_t count = 0;  ///< frames of this vehicle put so far
  };

  /// Copies the frame (it is valid during the inspection's callback only).
  void put(const inspection::InspectedFrame& frame);
  /// The vehicle's newest frame, when it has one newer than its `count_seen`-th.
  std::optional<Frame> newest(const std::string& vehicle_id, std::uint64_t count_seen) const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, Frame> frames_;
};

class CameraView : public QWidget {
  Q_OBJECT

 public:
  /// Polls `feed` every `period_ms` for the selected vehicle.
  explicit CameraView(const CameraFeed& feed, int period_ms = 100, QWidget* parent = nullptr);

  void set_vehicle(const std::string& vehicle_id);
  /// Takes the selected vehicle's newest frame now (also what the timer does).
  void refresh();

  /// The frame shown, boxes drawn in; null before the first.
  const QImage& image() const { return image_; }
  std::uint64_t frame_seq() const { return frame_seq_; }
  std::size_t boxes() const { return boxes_; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  const CameraFeed& feed_;
  std::string vehicle_;
  std::uint64_t count_seen_ = 0;
  std::uint64_t frame_seq_ = 0;
  std::size_t boxes_ = 0;
  QImage image_;
  QLabel* caption_;
  QTimer* timer_;
};

}  // namespace sunfleet::gui
