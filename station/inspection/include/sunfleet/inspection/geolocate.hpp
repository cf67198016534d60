#pragma once
// Where on the field a pixel of a camera frame lies: the ray through the pixel, from the capture
// pose, cast onto the tilted panels. Pure.

#include <Eigen/Core>
#include <optional>

#include "sunfleet/camera/camera.hpp"
#include "sunfleet/field/field.hpp"
#include "sunfleet/field/index.hpp"

namespace sunfleet::inspection {

/// The panel first hit by the ray through `pixel` (px) of the image taken from `pose` with
/// `intrinsics`, with the hit's panel coordinates (m) and field point (m); nullopt when the ray
/// meets no panel (ground, gaps, aisles, sky).
std::optional<field::PanelHit> geolocate(const field::FieldIndex& index, const camera::Intrinsics& intrinsics,
                                         const camera::Pose& pose, const Eigen::Vector2d& pixel);

/// Panel coordinates (m) where the ray through `pixel` meets the plane of `panel`, on the panel
/// or beyond its edges; nullopt when the ray does not meet the plane in front of the camera.
std::optional<Eigen::Vector2d> on_panel_plane(const field::Panel& panel, const camera::Intrinsics& intrinsics,
                                              const camera::Pose& pose, const Eigen::Vector2d& pixel);

}  // namespace sunfleet::inspection
