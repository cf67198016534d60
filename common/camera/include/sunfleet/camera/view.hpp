#pragma once
// Which panels a camera frame shows, and how sharply: what the renderer draws, what coverage
// counts and what the planner checks its capture points against.

#include <vector>

#include "sunfleet/camera/camera.hpp"
#include "sunfleet/field/field.hpp"

namespace sunfleet::camera {

struct PanelView {
  field::PanelId id;
  /// Every corner of the panel projects inside the image (at least `margin_px` from its edges).
  bool whole = false;
  /// Coarsest ground resolution over the panel's corners, m/px (camera::gsd).
  double gsd = 0.0;
};

/// The panels of `field` that appear in the image taken from `pose`, whole or in part, in
/// row then index order. Occlusion by other rows is not considered: from above, rows do not
/// hide each other's tops.
std::vector<PanelView> panels_in_view(const field::Field& field, const Intrinsics& intrinsics, const Pose& pose,
                                      double margin_px = 0.0);

}  // namespace sunfleet::camera
