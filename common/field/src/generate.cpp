#include "sunfleet/field/generate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <system_error>

#include "sunfleet/field/io.hpp"

namespace sunfleet::field {

namespace {

constexpr double kPanelWidth = 1.0;                        // m
constexpr double kPanelLength = 2.0;                       // m
constexpr double kTilt = 25.0 * std::numbers::pi / 180.0;  // rad
constexpr double kGap = 0.02;                              // m
constexpr double kHeight = 0.6;                            // m
constexpr double kRowPitch = 2.5 * kPanelLength;           // m
constexpr double kRoad = 6.0;                              // between columns of rows, m
constexpr double kFenceMargin = 15.0;                      // m
constexpr double kZoneOffset = 4.0;  // from the rows' east edge to the no-fly zone, m
constexpr double kZoneSide = 6.0;    // m
constexpr int kClearanceMm = 50;     // between anomalies on one panel
constexpr int kAttempts = 1000;      // panels tried for one anomaly before giving up

constexpr std::array<AnomalyClass, 4> kClasses{AnomalyClass::soiling, AnomalyClass::crack,
                                               AnomalyClass::bird, AnomalyClass::hot_spot};

/// Draws from the 64-bit Mersenne twister by arithmetic of its own: the standard
/// distributions differ between standard libraries, the engine's sequence does not.
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform integer in [lo, hi].
  int between(int lo, int hi) {
    return lo + static_cast<int>(uniform() * (static_cast<double>(hi) - lo + 1.0));
  }
  /// Uniform even integer in [lo, hi] (lo, hi even), so that half of it is whole.
  int even(int lo, int hi) { return 2 * between(lo / 2, hi / 2); }

 private:
  std::mt19937_64 engine_;
};

/// An anomaly's rectangle on its panel, in millimetres so the file holds exact decimals.
struct Footprint {
  Eigen::Vector2i centre;
  Eigen::Vector2i size;

  bool near(const Footprint& o) const {
    const Eigen::Vector2i reach = (size + o.size) / 2 + Eigen::Vector2i::Constant(kClearanceMm);
    return ((centre - o.centre).cwiseAbs().array() < reach.array()).all();
  }
};

/// Where and how large an anomaly of class `c` is on a panel of `panel` millimetres, drawn
/// as each kind occurs.
Footprint draw_footprint(AnomalyClass c, const Eigen::Vector2i& panel, Random& rng) {
  Footprint f;
  switch (c) {
    case AnomalyClass::soiling:
      // Sand and dust settle along the low edge.
      f.size = {rng.even(200, 600), rng.even(100, 300)};
      f.centre = {rng.between(f.size.x() / 2, panel.x() - f.size.x() / 2),
                  rng.between(f.size.y() / 2, std::max(f.size.y() / 2, panel.y() / 3))};
      return f;
    case AnomalyClass::crack: {
      const int length = rng.even(200, 500);
      constexpr int kWidth = 40;
      f.size =
          rng.uniform() < 0.5 ? Eigen::Vector2i(length, kWidth) : Eigen::Vector2i(kWidth, length);
      break;
    }
    case AnomalyClass::bird: {
      // Droppings and nest debris gather at an edge of the frame.
      const int side = rng.even(60, 200);
      f.size = {side, side};
      const int inset = side / 2 + rng.between(0, 50);
      // Edges 0 and 1 are the low and high v edges, 2 and 3 the start and end u edges.
      const int edge = rng.between(0, 3);
      const int across = edge < 2 ? 1 : 0;
      f.centre[across] = edge % 2 == 0 ? inset : panel[across] - inset;
      f.centre[1 - across] = rng.between(side / 2, panel[1 - across] - side / 2);
      return f;
    }
    case AnomalyClass::hot_spot:
    case AnomalyClass::other: {  // never drawn; shaped as the smallest kind if it were
      // About one cell (156 mm) of a crystalline module.
      const int side = rng.even(100, 200);
      f.size = {side, side};
      break;
    }
  }
  f.centre = {rng.between(f.size.x() / 2, panel.x() - f.size.x() / 2),
              rng.between(f.size.y() / 2, panel.y() - f.size.y() / 2)};
  return f;
}

Field layout(int rows, int panels_per_row) {
  const Row prototype{.origin = Eigen::Vector2d::Zero(),
                      .direction = 0.0,
                      .panels = panels_per_row,
                      .panel_width = kPanelWidth,
                      .panel_length = kPanelLength,
                      .tilt = kTilt,
                      .gap = kGap,
                      .height = kHeight};
  const double column_pitch = row_length(prototype) + kRoad;
  // As many columns as make the field about as wide as it is deep.
  const int columns =
      std::max(1, static_cast<int>(std::lround(std::sqrt(rows * kRowPitch / column_pitch))));
  const int per_column = (rows + columns - 1) / columns;

  Field f;
  f.wgs84_origin = Wgs84Origin{.lat = 31.95, .lon = 5.33, .alt = 140.0};  // near Ouargla
  Eigen::AlignedBox2d extent;
  for (int r = 0; r < rows; ++r) {
    Row row = prototype;
    row.origin = {(r / per_column) * column_pitch, (r % per_column) * kRowPitch};
    for (const auto& p : row_footprint(row)) extent.extend(p);
    f.rows.push_back(row);
  }
  // Whole metres for what a person reads off a map: the fence rounded outwards, the zone's
  // corner to the metre.
  const Eigen::Vector2d lo = (extent.min().array() - kFenceMargin).floor();
  const Eigen::Vector2d hi = (extent.max().array() + kFenceMargin).ceil();
  f.geofence = {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}};
  f.home = {extent.min().x(), extent.min().y() - kFenceMargin / 2.0, 0.0};
  const double x0 = std::ceil(extent.max().x() + kZoneOffset);
  const double y0 = std::round(extent.center().y() - kZoneSide / 2.0);
  f.no_fly_zones = {
      {{x0, y0}, {x0 + kZoneSide, y0}, {x0 + kZoneSide, y0 + kZoneSide}, {x0, y0 + kZoneSide}}};
  return f;
}

}  // namespace

GeneratedField generate(int rows, int panels_per_row, int anomalies, std::uint64_t seed) {
  if (rows < 1 || rows > 100000) {
    throw std::invalid_argument("generate: rows must be in [1, 100000], got " +
                                std::to_string(rows));
  }
  if (panels_per_row < 1 || panels_per_row > 10000) {
    throw std::invalid_argument("generate: panels per row must be in [1, 10000], got " +
                                std::to_string(panels_per_row));
  }
  if (anomalies < 0) {
    throw std::invalid_argument("generate: anomalies must be 0 or more, got " +
                                std::to_string(anomalies));
  }
  GeneratedField g{.field = layout(rows, panels_per_row), .truth = {}};
  g.field.name = "generated-" + std::to_string(rows) + "x" + std::to_string(panels_per_row) +
                 "-seed" + std::to_string(seed);
  g.truth.field = g.field.name;

  Random rng(seed);
  std::vector<AnomalyClass> classes;
  for (int i = 0; i < anomalies; ++i) {
    classes.push_back(i < static_cast<int>(kClasses.size()) ? kClasses[i]
                                                            : kClasses[rng.between(0, 3)]);
  }
  for (int i = anomalies - 1; i > 0; --i) std::swap(classes[i], classes[rng.between(0, i)]);

  const Eigen::Vector2i panel_mm(static_cast<int>(std::lround(kPanelWidth * 1000.0)),
                                 static_cast<int>(std::lround(kPanelLength * 1000.0)));
  const int digits = std::max(2, static_cast<int>(std::to_string(anomalies).size()));
  std::map<PanelId, std::vector<Footprint>> placed;
  for (int i = 0; i < anomalies; ++i) {
    bool done = false;
    for (int attempt = 0; attempt < kAttempts && !done; ++attempt) {
      const int k = rng.between(0, rows * panels_per_row - 1);
      const PanelId id{k / panels_per_row + 1, k % panels_per_row + 1};
      const Footprint f = draw_footprint(classes[i], panel_mm, rng);
      auto& here = placed[id];
      if (std::any_of(here.begin(), here.end(), [&](const Footprint& o) { return f.near(o); })) {
        continue;
      }
      here.push_back(f);
      std::string number = std::to_string(i + 1);
      number.insert(0, digits - number.size(), '0');
      g.truth.anomalies.push_back({.id = "a" + number,
                                   .anomaly_class = classes[i],
                                   .panel = id,
                                   .position = f.centre.cast<double>() / 1000.0,
                                   .size = f.size.cast<double>() / 1000.0,
                                   .severity = rng.between(20, 100) / 100.0});
      done = true;
    }
    if (!done) {
      throw std::runtime_error("generate: no room for anomaly " + std::to_string(i + 1) + " of " +
                               std::to_string(anomalies) + " on " +
                               std::to_string(rows * panels_per_row) +
                               " panels (they must not overlap)");
    }
  }
  return g;
}

void write_generated(const std::filesystem::path& dir, const GeneratedField& generated) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create the folder: " + ec.message());
  save_field(dir / "field.json", generated.field);
  save_truth(dir / "truth.json", generated.truth);
}

}  // namespace sunfleet::field
