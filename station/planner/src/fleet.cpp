#include "sunfleet/planner/fleet.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>
#include <tuple>

#include <fmt/format.h>

#include <sunfleet/bounded_json/message.hpp>

#include "sunfleet/field/polygon.hpp"
#include "sunfleet/flight/trajectory.hpp"
#include "sunfleet/planner/energy.hpp"

namespace sunfleet::planner {

namespace {

/// The short leg before each line that ends at its start, so the first frame is taken there at
/// rest, m.
constexpr double kLeadIn = 1.0;

using bounded_json::num;

void check(const VehicleModel& m) {
  const auto positive = [](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0.0)) {
      throw std::invalid_argument(std::string("vehicle model: ") + name + " must be positive, got " + num(v));
    }
  };
  positive(m.capacity_wh, "capacity_wh");
  positive(m.cruise_altitude_m, "cruise_altitude_m");
  positive(m.climb_speed_mps, "climb_speed_mps");
  positive(m.descent_speed_mps, "descent_speed_mps");
  positive(m.transit_speed_mps, "transit_speed_mps");
  positive(m.limits.max_speed, "limits.max_speed");
  positive(m.limits.max_acceleration, "limits.max_acceleration");
  positive(m.limits.max_yaw_rate, "limits.max_yaw_rate");
  if (!(m.reserve_percent >= 0.0 && m.reserve_percent < 100.0)) {
    throw std::invalid_argument("vehicle model: reserve_percent must be in [0, 100), got " +
                                num(m.reserve_percent));
  }
  if (!(m.turnaround_s >= 0.0 && std::isfinite(m.turnaround_s))) {
    throw std::invalid_argument("vehicle model: turnaround_s must not be negative, got " +
                                num(m.turnaround_s));
  }
  if (m.max_waypoints < 8) {
    throw std::invalid_argument("vehicle model: max_waypoints must be at least 8, got " +
                                num(static_cast<double>(m.max_waypoints)));
  }
}

Eigen::Vector3d at_height(const Eigen::Vector2d& xy, double z) { return {xy.x(), xy.y(), z}; }

/// Builds waypoints and prices them, leg by leg, exactly as the vehicle's WaypointPath flies.
class Legs {
 public:
  Legs(const Sweep& sweep, const VehicleModel& model, const route::Router& router, double line_speed)
      : sweep_(sweep), model_(model), router_(router), line_speed_(line_speed) {}

  /// Whether `line` can follow `prev` straight, the camera on: a line of the same block, the leg
  /// between them clear.
  bool joins(std::size_t prev, std::size_t line) const {
    const SweepLine& a = sweep_.lines[prev];
    const SweepLine& b = sweep_.lines[line];
    return a.block == b.block && router_.clear(a.end.head<2>(), b.start.head<2>());
  }
  Eigen::Vector3d lead_in(std::size_t line) const {
    const SweepLine& l = sweep_.lines[line];
    const Eigen::Vector3d dir = (l.end - l.start).norm() > 0.0
                                    ? (l.end - l.start).normalized()
                                    : Eigen::Vector3d(std::cos(l.yaw), std::sin(l.yaw), 0.0);
    const Eigen::Vector3d p = l.start - kLeadIn * dir;
    return router_.clear(p.head<2>(), l.start.head<2>()) ? p : l.start;
  }

  /// Appends the transit from `from` to `to` (m) at the height of `to` for the points on the way.
  void transit(std::vector<Waypoint>& out, const Eigen::Vector3d& from, const Eigen::Vector3d& to,
               double yaw) const {
    const auto path = router_.route(from.head<2>(), to.head<2>());
    for (std::size_t k = 0; k + 1 < path.size(); ++k) {
      out.push_back({.position = at_height(path[k], std::max(from.z(), to.z())),
                     .yaw = yaw,
                     .speed_mps = model_.transit_speed_mps});
    }
    out.push_back({.position = to, .yaw = yaw, .speed_mps = model_.transit_speed_mps});
  }
  /// Appends line `line`, entered from `prev` (a line index or none) with the vehicle at `at`.
  void line(std::vector<Waypoint>& out, std::optional<std::size_t> prev, const Eigen::Vector3d& at,
            std::size_t index) const {
    const SweepLine& l = sweep_.lines[index];
    const long id = static_cast<long>(index);
    if (!(prev && joins(*prev, index))) {
      const Eigen::Vector3d p = lead_in(index);
      if ((p - l.start).norm() > 0.0) transit(out, at, p, l.yaw);
    }
    out.push_back({.position = l.start, .yaw = l.yaw, .speed_mps = line_speed_, .capture = true, .line = id});
    out.push_back({.position = l.end, .yaw = l.yaw, .speed_mps = line_speed_, .capture = true, .line = id});
  }
  /// Appends the flight back above `home` at the cruise altitude.
  void home(std::vector<Waypoint>& out, const Eigen::Vector3d& at, const Eigen::Vector2d& home,
            double yaw) const {
    transit(out, at, at_height(home, model_.cruise_altitude_m), yaw);
  }

  /// Flight time of the waypoints from `start`, s (holds none).
  double time(const Eigen::Vector3d& start, const std::vector<Waypoint>& wps, std::size_t from = 0) const {
    double t = 0.0;
    Eigen::Vector3d at = from == 0 ? start : wps[from - 1].position;
    for (std::size_t k = from; k < wps.size(); ++k) {
      t += leg_time_s(at, wps[k].position, wps[k].speed_mps, model_.limits);
      at = wps[k].position;
    }
    return t;
  }

 private:
  const Sweep& sweep_;
  const VehicleModel& model_;
  const route::Router& router_;
  double line_speed_;
};

/// Everything the allocation prices, per line of the order and per drone, precomputed once.
struct Costs {
  std::vector<double> line;  ///< the capture leg, s
  std::vector<double> step;  ///< from the previous line of the order to this one's start, s
  std::vector<std::size_t> step_wps;
  /// [drone][line]: from above home to the line's start, from the drone's start (airborne or
  /// above home) to it, and from the line's end back above home; s and waypoints.
  std::vector<std::vector<double>> out, out_first, back;
  std::vector<std::vector<std::size_t>> out_wps, out_first_wps, back_wps;
  std::vector<double> home_first;  ///< [drone]: from its start straight back above home, s
  double climb = 0.0, descent = 0.0, power = 0.0;
};

Costs price(const Sweep& sweep, std::span<const std::size_t> order, std::span<const DroneSpec> drones,
            const VehicleModel& model, const Legs& legs) {
  Costs c;
  const std::size_t n = order.size();
  c.climb = flight::vertical_time(model.cruise_altitude_m, model.climb_speed_mps);
  c.descent = flight::vertical_time(model.cruise_altitude_m, model.descent_speed_mps);
  c.power = hover_power_w(model.params, model.efficiency);
  c.line.resize(n);
  c.step.resize(n);
  c.step_wps.resize(n);
  std::vector<Waypoint> wps;
  for (std::size_t i = 0; i < n; ++i) {
    const SweepLine& l = sweep.lines[order[i]];
    wps.clear();
    const Eigen::Vector3d at = i > 0 ? sweep.lines[order[i - 1]].end : l.start;
    legs.line(wps, i > 0 ? std::optional(order[i - 1]) : std::nullopt, at, order[i]);
    c.line[i] = legs.time(at, wps, wps.size() - 1);
    c.step[i] = i > 0 ? legs.time(at, wps) - c.line[i] : 0.0;
    c.step_wps[i] = wps.size();
  }
  const auto outs = [&](const Eigen::Vector3d& start, std::vector<double>& t, std::vector<std::size_t>& w) {
    t.resize(n);
    w.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      wps.clear();
      legs.line(wps, std::nullopt, start, order[i]);
      t[i] = legs.time(start, wps) - c.line[i];
      w[i] = wps.size();
    }
  };
  for (const DroneSpec& d : drones) {
    const Eigen::Vector3d above_home = at_height(d.home, model.cruise_altitude_m);
    outs(above_home, c.out.emplace_back(), c.out_wps.emplace_back());
    if (d.airborne_at) {
      outs(*d.airborne_at, c.out_first.emplace_back(), c.out_first_wps.emplace_back());
      wps.clear();
      legs.home(wps, *d.airborne_at, d.home, 0.0);
      c.home_first.push_back(legs.time(*d.airborne_at, wps));
    } else {
      c.out_first.push_back(c.out.back());
      c.out_first_wps.push_back(c.out_wps.back());
      c.home_first.push_back(0.0);
    }
    std::vector<double>& back = c.back.emplace_back(n);
    std::vector<std::size_t>& back_wps = c.back_wps.emplace_back(n);
    for (std::size_t i = 0; i < n; ++i) {
      const SweepLine& l = sweep.lines[order[i]];
      wps.clear();
      legs.home(wps, l.end, d.home, l.yaw);
      back[i] = legs.time(l.end, wps);
      back_wps[i] = wps.size();
    }
  }
  return c;
}

/// A drone's stretch of the order: where its sorties start, and when it is done.
struct Stretch {
  std::size_t end = 0;  ///< one past its last line of the order
  std::vector<std::size_t> sortie_starts;
  /// Its charge now flies no line: it goes home (when airborne) and swaps packs first.
  bool swap_first = false;
  double finish = 0.0;  ///< s
};

class Allocator {
 public:
  Allocator(const Costs& c, std::span<const DroneSpec> drones, const VehicleModel& m)
      : c_(c), drones_(drones), m_(m) {}

  /// The longest stretch from line `i` of the order that drone `d` flies within `limit` s.
  Stretch extend(std::size_t d, std::size_t i, double limit) const {
    Stretch s{.end = i, .sortie_starts = {}, .swap_first = false, .finish = 0.0};
    const std::size_t n = c_.line.size();
    const bool airborne = drones_[d].airborne_at.has_value();
    double closed = 0.0, run = 0.0;
    std::size_t wps = 0;
    bool open = false, open_first = false;
    std::size_t j = i;
    while (j < n) {
      // The sortie that would fly line j: the open one, or a new one (the drone's first: its
      // current charge and start).
      const bool first = open ? open_first : s.sortie_starts.empty() && !s.swap_first;
      double cand;
      std::size_t cand_wps;
      if (open) {
        cand = run + c_.step[j] + c_.line[j];
        cand_wps = wps + c_.step_wps[j];
      } else if (first) {
        cand = (airborne ? 0.0 : c_.climb) + c_.out_first[d][j] + c_.line[j];
        cand_wps = c_.out_first_wps[d][j];
      } else {
        cand = c_.climb + c_.out[d][j] + c_.line[j];
        cand_wps = c_.out_wps[d][j];
      }
      const double close = cand + c_.back[d][j] + c_.descent;
      const double charge = first ? drones_[d].charge_percent : 100.0;
      const double usable = m_.capacity_wh * std::max(0.0, charge - m_.reserve_percent) / 100.0;
      const bool fits =
          c_.power * close / 3600.0 <= usable && cand_wps + c_.back_wps[d][j] <= m_.max_waypoints;
      if (!fits) {
        if (open) {
          closed += run + c_.back[d][j - 1] + c_.descent + m_.turnaround_s;
          open = false;
          continue;
        }
        if (first) {
          closed += (airborne ? c_.home_first[d] + c_.descent : 0.0) + m_.turnaround_s;
          s.swap_first = true;
          continue;
        }
        throw std::invalid_argument("a sweep line of " + num(c_.line[j]) + " s with its transit (" +
                                    num(close) + " s in all) does not fit in one battery of " +
                                    num(m_.capacity_wh) + " Wh with a " + num(m_.reserve_percent) +
                                    " % reserve, or in " + num(static_cast<double>(m_.max_waypoints)) +
                                    " waypoints");
      }
      if (closed + close > limit) break;
      if (!open) {
        s.sortie_starts.push_back(j);
        open_first = first;
      }
      run = cand;
      wps = cand_wps;
      open = true;
      s.finish = closed + close;
      ++j;
    }
    s.end = j;
    return s;
  }

 private:
  const Costs& c_;
  std::span<const DroneSpec> drones_;
  const VehicleModel& m_;
};

/// The camera's speed along the lines: the sweep's, within the vehicle's top speed.
double line_speed(const Sweep& sweep, const VehicleModel& model) {
  return std::min(sweep.speed_mps > 0.0 ? sweep.speed_mps : model.limits.max_speed, model.limits.max_speed);
}

void check_allocation(const Sweep& sweep, std::span<const std::size_t> order, std::span<const DroneSpec> drones,
                      const route::Router& router) {
  if (drones.empty()) throw std::invalid_argument("allocation: no drone to fly the sweep");
  for (const DroneSpec& d : drones) {
    if (!router.clear(d.home, d.home)) {
      throw std::invalid_argument("drone " + d.id + ": home (" + num(d.home.x()) + ", " + num(d.home.y()) +
                                  ") is outside the geofence or in a no-fly zone");
    }
    if (!(d.charge_percent >= 0.0 && d.charge_percent <= 100.0)) {
      throw std::invalid_argument("drone " + d.id + ": charge_percent must be in [0, 100], got " +
                                  num(d.charge_percent));
    }
  }
  for (const std::size_t i : order) {
    if (i >= sweep.lines.size()) {
      throw std::invalid_argument("allocation: line " + num(static_cast<double>(i)) + " is not in the sweep");
    }
  }
}

/// The drones in the order they take stretches: by the line of the order nearest their start.
std::vector<std::size_t> by_nearest_line(const Costs& costs, std::size_t drones) {
  std::vector<std::size_t> takers(drones);
  std::iota(takers.begin(), takers.end(), 0);
  std::vector<std::size_t> nearest(drones, 0);
  for (std::size_t d = 0; d < drones; ++d) {
    const auto& out = costs.out_first[d];
    if (!out.empty()) nearest[d] = static_cast<std::size_t>(std::min_element(out.begin(), out.end()) - out.begin());
  }
  std::stable_sort(takers.begin(), takers.end(), [&](std::size_t a, std::size_t b) { return nearest[a] < nearest[b]; });
  return takers;
}

/// Bisection steps on the mission's end, and the relative width at which it stops.
constexpr int kMaxBisections = 60;
constexpr double kEndTolerance = 1e-4;

/// Each drone's stretch of the `lines` lines of the order (by drone index), the drones taking
/// consecutive stretches in the order of `takers`, with the earliest end the bisection finds.
std::vector<Stretch> share_out(const Allocator& alloc, std::span<const std::size_t> takers, std::size_t lines) {
  std::vector<Stretch> stretches(takers.size());
  if (lines == 0) return stretches;
  const auto feasible = [&](double limit, bool keep) {
    std::size_t i = 0;
    for (const std::size_t d : takers) {
      Stretch s = alloc.extend(d, i, limit);
      i = s.end;
      if (keep) stretches[d] = std::move(s);
    }
    return i == lines;
  };
  // The first drone alone can always fly everything.
  double hi = alloc.extend(takers.front(), 0, std::numeric_limits<double>::infinity()).finish;
  double lo = 0.0;
  for (int k = 0; k < kMaxBisections && hi - lo > kEndTolerance * hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    (feasible(mid, false) ? hi : lo) = mid;
  }
  feasible(hi, true);
  return stretches;
}

/// Frames the camera takes along the waypoints from `start`: one at each capture waypoint and
/// one every `spacing` m on the leg towards it.
std::size_t captures_of(const std::vector<Waypoint>& waypoints, const Eigen::Vector3d& start, double spacing) {
  std::size_t captures = 0;
  Eigen::Vector3d p = start;
  for (const Waypoint& w : waypoints) {
    const double len = (w.position - p).norm();
    // A capture waypoint where the last one was (len 0, as where a cut line resumes) is its
    // one frame: the floor is -1 there, and a negative double cast to size_t is undefined.
    if (w.capture) captures += 1 + (spacing > 0.0 ? static_cast<std::size_t>(std::max(0.0, std::floor(len / spacing - 1e-9))) : 0);
    p = w.position;
  }
  return captures;
}

double distance_of(const std::vector<Waypoint>& waypoints, const Eigen::Vector3d& start) {
  double distance = 0.0;
  Eigen::Vector3d p = start;
  for (const Waypoint& w : waypoints) {
    distance += (w.position - p).norm();
    p = w.position;
  }
  return distance;
}

/// The sorties of one drone's stretch as waypoints, with their times, energy and frames.
class SortieBuilder {
 public:
  SortieBuilder(const Sweep& sweep, std::span<const std::size_t> order, const VehicleModel& model, const Legs& legs,
                const Costs& costs)
      : sweep_(sweep), order_(order), model_(model), legs_(legs), costs_(costs) {}

  DronePlan plan(const DroneSpec& drone, const Stretch& s) const {
    DronePlan plan{.drone = drone, .sorties = {}, .end_s = 0.0, .idle_reason = {}};
    double t = 0.0;
    if (s.swap_first && !s.sortie_starts.empty()) {
      if (drone.airborne_at) {
        Sortie home;
        legs_.home(home.waypoints, *drone.airborne_at, drone.home, 0.0);
        plan.sorties.push_back(finish(std::move(home), *drone.airborne_at, true, t));
      }
      t += model_.turnaround_s;
    }
    for (std::size_t k = 0; k < s.sortie_starts.size(); ++k) {
      const std::size_t last = k + 1 < s.sortie_starts.size() ? s.sortie_starts[k + 1] : s.end;
      const bool airborne = k == 0 && !s.swap_first && drone.airborne_at.has_value();
      const Eigen::Vector3d start = airborne ? *drone.airborne_at : at_height(drone.home, model_.cruise_altitude_m);
      if (k > 0) t += model_.turnaround_s;
      plan.sorties.push_back(finish(lines(s.sortie_starts[k], last, start, drone.home), start, airborne, t));
    }
    plan.end_s = t;
    return plan;
  }

 private:
  /// Lines first..last-1 of the order from `start`, then back above `home`.
  Sortie lines(std::size_t first, std::size_t last, const Eigen::Vector3d& start, const Eigen::Vector2d& home) const {
    Sortie sortie;
    Eigen::Vector3d at = start;
    std::optional<std::size_t> prev;
    for (std::size_t i = first; i < last; ++i) {
      const SweepLine& line = sweep_.lines[order_[i]];
      legs_.line(sortie.waypoints, prev, at, order_[i]);
      sortie.lines.push_back(order_[i]);
      sortie.panels += line.panels();
      prev = order_[i];
      at = line.end;
    }
    legs_.home(sortie.waypoints, at, home, sweep_.lines[order_[last - 1]].yaw);
    return sortie;
  }

  /// The sortie's figures, flown from `start` (taking off unless `airborne`) at `t` s; `t`
  /// moves on to its touchdown.
  Sortie finish(Sortie sortie, const Eigen::Vector3d& start, bool airborne, double& t) const {
    sortie.capture_spacing_m = sweep_.capture_spacing_m;
    sortie.start_s = t;
    sortie.duration_s = (airborne ? 0.0 : costs_.climb) + legs_.time(start, sortie.waypoints) + costs_.descent;
    sortie.energy_wh = costs_.power * sortie.duration_s / 3600.0;
    sortie.distance_m = distance_of(sortie.waypoints, start);
    sortie.captures = captures_of(sortie.waypoints, start, sweep_.capture_spacing_m);
    t += sortie.duration_s;
    return sortie;
  }

  const Sweep& sweep_;
  std::span<const std::size_t> order_;
  const VehicleModel& model_;
  const Legs& legs_;
  const Costs& costs_;
};

}  // namespace

double leg_time_s(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double speed,
                  const flight::MotionLimits& limits) {
  const flight::WaypointPath path({{.position = a}, {.position = b, .max_speed = speed}}, limits);
  return path.duration();
}

std::vector<DronePlan> allocate(const Sweep& sweep, std::span<const std::size_t> order,
                                std::span<const DroneSpec> drones, const VehicleModel& model,
                                const route::Router& router) {
  check(model);
  check_allocation(sweep, order, drones, router);
  const Legs legs(sweep, model, router, line_speed(sweep, model));
  const Costs costs = price(sweep, order, drones, model, legs);
  const Allocator alloc(costs, drones, model);
  const std::vector<Stretch> stretches = share_out(alloc, by_nearest_line(costs, drones.size()), order.size());
  const SortieBuilder builder(sweep, order, model, legs, costs);
  std::vector<DronePlan> plans;
  for (std::size_t d = 0; d < drones.size(); ++d) plans.push_back(builder.plan(drones[d], stretches[d]));
  return plans;
}

double lower_bound_s(const Sweep& sweep, std::span<const std::size_t> order,
                     std::span<const DroneSpec> drones, const VehicleModel& model) {
  check(model);
  if (order.empty() || drones.empty()) return 0.0;
  // Legs straight and at the fastest speed: any real path between the same points takes at least
  // as long (a rest-to-rest leg's time is subadditive in its length).
  const auto leg = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return leg_time_s(a, b, model.limits.max_speed, model.limits);
  };
  const double climb = flight::vertical_time(model.cruise_altitude_m, model.climb_speed_mps);
  const double descent = flight::vertical_time(model.cruise_altitude_m, model.descent_speed_mps);
  const double speed = line_speed(sweep, model);

  // Nearest other line end to each line's start, found on a grid of the ends.
  constexpr double kCell = 10.0;
  const auto cell = [&](const Eigen::Vector3d& p) {
    return std::pair{static_cast<long>(std::floor(p.x() / kCell)),
                     static_cast<long>(std::floor(p.y() / kCell))};
  };
  std::map<std::pair<long, long>, std::vector<std::size_t>> ends;
  for (std::size_t i = 0; i < order.size(); ++i) ends[cell(sweep.lines[order[i]].end)].push_back(i);
  // The rings around a start that can hold an end: beyond the occupied cells' extent there are
  // none, so a line with no other line's end (a one-line sweep) ends the search at once.
  long min_x = std::numeric_limits<long>::max(), max_x = std::numeric_limits<long>::min();
  long min_y = min_x, max_y = max_x;
  for (const auto& [c, _] : ends) {
    min_x = std::min(min_x, c.first), max_x = std::max(max_x, c.first);
    min_y = std::min(min_y, c.second), max_y = std::max(max_y, c.second);
  }
  const auto nearest_end = [&](std::size_t i) {
    const Eigen::Vector3d& p = sweep.lines[order[i]].start;
    const auto [cx, cy] = cell(p);
    double best = std::numeric_limits<double>::infinity();
    const auto visit = [&](long x, long y) {
      const auto found = ends.find({x, y});
      if (found == ends.end()) return;
      for (const std::size_t j : found->second) {
        if (j != i) best = std::min(best, (sweep.lines[order[j]].end - p).norm());
      }
    };
    const long last_ring = std::max({std::abs(min_x - cx), std::abs(max_x - cx), std::abs(min_y - cy),
                                     std::abs(max_y - cy)});
    for (long ring = 0; ring <= last_ring; ++ring) {
      // Ends beyond this ring are farther than (ring - 1) × cell.
      if (best <= static_cast<double>(ring - 1) * kCell) break;
      if (ring == 0) {
        visit(cx, cy);
        continue;
      }
      for (long x = cx - ring; x <= cx + ring; ++x) {
        visit(x, cy - ring);
        visit(x, cy + ring);
      }
      for (long y = cy - ring + 1; y <= cy + ring - 1; ++y) {
        visit(cx - ring, y);
        visit(cx + ring, y);
      }
    }
    return best;
  };

  // Each line is reached from another line's end or from a home, and flown; each working drone
  // takes off, lands, and flies home from some line's end. With k ≤ N drones at work the
  // makespan is at least (Σ lines and arrivals + k × (takeoff + landing + shortest way home)) / k,
  // which falls with k: k = N bounds it. And no drone flies a line in less than its round trip.
  double lines = 0.0, shortest_home = std::numeric_limits<double>::infinity(), longest_unit = 0.0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const SweepLine& l = sweep.lines[order[i]];
    const double line = leg_time_s(l.start, l.end, speed, model.limits);
    const double d = nearest_end(i);
    double arrival = std::isfinite(d) ? leg(l.start, l.start + Eigen::Vector3d(d, 0.0, 0.0))
                                      : std::numeric_limits<double>::infinity();
    double unit = std::numeric_limits<double>::infinity();
    for (const DroneSpec& dr : drones) {
      const Eigen::Vector3d from = dr.airborne_at.value_or(at_height(dr.home, model.cruise_altitude_m));
      const Eigen::Vector3d home = at_height(dr.home, model.cruise_altitude_m);
      const double out = leg(from, l.start), back = leg(l.end, home);
      arrival = std::min(arrival, out);
      shortest_home = std::min(shortest_home, back);
      unit = std::min(unit, (dr.airborne_at ? 0.0 : climb) + out + line + back + descent);
    }
    lines += line + arrival;
    longest_unit = std::max(longest_unit, unit);
  }
  const double n = static_cast<double>(drones.size());
  const bool all_airborne =
      std::all_of(drones.begin(), drones.end(), [](const DroneSpec& d) { return d.airborne_at.has_value(); });
  return std::max((lines + n * ((all_airborne ? 0.0 : climb) + shortest_home + descent)) / n, longest_unit);
}

namespace {

FleetPlan fleet_plan(Sweep sweep, std::span<const DroneSpec> drones, const VehicleModel& model,
                     const route::Router& router) {
  FleetPlan plan;
  plan.sweep = std::move(sweep);
  std::vector<std::size_t> order(plan.sweep.lines.size());
  std::iota(order.begin(), order.end(), 0);
  plan.drones = allocate(plan.sweep, order, drones, model, router);
  plan.lower_bound_s = lower_bound_s(plan.sweep, order, drones, model);
  plan.hover_power_w = hover_power_w(model.params, model.efficiency);
  for (const DronePlan& d : plan.drones) plan.end_s = std::max(plan.end_s, d.end_s);
  for (const SweepLine& l : plan.sweep.lines) plan.panels += l.panels();
  return plan;
}

/// Pieces beyond this many per drone only add transit: no cut is tried past it.
constexpr std::size_t kMaxPiecesPerDrone = 4;

/// The piece lengths (panels along the rows) to try for `drones` drones over `sweep`: the
/// longest line cut in 2, 3, 4, 6, 9, 13, ... pieces (each time half as many again), while the whole sweep stays within
/// kMaxPiecesPerDrone pieces a drone.
std::vector<std::size_t> cut_lengths(const Sweep& sweep, std::size_t drones) {
  std::size_t longest = 0;
  for (const SweepLine& l : sweep.lines) {
    for (const RowSpan& r : l.rows) longest = std::max(longest, static_cast<std::size_t>(r.last - r.first + 1));
  }
  std::vector<std::size_t> lengths;
  for (std::size_t pieces = 2; pieces <= longest; pieces += pieces / 2) {
    const std::size_t length = (longest + pieces - 1) / pieces;
    if (!lengths.empty() && length == lengths.back()) continue;
    if (split_lines(sweep, length).lines.size() > kMaxPiecesPerDrone * drones) break;
    lengths.push_back(length);
  }
  return lengths;
}

/// Says for each drone left without a sortie why, `uncut` being the lines of the sweep before
/// any cut.
void explain_idle(FleetPlan& plan, std::size_t uncut) {
  const std::size_t lines = plan.sweep.lines.size(), drones = plan.drones.size();
  const auto count = [](std::size_t n, const char* what) { return fmt::format("{} {}{}", n, what, n == 1 ? "" : "s"); };
  for (DronePlan& d : plan.drones) {
    if (!d.sorties.empty()) continue;
    if (lines >= drones) {
      d.idle_reason = "the others fly the " + count(lines, "line") + " and land sooner without it";
    } else if (lines > uncut) {
      d.idle_reason = count(lines, "line") + " (the sweep's " + std::to_string(uncut) + " cut shorter) for " +
                      count(drones, "drone") + ": no line left for it";
    } else {
      d.idle_reason = count(lines, "line") + " for " + count(drones, "drone") +
                      ": no line left for it, and cut shorter they end no sooner";
    }
  }
}

}  // namespace

FleetPlan plan_fleet(const field::Field& f, const SweepRequest& request, std::span<const DroneSpec> drones,
                     const VehicleModel& model) {
  const route::Router router(f);
  const Sweep sweep = plan_sweep(f, request);
  FleetPlan plan = fleet_plan(sweep, drones, model, router);
  // More drones than lines leaves some without work: shorter lines give them a share.
  if (drones.size() > sweep.lines.size()) {
    for (const std::size_t length : cut_lengths(sweep, drones.size())) {
      FleetPlan cut = fleet_plan(split_lines(sweep, length), drones, model, router);
      if (cut.end_s < plan.end_s) plan = std::move(cut);
    }
  }
  explain_idle(plan, sweep.lines.size());
  return plan;
}

std::vector<Eigen::Vector2d> spread_homes(const field::Field& f, std::size_t count, double spacing) {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  std::size_t corners = 0;
  for (const field::Row& r : f.rows) {
    for (const Eigen::Vector2d& p : field::row_footprint(r)) {
      centre += p;
      ++corners;
    }
  }
  const Eigen::Vector2d home = f.home.head<2>();
  Eigen::Vector2d towards =
      corners > 0 ? Eigen::Vector2d(centre / static_cast<double>(corners) - home) : Eigen::Vector2d::UnitY();
  if (towards.norm() < 1e-9) towards = Eigen::Vector2d::UnitY();
  towards.normalize();
  const Eigen::Vector2d across(-towards.y(), towards.x());

  // Pads on a grid around the home, nearest first: the first ones lie on the line across the
  // direction to the field (0, +1, -1, +2, ...), further rings step back from the field, then
  // towards it, so a large fleet fills the free ground rather than one ever longer line.
  struct Pad {
    int i, j;
    Eigen::Vector2d p;
  };
  const int reach = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(count)))) + 8;
  std::vector<Pad> pads;
  pads.reserve(static_cast<std::size_t>((2 * reach + 1) * (2 * reach + 1)));
  for (int j = -reach; j <= reach; ++j) {
    for (int i = -reach; i <= reach; ++i) pads.push_back({i, j, home + spacing * (i * across - j * towards)});
  }
  const auto rank = [](const Pad& a) { return std::make_tuple(a.i * a.i + a.j * a.j, std::abs(a.j), a.j < 0, a.i < 0); };
  std::sort(pads.begin(), pads.end(), [&](const Pad& a, const Pad& b) { return rank(a) < rank(b); });

  const route::Router router(f);
  std::vector<Eigen::Vector2d> out;
  for (const Pad& pad : pads) {
    if (out.size() == count) break;
    const bool under_row = std::any_of(f.rows.begin(), f.rows.end(), [&](const field::Row& r) {
      return field::contains(field::row_footprint(r), pad.p, 0.5);
    });
    if (!under_row && router.clear(pad.p, pad.p) && (f.geofence.empty() || field::contains_strictly(f.geofence, pad.p)))
      out.push_back(pad.p);
  }
  if (out.size() < count) {
    throw std::invalid_argument("only " + num(static_cast<double>(out.size())) + " of " +
                                num(static_cast<double>(count)) + " home pads " + num(spacing) +
                                " m apart fit inside the geofence of field " + f.name +
                                " clear of its rows and no-fly zones");
  }
  return out;
}

}  // namespace sunfleet::planner
