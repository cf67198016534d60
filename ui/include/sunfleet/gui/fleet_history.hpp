#pragma once
// What the GUI remembers of each vehicle between registry snapshots: a bounded history of its
// samples, for the trail on the map and the live plots. Pure: the caller hands it snapshots.

#include <cstddef>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <sunfleet/station/fleet.hpp>

namespace sunfleet::gui {

/// One telemetry sample as the plots need it.
struct Sample {
  double stamp_s = 0.0;                                  ///< sim time, s
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< world ENU, m
  double tracking_error_m = 0.0;                         ///< m
  double battery_percent = 0.0;                          ///< 0..100 %
  int waypoint_index = -1;
  Eigen::Vector3d reference_m = Eigen::Vector3d::Zero();  ///< the position the controller tracks, m
  Eigen::Vector4d inputs = Eigen::Vector4d::Zero();       ///< u1 thrust N, u2..u4 torques N m
};

/// The plotted part of a telemetry sample.
Sample sample_of(const station::Telemetry& t);

struct HistoryConfig {
  /// Samples kept per vehicle (oldest dropped first): at the 20 Hz poll, 2.5 min of wall time.
  std::size_t max_samples = 3000;
  /// Samples of the trail drawn behind each drone on the map.
  std::size_t trail_samples = 80;
};

class FleetHistory {
 public:
  /// Throws std::invalid_argument for a zero max_samples or a trail longer than max_samples.
  explicit FleetHistory(HistoryConfig config = {});

  /// Takes the registry's latest snapshot: appends each vehicle's sample when its sim time moved
  /// on, and starts a vehicle's history afresh when its sim time went back (a restarted process).
  void update(std::vector<station::VehicleStatus> snapshot);
  /// Replaces everything with a fleet known whole (a recording's moment): `vehicles` by id and
  /// each one's samples, oldest first (the newest max_samples kept).
  void assign(std::vector<station::VehicleStatus> vehicles, const std::map<std::string, std::vector<Sample>>& samples);

  /// The latest snapshot, by vehicle id.
  const std::vector<station::VehicleStatus>& vehicles() const { return vehicles_; }
  const station::VehicleStatus* find(const std::string& vehicle_id) const;
  /// The vehicle's samples, oldest first; empty for an unknown vehicle.
  const std::deque<Sample>& samples(const std::string& vehicle_id) const;
  /// The index in samples() of the first trail sample.
  std::size_t trail_start(const std::string& vehicle_id) const;

  const HistoryConfig& config() const { return config_; }

 private:
  HistoryConfig config_;
  std::vector<station::VehicleStatus> vehicles_;
  std::map<std::string, std::deque<Sample>> samples_;
};

}  // namespace sunfleet::gui
