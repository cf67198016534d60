#pragma once
// Synthetic fields: a realistic layout of a given size and a seeded set of anomalies.

#include <cstdint>
#include <filesystem>

#include "sunfleet/field/field.hpp"
#include "sunfleet/field/truth.hpp"

namespace sunfleet::field {

struct GeneratedField {
  Field field;
  Truth truth;
};

/// A field of `rows` rows of `panels_per_row` 1 m × 2 m panels (portrait, 25° tilt facing
/// south, 2 cm gaps, low edge 0.6 m up) at a 5 m row pitch (2.5 panel lengths: no row shades
/// the next for sun elevations above 15°), laid out in columns of rows 6 m apart so the field
/// is roughly square; row 1 starts at the origin, rows are numbered south to north, then
/// column by column eastwards. Around it a rectangular geofence at least 15 m out (rounded to
/// whole metres), home 7.5 m south of the south-west corner, one 6 m × 6 m no-fly zone (an
/// inverter station) at least 4 m east of the rows, and a nominal WGS84 origin in the Algerian
/// Sahara. The layout depends on the size only.
///
/// `anomalies` anomalies on random panels (seeded by `seed`): every one of SOILING, CRACK,
/// BIRD, HOT_SPOT at least once when anomalies ≥ 4, shaped as they occur (sand along the low
/// edge, thin cracks, bird droppings near an edge, cell-sized hot spots), at least 5 cm apart
/// on a panel, positions and sizes on a millimetre grid. The same arguments always give the
/// same field and truth, on every platform.
///
/// Throws std::invalid_argument for rows outside [1, 100000], panels_per_row outside
/// [1, 10000] or negative anomalies, std::runtime_error when the anomalies do not fit.
GeneratedField generate(int rows, int panels_per_row, int anomalies, std::uint64_t seed);

/// A closed interval a generated quantity is drawn from, uniformly.
struct Range {
  double lo = 0.0;
  double hi = 0.0;
};

/// How a family of generated fields varies: the seed family its fields are drawn from and the
/// looks of their anomalies. Two families with different salts never share a field; with
/// different looks, a detector tuned on one and scored on the other is scored on what it was
/// not tuned to.
struct Variety {
  std::uint64_t salt = 0;  ///< mixed into every seed of the family
  /// Each class's colour, RGB: a draw between two ends.
  Eigen::Vector3d sand_from, sand_to, crack_from, crack_to, dropping_from, dropping_to, nest_from, nest_to;
  Range sand_opacity;
  Range crack_width_m;
  /// Share of the anomalies of each hard case: at a panel's edge or corner; soiling across the
  /// gap to the next panel; a second anomaly of another class on top (a hot spot under a crack,
  /// a dropping on sand).
  double at_edge = 0.3;
  double crossing = 0.15;
  double overlapping = 0.2;
};

/// The family a detector is developed and tuned on.
Variety development_variety();
/// The held-out family: other seeds, other looks. Never tune on it.
Variety evaluation_variety();

/// As generate() for the layout, with the anomalies of every shape the truth format knows
/// (field::shapes_of), of any direction, at any place of a panel (edges and corners included),
/// soiling crossing to the next panel and anomalies on top of others of another class, as
/// `variety` says; sizes from 5 cm to a whole panel for cracks, hot spots from 3 to 40 °C, one
/// cell to a whole substring. Positions, sizes and looks on a millimetre (0.001 rad, 0.1 °C,
/// 1 grey level) grid; the same arguments give the same field on every platform. Throws as
/// generate().
GeneratedField generate_varied(int rows, int panels_per_row, int anomalies, std::uint64_t seed, const Variety& variety);

/// Writes dir/field.json and dir/truth.json, creating dir; throws std::runtime_error naming the
/// path on failure.
void write_generated(const std::filesystem::path& dir, const GeneratedField& generated);

}  // namespace sunfleet::field
