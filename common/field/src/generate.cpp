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
                                   .severity = rng.between(20, 100) / 100.0,
                                   .shape = Shape::unspecified,
                                   .angle = 0.0,
                                   .rise_c = 0.0,
                                   .look = {}});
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

namespace {

constexpr int kFrameMm = 35;      // the glass starts this far inside a panel's edge
constexpr int kCellUMm = 155;     // a cell of a 6 × 12 module, along u
constexpr int kCellVMm = 160;     // and along v

/// An anomaly being placed: class, shape and look besides its millimetre rectangle.
struct Placed {
  AnomalyClass anomaly_class = AnomalyClass::other;
  Shape shape = Shape::unspecified;
  Footprint f;
  int angle_mrad = 0;
  int rise_dc = 0;  ///< 0.1 °C
  Look look;
};

int rounded(double x) { return static_cast<int>(std::lround(x)); }

/// Log-uniform integer in [lo, hi]: small and large equally likely per octave.
int log_between(Random& rng, int lo, int hi) {
  return rounded(std::exp(std::log(lo) + rng.uniform() * (std::log(hi) - std::log(lo))));
}

Eigen::Vector3d lerp_colour(const Eigen::Vector3d& a, const Eigen::Vector3d& b, Random& rng) {
  return (a + rng.uniform() * (b - a)).array().round().matrix();
}

double in_range(const Range& r, Random& rng, double grid) {
  return std::round((r.lo + rng.uniform() * (r.hi - r.lo)) / grid) * grid;
}

/// The rectangle around a line of `length` mm at `angle` rad, `thick` mm wide.
Eigen::Vector2i line_box(int length, double angle, int thick) {
  return {std::max(thick, rounded(std::abs(length * std::cos(angle))) + thick),
          std::max(thick, rounded(std::abs(length * std::sin(angle))) + thick)};
}

/// Centre drawn so the rectangle of `size` lies on the glass of a `panel` mm panel: anywhere,
/// or against one of its glass edges or corners.
Eigen::Vector2i place_on_glass(const Eigen::Vector2i& size, const Eigen::Vector2i& panel, bool at_edge, Random& rng) {
  const Eigen::Vector2i lo = Eigen::Vector2i::Constant(kFrameMm) + size / 2;
  const Eigen::Vector2i hi = (panel - Eigen::Vector2i::Constant(kFrameMm) - size / 2).cwiseMax(lo);
  Eigen::Vector2i c(rng.between(lo.x(), hi.x()), rng.between(lo.y(), hi.y()));
  if (!at_edge) return c;
  const int where = rng.between(0, 7);  // 0-3 an edge, 4-7 a corner
  const bool low_u = where == 0 || where == 4 || where == 6, high_u = where == 1 || where == 5 || where == 7;
  const bool low_v = where == 2 || where == 4 || where == 5, high_v = where == 3 || where == 6 || where == 7;
  if (low_u) c.x() = lo.x();
  if (high_u) c.x() = hi.x();
  if (low_v) c.y() = lo.y();
  if (high_v) c.y() = hi.y();
  return c;
}

/// A drift of sand against one panel edge, covering at most one corner of the glass.
Footprint drift(const Eigen::Vector2i& panel, Random& rng) {
  Footprint f;
  const double pick = rng.uniform();
  const int edge = pick < 0.6 ? 0 : pick < 0.7 ? 1 : pick < 0.85 ? 2 : 3;  // low v, high v, start u, end u
  const int along = edge < 2 ? 0 : 1;
  const int length = rng.even(rounded(0.2 * panel[along]), rounded(0.8 * panel[along]));
  // As deep on the glass as the frame is wide, at least: sand against the frame's lip.
  const int depth = rng.even(kFrameMm + 60, kFrameMm + 250);
  f.size[along] = length;
  f.size[1 - along] = depth;
  f.centre[1 - along] = edge % 2 == 0 ? depth / 2 : panel[1 - along] - depth / 2;
  const int corner = rng.between(0, 2);  // from the start corner, the end corner, or between
  f.centre[along] = corner == 0   ? length / 2
                    : corner == 1 ? panel[along] - length / 2
                                  : rng.between(length / 2 + kFrameMm, std::max(length / 2 + kFrameMm, panel[along] - length / 2 - kFrameMm));
  return f;
}

/// One anomaly of class `c`, of a shape of that class, anywhere on a panel.
Placed draw_varied(AnomalyClass c, const Eigen::Vector2i& panel, const Variety& v, Random& rng) {
  Placed p;
  p.anomaly_class = c;
  const auto shapes = shapes_of(c);
  p.shape = shapes[static_cast<std::size_t>(rng.between(0, static_cast<int>(shapes.size()) - 1))];
  const bool at_edge = rng.uniform() < v.at_edge;
  const Eigen::Vector2i glass = panel - Eigen::Vector2i::Constant(2 * kFrameMm);
  Footprint& f = p.f;
  switch (p.shape) {
    case Shape::line: {
      const double angle = rng.uniform() * std::numbers::pi;
      p.angle_mrad = rounded(angle * 1000.0);
      const int length = log_between(rng, 50, 900);
      f.size = line_box(length, angle, 20).cwiseMin(glass);
      break;
    }
    case Shape::branching:
      p.angle_mrad = rounded(rng.uniform() * std::numbers::pi * 1000.0);
      f.size = {rng.even(100, 600), rng.even(100, 700)};
      break;
    case Shape::star: {
      const int side = rng.even(80, 400);
      f.size = {side, rng.even(side * 4 / 5, side * 6 / 5)};
      break;
    }
    case Shape::shattered:
      if (rng.uniform() < 0.1) {
        f.size = glass;  // the whole module's glass
      } else {
        const int side = log_between(rng, 60, glass.x());
        f.size = {side, std::clamp(rounded(side * (0.7 + 1.4 * rng.uniform())), 60, glass.y())};
      }
      break;
    case Shape::dropping: {
      const int side = log_between(rng, 40, 250);
      f.size = {side, std::max(30, rounded(side * (0.8 + 0.45 * rng.uniform())))};
      break;
    }
    case Shape::nest: {
      const int side = rng.even(150, 450);
      f.size = {side, rng.even(side * 4 / 5, side * 6 / 5)};
      break;
    }
    case Shape::blob:
      f.size = {rng.even(80, 600), rng.even(80, 600)};
      break;
    case Shape::streak: {
      // Run-off flows down the slope, give or take.
      const double angle = 0.5 * std::numbers::pi + (rng.uniform() - 0.5) * 0.8;
      p.angle_mrad = rounded(angle * 1000.0);
      const int length = rng.even(200, 1000);
      f.size = line_box(length, angle, rounded(0.22 * length)).cwiseMin(glass);
      break;
    }
    case Shape::drift:
      f = drift(panel, rng);
      break;
    case Shape::cell:
      f.size = {kCellUMm * rng.between(1, 3), kCellVMm * rng.between(1, 2)};
      p.rise_dc = rounded(10.0 * (3.0 + 37.0 * rng.uniform()));
      break;
    case Shape::substring:
      // A bypass diode conducting: a third of the module, evenly and mildly warm.
      f.size = {2 * kCellUMm, glass.y()};
      p.rise_dc = rounded(10.0 * (3.0 + 7.0 * rng.uniform()));
      break;
    case Shape::unspecified:
      break;
  }
  if (p.shape == Shape::cell || p.shape == Shape::substring) {
    // On the cell grid.
    const int cells_u = (glass.x() - f.size.x()) / kCellUMm, cells_v = (glass.y() - f.size.y()) / kCellVMm;
    int i = rng.between(0, std::max(0, cells_u)), j = rng.between(0, std::max(0, cells_v));
    if (at_edge) {
      i = rng.uniform() < 0.5 ? 0 : std::max(0, cells_u);
      j = rng.uniform() < 0.5 ? 0 : std::max(0, cells_v);
    }
    f.centre = {kFrameMm + i * kCellUMm + f.size.x() / 2, kFrameMm + j * kCellVMm + f.size.y() / 2};
  } else if (p.shape != Shape::drift) {
    f.centre = place_on_glass(f.size, panel, at_edge, rng);
  }
  switch (c) {
    case AnomalyClass::soiling:
      p.look.colour = lerp_colour(v.sand_from, v.sand_to, rng);
      p.look.opacity = in_range(v.sand_opacity, rng, 0.01);
      break;
    case AnomalyClass::crack:
      p.look.colour = lerp_colour(v.crack_from, v.crack_to, rng);
      p.look.line_width_m = in_range(v.crack_width_m, rng, 0.001);
      break;
    case AnomalyClass::bird:
      p.look.colour = p.shape == Shape::nest ? lerp_colour(v.nest_from, v.nest_to, rng)
                                             : lerp_colour(v.dropping_from, v.dropping_to, rng);
      break;
    default:
      break;
  }
  return p;
}

/// What lies on top of `base`: a hot spot of one cell under a crack, a dropping on sand.
Placed on_top(const Placed& base, const Eigen::Vector2i& panel, const Variety& v, Random& rng) {
  if (base.anomaly_class == AnomalyClass::crack) {
    Placed p;
    p.anomaly_class = AnomalyClass::hot_spot;
    p.shape = Shape::cell;
    p.f.size = {kCellUMm, kCellVMm};
    const Eigen::Vector2i lo = Eigen::Vector2i::Constant(kFrameMm) + p.f.size / 2;
    const Eigen::Vector2i hi = panel - Eigen::Vector2i::Constant(kFrameMm) - p.f.size / 2;
    p.f.centre = base.f.centre.cwiseMax(lo).cwiseMin(hi);
    p.rise_dc = rounded(10.0 * (5.0 + 35.0 * rng.uniform()));
    return p;
  }
  Placed p;
  p.anomaly_class = AnomalyClass::bird;
  p.shape = Shape::dropping;
  const int side = rng.even(40, std::max(40, std::min(140, base.f.size.minCoeff() / 2)));
  p.f.size = {side, side};
  const Eigen::Vector2i reach = ((base.f.size - p.f.size) / 2).cwiseMax(0);
  p.f.centre = {base.f.centre.x() + rng.between(-reach.x(), reach.x()) / 2,
                base.f.centre.y() + rng.between(-reach.y(), reach.y()) / 2};
  const Eigen::Vector2i lo = Eigen::Vector2i::Constant(kFrameMm) + p.f.size / 2;
  const Eigen::Vector2i hi = panel - Eigen::Vector2i::Constant(kFrameMm) - p.f.size / 2;
  p.f.centre = p.f.centre.cwiseMax(lo).cwiseMin(hi);
  p.look.colour = lerp_colour(v.dropping_from, v.dropping_to, rng);
  return p;
}

}  // namespace

Variety development_variety() {
  return {.salt = 0x6465766cULL,  // "devl"
          .sand_from = {225, 175, 95},
          .sand_to = {195, 145, 80},
          .crack_from = {220, 225, 230},
          .crack_to = {245, 245, 245},
          .dropping_from = {235, 238, 232},
          .dropping_to = {252, 252, 248},
          .nest_from = {100, 70, 40},
          .nest_to = {80, 55, 30},
          .sand_opacity = {0.55, 0.95},
          .crack_width_m = {0.008, 0.014}};
}

Variety evaluation_variety() {
  return {.salt = 0x6576616cULL,  // "eval"
          .sand_from = {205, 168, 112},
          .sand_to = {232, 150, 62},
          .crack_from = {205, 215, 228},
          .crack_to = {238, 242, 252},
          .dropping_from = {232, 226, 206},
          .dropping_to = {246, 246, 240},
          .nest_from = {122, 86, 52},
          .nest_to = {70, 50, 36},
          .sand_opacity = {0.5, 1.0},
          .crack_width_m = {0.006, 0.018}};
}

GeneratedField generate_varied(int rows, int panels_per_row, int anomalies, std::uint64_t seed, const Variety& variety) {
  GeneratedField g = generate(rows, panels_per_row, 0, seed);
  const std::string family = variety.salt == evaluation_variety().salt ? "eval" : variety.salt == development_variety().salt ? "dev" : "varied";
  g.field.name += "-" + family;
  g.truth.field = g.field.name;
  Random rng(seed ^ (variety.salt * 0x9e3779b97f4a7c15ULL));
  std::vector<AnomalyClass> classes;
  for (int i = 0; i < anomalies; ++i) {
    classes.push_back(i < static_cast<int>(kClasses.size()) ? kClasses[i] : kClasses[rng.between(0, 3)]);
  }
  for (int i = anomalies - 1; i > 0; --i) std::swap(classes[i], classes[rng.between(0, i)]);

  const Eigen::Vector2i panel_mm(1000, 2000);
  const int pitch_mm = panel_mm.x() + rounded(kGap * 1000.0);
  const int digits = std::max(2, static_cast<int>(std::to_string(anomalies).size()));
  // Each panel's anomalies in its own millimetres, with their class.
  std::map<PanelId, std::vector<std::pair<Footprint, AnomalyClass>>> placed;
  const auto parts = [&](PanelId id, const Footprint& f) {
    std::vector<std::pair<PanelId, Footprint>> out;
    for (int k = -1; k <= 1; ++k) {
      const int index = id.index + k;
      if (index < 1 || index > panels_per_row) continue;
      const int lo = f.centre.x() - f.size.x() / 2 - k * pitch_mm, hi = f.centre.x() + f.size.x() / 2 - k * pitch_mm;
      if (std::min(hi, panel_mm.x()) <= std::max(lo, 0)) continue;
      out.push_back({{id.row, index}, {{f.centre.x() - k * pitch_mm, f.centre.y()}, f.size}});
    }
    return out;
  };
  const auto free = [&](PanelId id, const Footprint& f) {
    for (const auto& part : parts(id, f)) {
      const auto& here = placed[part.first];
      const auto& pf = part.second;  // a plain reference: clang 14 lambdas cannot capture bindings
      if (std::any_of(here.begin(), here.end(), [&](const auto& o) { return pf.near(o.first); })) return false;
    }
    return true;
  };
  int made = 0;
  const auto add = [&](PanelId id, const Placed& p) {
    for (const auto& [pid, pf] : parts(id, p.f)) placed[pid].emplace_back(pf, p.anomaly_class);
    std::string number = std::to_string(++made);
    number.insert(0, static_cast<std::size_t>(std::max(0, digits - static_cast<int>(number.size()))), '0');
    g.truth.anomalies.push_back({.id = "a" + number,
                                 .anomaly_class = p.anomaly_class,
                                 .panel = id,
                                 .position = p.f.centre.cast<double>() / 1000.0,
                                 .size = p.f.size.cast<double>() / 1000.0,
                                 .severity = rng.between(20, 100) / 100.0,
                                 .shape = p.shape,
                                 .angle = p.angle_mrad / 1000.0,
                                 .rise_c = p.rise_dc / 10.0,
                                 .look = p.look});
  };
  for (int i = 0; made < anomalies; ++i) {
    const AnomalyClass c = classes[static_cast<std::size_t>(std::min(i, anomalies - 1))];
    bool done = false;
    for (int attempt = 0; attempt < kAttempts && !done; ++attempt) {
      const int k = rng.between(0, rows * panels_per_row - 1);
      const PanelId id{k / panels_per_row + 1, k % panels_per_row + 1};
      Placed p = draw_varied(c, panel_mm, variety, rng);
      if (c == AnomalyClass::soiling && id.index < panels_per_row && rng.uniform() < variety.crossing) {
        // Over the gap to the next panel: half on each, give or take.
        p.shape = rng.uniform() < 0.5 ? Shape::drift : Shape::blob;
        // A drift as deep on the glass as one against a single panel: one shallower than 6 cm
        // past the frame's lip is a pixel or two of tint at 3 cm/px, not a finding.
        p.f.size = {rng.even(160, 500), p.shape == Shape::drift ? rng.even(kFrameMm + 60, kFrameMm + 250) : rng.even(100, 400)};
        p.f.centre.x() = panel_mm.x() + (pitch_mm - panel_mm.x()) / 2 + rng.between(-p.f.size.x() / 4, p.f.size.x() / 4);
        p.f.centre.y() = p.shape == Shape::drift ? p.f.size.y() / 2
                                                  : rng.between(kFrameMm + p.f.size.y() / 2, panel_mm.y() - kFrameMm - p.f.size.y() / 2);
      }
      if (!free(id, p.f)) continue;
      add(id, p);
      done = true;
      if (made < anomalies && (c == AnomalyClass::crack || c == AnomalyClass::soiling) && p.f.size.minCoeff() >= 80 &&
          rng.uniform() < variety.overlapping) {
        const Placed top = on_top(p, panel_mm, variety, rng);
        // Clear of everything but what it lies on.
        auto& here = placed[id];
        const auto base = here.back();
        here.pop_back();
        const bool fits = free(id, top.f);
        here.push_back(base);
        if (fits) add(id, top);
      }
    }
    if (!done) {
      throw std::runtime_error("generate: no room for anomaly " + std::to_string(made + 1) + " of " +
                               std::to_string(anomalies) + " on " + std::to_string(rows * panels_per_row) + " panels");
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
