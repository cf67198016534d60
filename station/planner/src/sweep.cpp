#include "sunfleet/planner/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <tuple>

#include <fmt/format.h>

#include <sunfleet/bounded_json/message.hpp>

#include "sunfleet/field/polygon.hpp"
#include "sunfleet/flight/params.hpp"
#include "sunfleet/route/route.hpp"

namespace sunfleet::planner {

namespace {

/// Step of the searches over camera offsets, m: a few pixels at inspection heights.
constexpr double kSearchStep = 0.02;

using bounded_json::num;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("sweep request: " + what);
}

void check(const SweepRequest& r) {
  if (const auto bad = camera::problem(r.camera)) require(false, "camera " + *bad);
  require(std::isfinite(r.gsd_m_per_px) && r.gsd_m_per_px > 0.0,
          "gsd_m_per_px must be positive, got " + num(r.gsd_m_per_px));
  if (r.height_m) {
    require(std::isfinite(*r.height_m) && *r.height_m > 0.0,
            "height_m must be positive, got " + num(*r.height_m));
  }
  require(std::isfinite(r.gsd_height_factor) && r.gsd_height_factor > 0.0 && r.gsd_height_factor <= 1.0,
          "gsd_height_factor must be in (0, 1], got " + num(r.gsd_height_factor));
  require(r.forward_overlap >= 0.0 && r.forward_overlap < 1.0,
          "forward_overlap must be in [0, 1), got " + num(r.forward_overlap));
  require(r.side_overlap >= 0.0 && r.side_overlap < 1.0,
          "side_overlap must be in [0, 1), got " + num(r.side_overlap));
  require(std::isfinite(r.margin_px) && r.margin_px >= 0.0,
          "margin_px must not be negative, got " + num(r.margin_px));
  require(std::isfinite(r.speed_mps) && r.speed_mps > 0.0 && r.speed_mps <= r.limits.max_speed,
          "speed_mps must be in (0, " + num(r.limits.max_speed) + "] m/s, got " + num(r.speed_mps));
  require(std::isfinite(r.limits.max_acceleration) && r.limits.max_acceleration > 0.0,
          "limits.max_acceleration must be positive, got " + num(r.limits.max_acceleration));
}

/// Rows that one set of lines can sweep: same direction, panel geometry and extent along the
/// row axis, told apart only by their offset across it.
using BlockKey = std::tuple<long long, long long, long long, long long, long long, long long, long long, int>;

long long mm(double v) { return std::llround(v * 1e3); }
long long micro(double v) { return std::llround(v * 1e6); }

struct Block {
  field::Row shape;                                  ///< one of its rows
  Eigen::Vector2d axis, left;                        ///< unit, ground
  double along_start = 0.0;                          ///< of the rows' origins on the axis, m
  std::vector<std::pair<double, std::size_t>> rows;  ///< (offset across, row index), sorted
  std::vector<std::size_t> lines;                    ///< into the unordered line list
};

/// What one camera position over a block shows, the geometry fixed per block.
class BlockView {
 public:
  BlockView(const Block& block, const SweepRequest& request, double height)
      : request_(request), panel_(field::make_panel(block.shape, 1, 1)) {
    axis_ = block.axis;
    left_ = block.left;
    const Eigen::Vector3d centre = panel_.point({0.5 * panel_.width, 0.5 * panel_.length});
    centre_along_ = (centre.head<2>() - block.shape.origin).dot(axis_);
    centre_z_ = centre.z();
    origin_ = block.shape.origin;
    height_ = height;
    yaw_ = block.shape.direction;
    margin_x_ = std::max(request.margin_px, 0.5 * request.side_overlap * request.camera.width);
  }

  /// The camera `along` m past the panel's centre and `across` m left of the row's origin line.
  camera::Pose pose(double along, double across, double pitch) const {
    const Eigen::Vector2d xy = origin_ + (centre_along_ + along) * axis_ + across * left_;
    return camera::mount_pose(request_.mount, {xy.x(), xy.y(), centre_z_ + height_}, {0.0, pitch, yaw_});
  }
  bool ok(double along, double across, double pitch) const {
    return shows(request_.camera, pose(along, across, pitch), panel_, request_.gsd_m_per_px, margin_x_,
                 request_.margin_px);
  }
  bool ok_all(const std::vector<double>& alongs, double across, const std::vector<double>& pitches) const {
    for (const double a : alongs) {
      for (const double p : pitches) {
        if (!ok(a, across, p)) return false;
      }
    }
    return true;
  }
  double worst_gsd(const std::vector<double>& alongs, double across,
                   const std::vector<double>& pitches) const {
    double worst = 0.0;
    for (const double a : alongs) {
      for (const double p : pitches) {
        const camera::Pose pz = pose(a, across, p);
        for (const Eigen::Vector3d& c : panel_.corners()) {
          worst = std::max(worst, camera::gsd(request_.camera, pz, c, panel_.plane().normal));
        }
      }
    }
    return worst;
  }
  /// Level footprint on the panels' plane, m: along and across the rows.
  Eigen::Vector2d footprint() const {
    const auto corners = camera::footprint(request_.camera, pose(0.0, 0.0, 0.0), panel_.plane());
    if (!corners) return Eigen::Vector2d::Zero();
    double a0 = INFINITY, a1 = -INFINITY, c0 = INFINITY, c1 = -INFINITY;
    for (const Eigen::Vector3d& p : *corners) {
      a0 = std::min(a0, p.head<2>().dot(axis_));
      a1 = std::max(a1, p.head<2>().dot(axis_));
      c0 = std::min(c0, p.head<2>().dot(left_));
      c1 = std::max(c1, p.head<2>().dot(left_));
    }
    return {a1 - a0, c1 - c0};
  }
  /// Across offsets (m, from the row's origin line) whose camera shows the panel for every along
  /// offset and pitch given: the widest interval of the scan, or nullopt.
  std::optional<std::pair<double, double>> across_interval(const std::vector<double>& alongs,
                                                           const std::vector<double>& pitches,
                                                           double reach) const {
    std::optional<std::pair<double, double>> best, run;
    const int steps = static_cast<int>(std::ceil(2.0 * reach / kSearchStep));
    for (int k = 0; k <= steps; ++k) {
      const double r = -reach + k * kSearchStep;
      if (ok_all(alongs, r, pitches)) {
        if (!run) run = std::pair{r, r};
        run->second = r;
        if (!best || run->second - run->first > best->second - best->first) best = run;
      } else {
        run.reset();
      }
    }
    return best;
  }
  double centre_z() const { return centre_z_; }
  double centre_along() const { return centre_along_; }
  const field::Panel& panel() const { return panel_; }

 private:
  const SweepRequest& request_;
  field::Panel panel_;
  Eigen::Vector2d axis_, left_, origin_;
  double centre_along_ = 0.0, centre_z_ = 0.0, height_ = 0.0, yaw_ = 0.0, margin_x_ = 0.0;
};

std::vector<Block> blocks_of(const field::Field& f) {
  std::map<BlockKey, Block> by_key;
  for (std::size_t i = 0; i < f.rows.size(); ++i) {
    const field::Row& row = f.rows[i];
    const Eigen::Vector2d axis(std::cos(row.direction), std::sin(row.direction));
    const Eigen::Vector2d left(-axis.y(), axis.x());
    const double along = row.origin.dot(axis);
    const BlockKey key{micro(flight::wrap_angle(row.direction)),
                       mm(row.panel_width),
                       mm(row.panel_length),
                       micro(row.tilt),
                       mm(row.gap),
                       mm(row.height),
                       mm(along),
                       row.panels};
    Block& b = by_key[key];
    if (b.rows.empty()) {
      b.shape = row;
      b.axis = axis;
      b.left = left;
      b.along_start = along;
    }
    b.rows.emplace_back(row.origin.dot(left), i);
  }
  std::vector<Block> out;
  out.reserve(by_key.size());
  for (auto& [key, b] : by_key) {
    std::sort(b.rows.begin(), b.rows.end());
    out.push_back(std::move(b));
  }
  return out;
}

/// The pitches the legs fly with: level, and with a fixed camera the pitch of the vehicle's
/// full acceleration either way.
std::vector<double> pitches_for(const SweepRequest& request) {
  const double max_pitch = request.mount == camera::MountKind::fixed
                               ? std::atan(request.limits.max_acceleration / flight::Params{}.gravity)
                               : 0.0;
  return max_pitch > 0.0 ? std::vector<double>{0.0, max_pitch, -max_pitch} : std::vector<double>{0.0};
}

/// How one panel shape is swept: the capture spacing along the rows, the camera offsets across
/// them that show the panel whole, and the coarsest resolution there.
struct Fit {
  double spacing;
  std::pair<double, double> across;
  double worst_gsd;
};

Fit fit_shape(const BlockView& view, const Block& block, const std::string& row_name, double height,
              const SweepRequest& request, const std::vector<double>& pitches) {
  const Eigen::Vector2d foot = view.footprint();
  const double reach = foot.y() + block.shape.panel_length;
  const auto centred = view.across_interval({0.0}, {0.0}, reach);
  if (!centred || foot.x() <= 0.0) {
    throw std::invalid_argument("no camera position at " + num(height) + " m above the panels shows a whole panel of row " +
                                row_name + " at " + num(request.gsd_m_per_px) + " m/px");
  }
  const double centre_across = 0.5 * (centred->first + centred->second);
  // How far along the row the camera may be from a panel's centre and still show it, for every
  // pitch the legs fly with.
  double along_max = 0.0;
  while (along_max + kSearchStep < foot.x() &&
         view.ok_all({along_max + kSearchStep, -along_max - kSearchStep}, centre_across, pitches)) {
    along_max += kSearchStep;
  }
  if (along_max <= 0.0) {
    throw std::invalid_argument("at " + num(height) + " m above the panels of row " + row_name +
                                " the drone's pitch leaves no room along the row: fly higher or slower-accelerating");
  }
  // Half the room goes to the spacing, half stays for the offsets across.
  const double spacing = std::min(foot.x() * (1.0 - request.forward_overlap), along_max);
  const std::vector<double> alongs{-0.5 * spacing, 0.0, 0.5 * spacing};
  const auto across = view.across_interval(alongs, pitches, reach);
  if (!across) {
    throw std::invalid_argument("no line at " + num(height) + " m above the panels of row " + row_name +
                                " shows them whole at " + num(request.gsd_m_per_px) + " m/px");
  }
  return {spacing, *across,
          std::max(view.worst_gsd(alongs, across->first, pitches), view.worst_gsd(alongs, across->second, pitches))};
}

/// The sweep's height and resolution at the image centre, from the first block's tilt: blocks
/// of other tilts get the same camera height, and their own lines.
Sweep sweep_heading(const Block& first, const SweepRequest& request, std::size_t blocks) {
  Sweep sweep;
  sweep.blocks = blocks;
  const field::Plane plane = field::row_plane(first.shape);
  sweep.height_m = request.height_m.value_or(
      request.gsd_height_factor * camera::range_for_gsd(request.camera, request.gsd_m_per_px, plane.normal));
  sweep.gsd_centre_m_per_px =
      sweep.height_m / (std::min(request.camera.fx, request.camera.fy) * std::abs(plane.normal.z()));
  sweep.capture_spacing_m = INFINITY;
  sweep.speed_mps = request.speed_mps;
  return sweep;
}

/// The lines of block `index` at altitude `z`, each over as many neighbouring rows as the
/// offsets across allow, appended to `lines` (their indices kept in the block).
void block_lines(Block& block, std::size_t index, const BlockView& view, const Fit& fit, double z,
                 std::vector<SweepLine>& lines) {
  const double depth = block.shape.panel_length * std::cos(block.shape.tilt);
  const double first_along = block.along_start + view.centre_along();
  const double last_along = first_along + (block.shape.panels - 1) * field::panel_pitch(block.shape);
  const double width = fit.across.second - fit.across.first;
  for (std::size_t first = 0; first < block.rows.size();) {
    std::size_t last = first;
    while (last + 1 < block.rows.size() && block.rows[last + 1].first - block.rows[first].first <= width) ++last;
    const double first_offset = block.rows[first].first, last_offset = block.rows[last].first;
    const double lo = last_offset + fit.across.first, hi = first_offset + fit.across.second;
    // Over the rows themselves where the interval allows: a line over panels stays inside the
    // fence as the panels do (no-fly zones are kept clear of afterwards, avoid_zones).
    const double over_lo = std::max(lo, first_offset), over_hi = std::min(hi, last_offset + depth);
    const double across = over_lo <= over_hi ? 0.5 * (over_lo + over_hi) : 0.5 * (lo + hi);
    SweepLine line;
    line.block = index;
    line.yaw = block.shape.direction;
    for (std::size_t k = first; k <= last; ++k) line.rows.push_back({block.rows[k].second, 1, block.shape.panels});
    const Eigen::Vector2d start = first_along * block.axis + across * block.left;
    const Eigen::Vector2d end = last_along * block.axis + across * block.left;
    line.start = {start.x(), start.y(), z};
    line.end = {end.x(), end.y(), z};
    block.lines.push_back(lines.size());
    lines.push_back(std::move(line));
    first = last + 1;
  }
}

/// The blocks chained nearest first from `home`; each is entered at the nearest of its four
/// corners (first or last line, either end) and swept line by line, alternating.
std::vector<SweepLine> chain_blocks(const std::vector<Block>& blocks, const std::vector<SweepLine>& unordered,
                                    const Eigen::Vector2d& home) {
  std::vector<bool> done(blocks.size(), false);
  Eigen::Vector2d at = home;
  std::vector<SweepLine> chained;
  chained.reserve(unordered.size());
  for (std::size_t n = 0; n < blocks.size(); ++n) {
    double best = INFINITY;
    std::size_t best_block = 0;
    bool from_last = false, reversed = false;
    for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
      if (done[bi]) continue;
      const SweepLine& first = unordered[blocks[bi].lines.front()];
      const SweepLine& last = unordered[blocks[bi].lines.back()];
      const std::tuple<const SweepLine*, bool, bool> corners[] = {
          {&first, false, false}, {&first, false, true}, {&last, true, false}, {&last, true, true}};
      for (const auto& [line, use_last, flip] : corners) {
        const double distance = ((flip ? line->end : line->start).head<2>() - at).norm();
        if (distance < best) {
          best = distance;
          best_block = bi;
          from_last = use_last;
          reversed = flip;
        }
      }
    }
    done[best_block] = true;
    std::vector<std::size_t> order = blocks[best_block].lines;
    if (from_last) std::reverse(order.begin(), order.end());
    for (const std::size_t li : order) {
      SweepLine line = unordered[li];
      if (reversed) std::swap(line.start, line.end);
      reversed = !reversed;
      at = line.end.head<2>();
      chained.push_back(std::move(line));
    }
  }
  return chained;
}

/// The panels along a line whose rows span the same panels (as every line plan_sweep makes and
/// every piece of one): where the camera is over each, and pieces of it.
class Along {
 public:
  explicit Along(const SweepLine& line)
      : line_(line), first_(line.rows.front().first), last_(line.rows.front().last) {
    // Panel `first` lies at the line's start when the line is flown along the rows' direction.
    const Eigen::Vector2d axis(std::cos(line.yaw), std::sin(line.yaw));
    forward_ = (line.end - line.start).head<2>().dot(axis) >= 0.0;
  }
  int count() const { return last_ - first_ + 1; }
  /// The panel index `k` panels from the line's start, in flying order.
  int panel(int k) const { return forward_ ? first_ + k : last_ - k; }
  /// The camera over panel `panel`'s centre, m.
  Eigen::Vector3d at(int panel) const {
    if (count() == 1) return line_.start;
    const double from_start = forward_ ? panel - first_ : last_ - panel;
    return line_.start + from_start / (count() - 1) * (line_.end - line_.start);
  }
  /// The line over panels a..b (flown from a to b).
  SweepLine piece(int a, int b) const {
    SweepLine piece = line_;
    for (RowSpan& r : piece.rows) {
      r.first = std::min(a, b);
      r.last = std::max(a, b);
    }
    piece.start = at(a);
    piece.end = at(b);
    return piece;
  }

 private:
  const SweepLine& line_;
  int first_, last_;
  bool forward_ = true;
};

/// Shortest distance from the segment a–b to the polygon's boundary, m.
double boundary_distance(const field::Polygon& poly, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); };
  const auto to_segment = [](const Eigen::Vector2d& p, const Eigen::Vector2d& s0, const Eigen::Vector2d& s1) {
    const Eigen::Vector2d d = s1 - s0;
    const double len2 = d.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - s0).dot(d) / len2, 0.0, 1.0) : 0.0;
    return (s0 + t * d - p).norm();
  };
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& c = poly[i];
    const Eigen::Vector2d& d = poly[(i + 1) % poly.size()];
    const double o1 = cross(b - a, c - a), o2 = cross(b - a, d - a);
    const double o3 = cross(d - c, a - c), o4 = cross(d - c, b - c);
    const bool collinear = o1 == 0.0 && o2 == 0.0;
    if (!collinear && o1 * o2 <= 0.0 && o3 * o4 <= 0.0) return 0.0;
    best = std::min({best, to_segment(a, c, d), to_segment(b, c, d), to_segment(c, a, b), to_segment(d, a, b)});
  }
  return best;
}

/// The first no-fly zone the segment a–b enters or passes within kZoneClearance of.
std::optional<std::size_t> zone_near(const field::Field& f, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  for (std::size_t z = 0; z < f.no_fly_zones.size(); ++z) {
    const field::Polygon& zone = f.no_fly_zones[z];
    if (route::segment_enters(zone, a, b) || boundary_distance(zone, a, b) < kZoneClearance) return z;
  }
  return std::nullopt;
}

/// Whether a camera may fly the segment a–b: inside the fence and clear of every zone, both by
/// kZoneClearance.
bool may_fly(const field::Field& f, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  if (!f.geofence.empty() &&
      (!route::segment_within(f.geofence, a, b) || boundary_distance(f.geofence, a, b) < kZoneClearance)) {
    return false;
  }
  return !zone_near(f, a, b);
}

/// Step of the search for a standoff, m: fine next to the zone's clearance and the footprint.
constexpr double kStandoffStep = 0.25;

/// A panel a line gave up (row 0-based), and the zone it came too near to over it.
struct Given {
  std::size_t row;
  int index;
  std::size_t zone;
};

Unreachable unreachable(const field::Field& f, std::size_t row, int index, std::size_t near);

/// Finds, for panels a line cannot show, the nearest place outside the zones that does.
class Standoffs {
 public:
  Standoffs(const field::Field& f, const SweepRequest& request, const std::vector<double>& pitches,
            double spacing)
      : field_(f), request_(request), pitches_(pitches), half_(spacing) {}

  /// A line of its own for `panel` (row `row`, 0-based) at the height `z` of the line that gave it
  /// up, heading `yaw`: 2 × capture spacing long, along the rows or across them (the drone flies
  /// it sideways), so that its start, middle and end frames (the confirmations a report needs)
  /// all show the panel whole at the resolution, for every tilt the leg's acceleration gives a
  /// fixed camera. Nearest the panel first; nullopt when there is none.
  std::optional<SweepLine> find(std::size_t row, int index, double z, double yaw, std::size_t block) const {
    const field::Panel panel = field::make_panel(field_.rows[row], static_cast<int>(row) + 1, index);
    const Eigen::Vector3d centre = panel.point({0.5 * panel.width, 0.5 * panel.length});
    const Eigen::Vector2d axis(std::cos(yaw), std::sin(yaw)), left(-axis.y(), axis.x());
    // Farther than the image's half-diagonal on the ground the panel cannot be in the image.
    const double half_diagonal =
        std::hypot(request_.camera.width / request_.camera.fx, request_.camera.height / request_.camera.fy) / 2.0;
    const int steps = static_cast<int>(std::ceil((z - centre.z()) * half_diagonal / kStandoffStep));
    // Deep under a zone every place searched lies in it: said at once, not found out from each.
    const double farthest = std::sqrt(2.0) * steps * kStandoffStep + half_ + kZoneClearance;
    for (const field::Polygon& zone : field_.no_fly_zones) {
      const Eigen::Vector2d c = centre.head<2>();
      if (field::contains_strictly(zone, c) && boundary_distance(zone, c, c) > farthest) return std::nullopt;
    }
    std::vector<std::pair<int, int>> offsets;
    for (int i = -steps; i <= steps; ++i) {
      for (int j = -steps; j <= steps; ++j) offsets.emplace_back(i, j);
    }
    std::stable_sort(offsets.begin(), offsets.end(), [](const auto& p, const auto& q) {
      return p.first * p.first + p.second * p.second < q.first * q.first + q.second * q.second;
    });
    for (const auto& [i, j] : offsets) {
      const Eigen::Vector2d c = centre.head<2>() + kStandoffStep * (i * axis + j * left);
      for (const bool sideways : {false, true}) {
        const Eigen::Vector2d dir = sideways ? left : axis;
        const Eigen::Vector2d a = c - half_ * dir, b = c + half_ * dir;
        if (!may_fly(field_, a, b) || !shown_from(panel, c, dir, sideways, z, yaw)) continue;
        SweepLine line;
        line.block = block;
        line.rows = {{row, index, index}};
        line.start = {a.x(), a.y(), z};
        line.end = {b.x(), b.y(), z};
        line.yaw = yaw;
        line.standoff = true;
        return line;
      }
    }
    return std::nullopt;
  }

  /// Standoff lines for the panels `line` gave up, in their order: each takes every one of them
  /// it shows (neighbours along the row and on the rows beside are often in view). Panels none
  /// shows are appended to `unreachable`.
  std::vector<SweepLine> cover(const std::vector<Given>& given, const SweepLine& line, const field::Field& f,
                               std::vector<Unreachable>& unreachable_out) const {
    std::vector<SweepLine> out;
    std::vector<bool> done(given.size(), false);
    std::vector<std::size_t> failed;
    for (std::size_t i = 0; i < given.size(); ++i) {
      if (done[i]) continue;
      std::optional<SweepLine> standoff = find(given[i].row, given[i].index, line.start.z(), line.yaw, line.block);
      if (!standoff) {
        failed.push_back(i);
        continue;
      }
      standoff->rows.clear();
      for (std::size_t j = i; j < given.size(); ++j) {
        if (!done[j] && (j == i || shows_from(*standoff, given[j]))) {
          standoff->rows.push_back({given[j].row, given[j].index, given[j].index});
          done[j] = true;
        }
      }
      out.push_back(std::move(*standoff));
    }
    // A panel whose own search found nothing may still be in a standoff found for another.
    for (const std::size_t i : failed) {
      const auto by = std::find_if(out.begin(), out.end(), [&](const SweepLine& l) { return shows_from(l, given[i]); });
      if (by == out.end()) {
        unreachable_out.push_back(unreachable(f, given[i].row, given[i].index, given[i].zone));
      } else {
        by->rows.push_back({given[i].row, given[i].index, given[i].index});
      }
    }
    for (SweepLine& l : out) merge_spans(l.rows);
    return out;
  }

 private:
  /// Whether the standoff line `l` shows the panel from its start, middle and end.
  bool shows_from(const SweepLine& l, const Given& g) const {
    const field::Panel panel = field::make_panel(field_.rows[g.row], static_cast<int>(g.row) + 1, g.index);
    const Eigen::Vector2d dir = (l.end - l.start).head<2>().normalized();
    const bool sideways = std::abs(dir.dot(Eigen::Vector2d(std::cos(l.yaw), std::sin(l.yaw)))) < 0.5;
    return shown_from(panel, 0.5 * (l.start + l.end).head<2>(), dir, sideways, l.start.z(), l.yaw);
  }
  /// The panels of one row next to each other as one span, rows in order.
  static void merge_spans(std::vector<RowSpan>& rows) {
    std::sort(rows.begin(), rows.end(),
              [](const RowSpan& a, const RowSpan& b) { return std::pair(a.row, a.first) < std::pair(b.row, b.first); });
    std::vector<RowSpan> merged;
    for (const RowSpan& r : rows) {
      if (!merged.empty() && merged.back().row == r.row && merged.back().last + 1 == r.first) {
        merged.back().last = r.last;
      } else {
        merged.push_back(r);
      }
    }
    rows = std::move(merged);
  }
  /// Whether the camera shows `panel` from c − half, c and c + half along `dir`, tilted forward
  /// (or, flown sideways, rolled) by each of the legs' pitches.
  bool shown_from(const field::Panel& panel, const Eigen::Vector2d& c, const Eigen::Vector2d& dir, bool sideways,
                  double z, double yaw) const {
    for (const double along : {-half_, 0.0, half_}) {
      const Eigen::Vector2d xy = c + along * dir;
      for (const double tilt : pitches_) {
        const Eigen::Vector3d attitude = sideways ? Eigen::Vector3d(tilt, 0.0, yaw) : Eigen::Vector3d(0.0, tilt, yaw);
        const camera::Pose pose = camera::mount_pose(request_.mount, {xy.x(), xy.y(), z}, attitude);
        if (!shows(request_.camera, pose, panel, request_.gsd_m_per_px, request_.margin_px, request_.margin_px)) {
          return false;
        }
      }
    }
    return true;
  }

  const field::Field& field_;
  const SweepRequest& request_;
  const std::vector<double>& pitches_;
  double half_;
};

/// The zone that keeps `panel` from view: the first that lies over it, else `near` (the one its
/// line came too close to).
Unreachable unreachable(const field::Field& f, std::size_t row, int index, std::size_t near) {
  const field::PanelId id{static_cast<int>(row) + 1, index};
  const field::Polygon footprint = field::make_panel(f.rows[row], id.row, index).footprint();
  for (std::size_t z = 0; z < f.no_fly_zones.size(); ++z) {
    if (field::interiors_meet(footprint, f.no_fly_zones[z])) return {.panel = id, .zone = z, .under = true};
  }
  return {.panel = id, .zone = near, .under = false};
}

/// The sweep's lines kept kZoneClearance from every no-fly zone: each line cut into the runs of
/// panels over which it is clear, in its flying order, with the standoff lines of the panels it
/// gave up between them; panels without one go to sweep.unreachable.
void avoid_zones(const field::Field& f, const SweepRequest& request, const std::vector<double>& pitches,
                 Sweep& sweep) {
  if (f.no_fly_zones.empty()) return;
  const Standoffs standoffs(f, request, pitches, sweep.capture_spacing_m);
  std::vector<SweepLine> kept;
  for (const SweepLine& line : sweep.lines) {
    const Along along(line);
    const Eigen::Vector2d axis(std::cos(line.yaw), std::sin(line.yaw));
    const double half_pitch = 0.5 * field::panel_pitch(f.rows[line.rows.front().row]);
    // Each panel's stretch of the line: the frames that show it are taken over it.
    std::vector<std::optional<std::size_t>> blocked(static_cast<std::size_t>(along.count()));
    for (int k = 0; k < along.count(); ++k) {
      const Eigen::Vector2d p = along.at(along.panel(k)).head<2>();
      blocked[static_cast<std::size_t>(k)] = zone_near(f, p - half_pitch * axis, p + half_pitch * axis);
    }
    // Each run's standoffs are flown where the run lies along the line, between the pieces
    // around it, so that no drone comes back for them.
    for (int k = 0; k < along.count();) {
      int end = k;
      const bool clear = !blocked[static_cast<std::size_t>(k)];
      while (end + 1 < along.count() && !blocked[static_cast<std::size_t>(end + 1)] == clear) ++end;
      if (clear) {
        kept.push_back(along.piece(along.panel(k), along.panel(end)));
      } else {
        std::vector<Given> given;
        for (int n = k; n <= end; ++n) {
          for (const RowSpan& r : line.rows) given.push_back({r.row, along.panel(n), *blocked[static_cast<std::size_t>(n)]});
        }
        std::vector<SweepLine> aside = standoffs.cover(given, line, f, sweep.unreachable);
        kept.insert(kept.end(), std::make_move_iterator(aside.begin()), std::make_move_iterator(aside.end()));
      }
      k = end + 1;
    }
  }
  sweep.lines = std::move(kept);
  std::sort(sweep.unreachable.begin(), sweep.unreachable.end(),
            [](const Unreachable& a, const Unreachable& b) { return a.panel < b.panel; });
}

}  // namespace

std::string reason(const Unreachable& u) {
  return fmt::format("{} no-fly zone {}", u.under ? "under" : "beside", u.zone);
}

std::string unreachable_summary(const std::vector<Unreachable>& unreachable) {
  if (unreachable.empty()) return {};
  std::map<std::pair<std::size_t, bool>, std::size_t> counts;  // (zone, beside) → panels
  for (const Unreachable& u : unreachable) ++counts[{u.zone, !u.under}];
  std::string parts;
  for (const auto& [key, n] : counts) {
    const std::string what = reason({.panel = {}, .zone = key.first, .under = !key.second});
    parts += (parts.empty() ? "" : ", ") + (counts.size() == 1 ? what : fmt::format("{} {}", n, what));
  }
  return fmt::format("{} unreachable: {}", unreachable.size(), parts);
}

std::size_t SweepLine::panels() const {
  std::size_t n = 0;
  for (const RowSpan& s : rows) n += static_cast<std::size_t>(s.last - s.first + 1);
  return n;
}

bool shows(const camera::Intrinsics& cam, const camera::Pose& pose, const field::Panel& panel, double gsd,
           double margin_x, double margin_y) {
  const Eigen::Vector3d normal = panel.plane().normal;
  for (const Eigen::Vector3d& c : panel.corners()) {
    const auto px = camera::project(cam, pose, c);
    if (!px || px->x() < margin_x || px->x() > cam.width - margin_x || px->y() < margin_y ||
        px->y() > cam.height - margin_y) {
      return false;
    }
    if (!(camera::gsd(cam, pose, c, normal) <= gsd)) return false;
  }
  return true;
}

Sweep plan_sweep(const field::Field& field, const SweepRequest& request) {
  check(request);
  if (field.rows.empty()) throw std::invalid_argument("field " + field.name + " has no rows to sweep");
  std::vector<Block> blocks = blocks_of(field);
  const std::vector<double> pitches = pitches_for(request);
  Sweep sweep = sweep_heading(blocks.front(), request, blocks.size());

  // Blocks of one panel geometry see the same view: generated fields have a few shapes in
  // thousands of rows.
  using ShapeKey = std::tuple<long long, long long, long long, long long, long long>;
  std::map<ShapeKey, Fit> fits;
  std::vector<SweepLine> unordered;
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    Block& block = blocks[bi];
    const std::string row_name = field::row_name(static_cast<int>(block.rows.front().second) + 1);
    const BlockView view(block, request, sweep.height_m);
    const ShapeKey shape{micro(flight::wrap_angle(block.shape.direction)), mm(block.shape.panel_width),
                         mm(block.shape.panel_length), micro(block.shape.tilt), mm(block.shape.height)};
    auto found = fits.find(shape);
    if (found == fits.end()) {
      found = fits.emplace(shape, fit_shape(view, block, row_name, sweep.height_m, request, pitches)).first;
    }
    const Fit& fit = found->second;
    sweep.capture_spacing_m = std::min(sweep.capture_spacing_m, fit.spacing);
    sweep.gsd_worst_m_per_px = std::max(sweep.gsd_worst_m_per_px, fit.worst_gsd);

    const double z = view.centre_z() + sweep.height_m;
    if (z < field.altitude_limits.min || z > field.altitude_limits.max) {
      throw std::invalid_argument("the lines over row " + row_name + " need an altitude of " + num(z) +
                                  " m, outside the field's altitude limits [" + num(field.altitude_limits.min) +
                                  ", " + num(field.altitude_limits.max) + "] m");
    }
    block_lines(block, bi, view, fit, z, unordered);
  }
  sweep.lines = chain_blocks(blocks, unordered, field.home.head<2>());
  avoid_zones(field, request, pitches, sweep);
  return sweep;
}

namespace {

/// Line `line` cut into `pieces` consecutive pieces along its rows, in its flying direction.
std::vector<SweepLine> cut(const SweepLine& line, std::size_t pieces) {
  const Along along(line);
  std::vector<SweepLine> out;
  const int count = static_cast<int>(pieces);
  for (int k = 0; k < count; ++k) {
    // Pieces k of `count` in flying order, as panel offsets from the start end.
    const int lo = along.count() * k / count, hi = along.count() * (k + 1) / count - 1;
    out.push_back(along.piece(along.panel(lo), along.panel(hi)));
  }
  return out;
}

}  // namespace

Sweep split_lines(const Sweep& sweep, std::size_t max_panels_along) {
  if (max_panels_along == 0) throw std::invalid_argument("split_lines: a piece must hold at least one panel along");
  Sweep out = sweep;
  out.lines.clear();
  for (const SweepLine& line : sweep.lines) {
    const bool even = !line.standoff && !line.rows.empty() && std::all_of(line.rows.begin(), line.rows.end(), [&](const RowSpan& r) {
      return r.first == line.rows.front().first && r.last == line.rows.front().last;
    });
    const std::size_t along = even ? static_cast<std::size_t>(line.rows.front().last - line.rows.front().first + 1) : 1;
    const std::size_t pieces = (along + max_panels_along - 1) / max_panels_along;
    if (pieces <= 1) {
      out.lines.push_back(line);
      continue;
    }
    for (SweepLine& piece : cut(line, pieces)) out.lines.push_back(std::move(piece));
  }
  return out;
}

}  // namespace sunfleet::planner
