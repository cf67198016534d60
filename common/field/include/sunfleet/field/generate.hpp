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

/// Writes dir/field.json and dir/truth.json, creating dir; throws std::runtime_error naming the
/// path on failure.
void write_generated(const std::filesystem::path& dir, const GeneratedField& generated);

}  // namespace sunfleet::field
