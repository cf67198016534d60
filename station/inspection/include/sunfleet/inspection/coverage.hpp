#pragma once
// Which panels the camera frames actually covered well enough to inspect: a panel counts for a
// frame when the frame shows it whole at the required ground resolution or finer. What the store
// records per frame and what the fleet's mission code reads back to know what is left to see.

#include <string>
#include <string_view>
#include <vector>

#include "sunfleet/camera/camera.hpp"
#include "sunfleet/field/field.hpp"
#include "sunfleet/report_store/report_store.hpp"

namespace sunfleet::inspection {

struct CoverageConfig {
  /// Coarsest ground resolution that counts, m/px: the thermographic tier of IEC TS 62446-3, the
  /// planner's default.
  double required_gsd_m = 0.03;
  /// How far inside the image edges a panel's corners must be, px.
  double margin_px = 2.0;
};

/// The panels of `field` the frame taken at `stamp_s` (s) from `pose` covered, with their ground
/// resolution (camera::panels_in_view: whole, and gsd ≤ required_gsd_m), in row then index order.
std::vector<report_store::PanelSighting> covered_panels(const field::Field& field,
                                                        const camera::Intrinsics& intrinsics,
                                                        const camera::Pose& pose, double stamp_s,
                                                        const CoverageConfig& config = {});

/// A mission's coverage of a field as the store has it.
struct Coverage {
  std::size_t panels = 0;                 ///< in the field
  std::vector<report_store::PanelSeen> seen;  ///< panels of the field seen, by panel
  std::vector<field::PanelId> missing;    ///< panels of the field not seen yet, by panel
  double fraction() const { return panels == 0 ? 1.0 : static_cast<double>(seen.size()) / panels; }
  bool complete() const { return missing.empty(); }
};

/// Reads the panels seen in `mission_id` from `store` and sets them against every panel of
/// `field`; a panel stored as seen that the field does not have is ignored.
Coverage mission_coverage(const report_store::ReportStore& store, std::string_view mission_id,
                          const field::Field& field);

}  // namespace sunfleet::inspection
