#include "sunfleet/planner/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "sunfleet/flight/params.hpp"

namespace sunfleet::planner {

namespace {

/// Step of the searches over camera offsets, m: a few pixels at inspection heights.
constexpr double kSearchStep = 0.02;

std::string num(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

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

}  // namespace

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

Sweep plan_sweep(const field::Field& f, const SweepRequest& request) {
  check(request);
  if (f.rows.empty()) throw std::invalid_argument("field " + f.name + " has no rows to sweep");
  std::vector<Block> blocks = blocks_of(f);
  const double max_pitch =
      request.mount == camera::MountKind::fixed ? std::atan(request.limits.max_acceleration / flight::Params{}.gravity) : 0.0;
  const std::vector<double> pitches =
      max_pitch > 0.0 ? std::vector<double>{0.0, max_pitch, -max_pitch} : std::vector<double>{0.0};

  Sweep sweep;
  sweep.blocks = blocks.size();
  // One height for the whole field, from its first block's tilt: blocks of other tilts get the
  // same camera height, and their own lines.
  const field::Plane plane = field::row_plane(blocks.front().shape);
  sweep.height_m = request.height_m.value_or(
      request.gsd_height_factor * camera::range_for_gsd(request.camera, request.gsd_m_per_px, plane.normal));
  sweep.gsd_centre_m_per_px =
      sweep.height_m / (std::min(request.camera.fx, request.camera.fy) * std::abs(plane.normal.z()));
  sweep.capture_spacing_m = INFINITY;
  sweep.speed_mps = request.speed_mps;

  using ShapeKey = std::tuple<long long, long long, long long, long long, long long>;
  struct Fit {
    double spacing;
    std::pair<double, double> across;
    double worst_gsd;
  };
  std::map<ShapeKey, Fit> fits;
  const auto fit = [&](const BlockView& view, const Block& b, const std::string& row_name) -> Fit {
    const Eigen::Vector2d foot = view.footprint();
    const double reach = foot.y() + b.shape.panel_length;
    const auto centred = view.across_interval({0.0}, {0.0}, reach);
    if (!centred || foot.x() <= 0.0) {
      throw std::invalid_argument("no camera position at " + num(sweep.height_m) +
                                  " m above the panels shows a whole panel of row " + row_name + " at " +
                                  num(request.gsd_m_per_px) + " m/px");
    }
    const double r0 = 0.5 * (centred->first + centred->second);
    // How far along the row the camera may be from a panel's centre and still show it, for every
    // pitch the legs fly with.
    double along_max = 0.0;
    while (along_max + kSearchStep < foot.x() &&
           view.ok_all({along_max + kSearchStep, -along_max - kSearchStep}, r0, pitches)) {
      along_max += kSearchStep;
    }
    if (along_max <= 0.0) {
      throw std::invalid_argument(
          "at " + num(sweep.height_m) + " m above the panels of row " + row_name +
          " the drone's pitch leaves no room along the row: fly higher or slower-accelerating");
    }
    // Half the room goes to the spacing, half stays for the offsets across.
    const double spacing = std::min(foot.x() * (1.0 - request.forward_overlap), along_max);
    const std::vector<double> alongs{-0.5 * spacing, 0.0, 0.5 * spacing};
    const auto across = view.across_interval(alongs, pitches, reach);
    if (!across) {
      throw std::invalid_argument("no line at " + num(sweep.height_m) + " m above the panels of row " +
                                  row_name + " shows them whole at " + num(request.gsd_m_per_px) + " m/px");
    }
    return {spacing, *across,
            std::max(view.worst_gsd(alongs, across->first, pitches),
                     view.worst_gsd(alongs, across->second, pitches))};
  };

  std::vector<SweepLine> unordered;
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    Block& b = blocks[bi];
    const std::string row_name = field::row_name(static_cast<int>(b.rows.front().second) + 1);
    const BlockView view(b, request, sweep.height_m);
    // Blocks of one panel geometry see the same view: generated fields have a few shapes in
    // thousands of rows.
    const ShapeKey shape{micro(flight::wrap_angle(b.shape.direction)), mm(b.shape.panel_width),
                         mm(b.shape.panel_length), micro(b.shape.tilt), mm(b.shape.height)};
    auto found = fits.find(shape);
    if (found == fits.end()) found = fits.emplace(shape, fit(view, b, row_name)).first;
    const auto [spacing, across, worst] = found->second;
    sweep.capture_spacing_m = std::min(sweep.capture_spacing_m, spacing);
    sweep.gsd_worst_m_per_px = std::max(sweep.gsd_worst_m_per_px, worst);

    const double z = view.centre_z() + sweep.height_m;
    if (z < f.altitude_limits.min || z > f.altitude_limits.max) {
      throw std::invalid_argument("the lines over row " + row_name + " need an altitude of " + num(z) +
                                  " m, outside the field's altitude limits [" + num(f.altitude_limits.min) +
                                  ", " + num(f.altitude_limits.max) + "] m");
    }
    const double depth = b.shape.panel_length * std::cos(b.shape.tilt);
    const double first_along = b.along_start + view.centre_along();
    const double last_along = first_along + (b.shape.panels - 1) * field::panel_pitch(b.shape);
    const double width = across.second - across.first;
    for (std::size_t i = 0; i < b.rows.size();) {
      std::size_t j = i;
      while (j + 1 < b.rows.size() && b.rows[j + 1].first - b.rows[i].first <= width) ++j;
      const double t_i = b.rows[i].first, t_j = b.rows[j].first;
      const double lo = t_j + across.first, hi = t_i + across.second;
      // Over the rows themselves where the interval allows: a line over panels stays inside the
      // fence and out of the zones as the panels do.
      const double over_lo = std::max(lo, t_i), over_hi = std::min(hi, t_j + depth);
      const double c = over_lo <= over_hi ? 0.5 * (over_lo + over_hi) : 0.5 * (lo + hi);
      SweepLine line;
      line.block = bi;
      line.yaw = b.shape.direction;
      for (std::size_t k = i; k <= j; ++k) line.rows.push_back({b.rows[k].second, 1, b.shape.panels});
      const Eigen::Vector2d s = first_along * b.axis + c * b.left, e = last_along * b.axis + c * b.left;
      line.start = {s.x(), s.y(), z};
      line.end = {e.x(), e.y(), z};
      b.lines.push_back(unordered.size());
      unordered.push_back(std::move(line));
      i = j + 1;
    }
  }

  // Chain the blocks nearest first from home; each is entered at the nearest of its four corners
  // (first or last line, either end) and swept line by line, alternating.
  std::vector<bool> done(blocks.size(), false);
  Eigen::Vector2d at = f.home.head<2>();
  sweep.lines.reserve(unordered.size());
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
        const double d = ((flip ? line->end : line->start).head<2>() - at).norm();
        if (d < best) {
          best = d;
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
      sweep.lines.push_back(std::move(line));
    }
  }
  return sweep;
}

}  // namespace sunfleet::planner
