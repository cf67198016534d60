#pragma once
// The mission panel's seam to planning: the operator's settings in, one station::Plan per drone
// out. Until the station's planner (issue 5) lands, plan_mission() flies a simple row-following
// sweep: one or more passes along each row at the height the wanted resolution asks for, rows
// split into contiguous blocks of about equal length, one block per drone.

#include <string>
#include <vector>

#include <Eigen/Core>

#include <sunfleet/camera/camera.hpp>
#include <sunfleet/field/field.hpp>
#include <sunfleet/station/plan.hpp>

namespace sunfleet::gui {

struct MissionSettings {
  /// true: fly at altitude_m above the panels; false: at the height that gives gsd_m_per_px.
  bool by_altitude = false;
  double gsd_m_per_px = 0.03;  ///< ground resolution on the panels, m/px (IEC TS 62446-3 tier)
  double altitude_m = 8.0;     ///< height above the panels' centres, m
  double forward_overlap = 0.7;  ///< of consecutive images along a pass, 0..0.95
  double side_overlap = 0.3;     ///< of neighbouring passes over one row, 0..0.95
  double speed_mps = 3.0;        ///< cruise speed, m/s
  int drones = 1;                ///< plans to make
  /// The camera the plan is sized for: the team's 640 × 480 default, 60° across.
  camera::Intrinsics camera = camera::from_fov(640, 480, 1.0471975511965976);
  std::string plan_prefix = "gui";  ///< plan ids are <prefix>-<drone index + 1>
};

/// What a plan costs, for the operator to judge before dispatch.
struct PlanCost {
  double length_m = 0.0;        ///< flown from home and back, m
  double flight_time_s = 0.0;   ///< at the cruise speed, s
  int captures = 0;             ///< camera triggers along the capture legs
  double flight_height_m = 0.0; ///< above the ground, m
};

/// One plan per drone (fewer when the field has fewer rows than drones), each from the field's
/// home over its block of rows and back above home. Throws std::invalid_argument naming the
/// setting that is out of range, or when the height needed leaves the field's altitude limits.
std::vector<station::Plan> plan_mission(const field::Field& field, const MissionSettings& settings);

/// The plan's length, time and captures as flown from `home` (m).
PlanCost cost(const station::Plan& plan, const Eigen::Vector3d& home);

}  // namespace sunfleet::gui
