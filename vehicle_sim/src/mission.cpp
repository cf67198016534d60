#include "sunfleet/vehicle/mission.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include <sunfleet/bounded_json/message.hpp>

namespace sunfleet::vehicle {

namespace {

using bounded_json::num;

/// A shorter climb or descent would divide by ~0, s.
constexpr double kMinVerticalTime = 0.1;
/// Reference speeds below these count as at rest (m/s, rad/s).
constexpr double kRestSpeed = 1e-9;

bool moving(const flight::Reference& r) {
  return r.velocity.norm() > kRestSpeed || std::abs(r.yaw_rate) > kRestSpeed;
}

std::string battery_text(BatteryLevel level) {
  return level == BatteryLevel::critical ? "battery critical" : "battery low";
}

}  // namespace

void validate(const MissionConfig& c) {
  const std::pair<const char*, double> positive[] = {
      {"cruise_altitude_m", c.cruise_altitude_m},
      {"climb_speed_mps", c.climb_speed_mps},
      {"descent_speed_mps", c.descent_speed_mps},
      {"return_speed_mps", c.return_speed_mps},
      {"limits.max_speed", c.limits.max_speed},
      {"limits.max_acceleration", c.limits.max_acceleration},
      {"limits.max_yaw_rate", c.limits.max_yaw_rate},
      {"link_timeout_s", c.link_timeout_s},
      {"failsafe_hold_s", c.failsafe_hold_s},
      {"touchdown_height_m", c.touchdown_height_m},
  };
  for (const auto& [name, value] : positive) {
    if (!std::isfinite(value) || value <= 0.0) {
      throw std::invalid_argument(std::string("mission config: ") + name +
                                  " must be positive and finite, got " + num(value));
    }
  }
  if (!c.home.allFinite()) throw std::invalid_argument("mission config: home must be finite");
}

MissionExecutor::MissionExecutor(MissionConfig config, const Eigen::Vector3d& ground, double yaw)
    : config_(std::move(config)), ground_z_(ground.z()), position_(ground) {
  validate(config_);
  if (!ground.allFinite() || !std::isfinite(yaw)) {
    throw std::invalid_argument("mission executor: the ground position and yaw must be finite");
  }
  if (config_.cruise_altitude_m <= ground_z_ + config_.touchdown_height_m) {
    throw std::invalid_argument("mission executor: cruise altitude " +
                                num(config_.cruise_altitude_m) + " m is not above the ground");
  }
  segment_ = hover(ground, yaw);
  reference_ = segment_->at(0.0);
}

std::shared_ptr<const flight::Trajectory> MissionExecutor::hover(const Eigen::Vector3d& at,
                                                                 double yaw) const {
  return std::make_shared<const flight::WaypointPath>(
      std::vector<flight::Waypoint>{{.position = at, .yaw = yaw}}, config_.limits);
}

flight::Reference MissionExecutor::reference_at(double t) const {
  return segment_->at(t - segment_start_);
}

long MissionExecutor::waypoint_index() const {
  return plan_ ? static_cast<long>(next_waypoint_) : -1;
}

Eigen::Vector3d MissionExecutor::plan_start() const {
  if (!airborne()) {
    return {position_.x(), position_.y(), config_.cruise_altitude_m};
  }
  if (!moving(reference_)) return reference_.position;
  const flight::Brake stop(reference_, config_.limits);
  return stop.at(stop.duration()).position;
}

void MissionExecutor::heard_station(double t) { last_heard_ = std::max(last_heard_, t); }

Verdict MissionExecutor::accept_plan(const Plan& plan, double t) {
  heard_station(t);
  if (battery_ != BatteryLevel::normal) {
    return Verdict::reject(battery_text(battery_) + ": no plan is accepted, the vehicle is " +
                           words(state_));
  }
  plan_ = plan;
  next_waypoint_ = 0;
  resume_.reset();
  if (airborne() && state_ != FlightState::taking_off) {
    go(FlightState::flying_plan, t, "plan " + plan.plan_id);
  }
  return Verdict::accept();
}

Verdict MissionExecutor::command(CommandKind kind, double t) {
  heard_station(t);
  const std::string name = words(kind);
  const auto refuse = [&name](const std::string& why) {
    return Verdict::reject(name + ": " + why);
  };
  const std::string now = "the vehicle is " + words(state_);
  const bool low = battery_ != BatteryLevel::normal;
  if (kind != CommandKind::takeoff && kind != CommandKind::abort && !airborne()) return refuse(now);
  const std::string reason = "command " + name;
  switch (kind) {
    case CommandKind::takeoff:
      if (airborne()) return refuse(now);
      if (low) return refuse(battery_text(battery_));
      resume_.reset();
      state_ = FlightState::taking_off;
      reason_ = reason;
      begin(t, hover({position_.x(), position_.y(), ground_z_}, reference_.yaw)->at(0.0));
      return Verdict::accept();
    case CommandKind::abort:
      plan_.reset();
      next_waypoint_ = 0;
      resume_.reset();
      if (airborne() && state_ != FlightState::landing) go(FlightState::returning_home, t, reason);
      return Verdict::accept();
    case CommandKind::land:
      resume_.reset();
      if (state_ != FlightState::landing) go(FlightState::landing, t, reason);
      return Verdict::accept();
    case CommandKind::return_home:
      resume_.reset();
      if (state_ != FlightState::returning_home) go(FlightState::returning_home, t, reason);
      return Verdict::accept();
    case CommandKind::pause:
      if (low) return refuse(battery_text(battery_));
      if (state_ != FlightState::holding && state_ != FlightState::failsafe) {
        resume_ = state_;
        go(FlightState::holding, t, reason);
      }
      return Verdict::accept();
    case CommandKind::resume:
      if (low) return refuse(battery_text(battery_));
      if (!resume_ || (state_ != FlightState::holding && state_ != FlightState::failsafe)) {
        return refuse("nothing was paused, " + now);
      }
      go(*std::exchange(resume_, std::nullopt), t, reason);
      return Verdict::accept();
  }
  throw std::invalid_argument("unknown command kind " + std::to_string(static_cast<int>(kind)));
}

const flight::Reference& MissionExecutor::update(double t, const Eigen::Vector3d& position,
                                                 BatteryLevel battery) {
  battery_ = battery;
  position_ = position;
  if (airborne()) {
    check_safety(t);
    check_progress(t, position);
  }
  reference_ = reference_at(t);
  return reference_;
}

void MissionExecutor::check_safety(double t) {
  if (battery_ == BatteryLevel::critical) {
    if (state_ != FlightState::landing) {
      resume_.reset();
      go(FlightState::landing, t, "battery critical");
    }
    return;
  }
  if (battery_ == BatteryLevel::low) {
    if (state_ != FlightState::returning_home && state_ != FlightState::landing) {
      resume_.reset();
      go(FlightState::returning_home, t, "battery low");
    }
    return;
  }
  const bool guarded = state_ == FlightState::taking_off || state_ == FlightState::flying_plan ||
                       state_ == FlightState::holding;
  if (guarded && link_lost(t)) {
    // A hold that a pause started keeps what the pause interrupted.
    if (state_ != FlightState::holding) resume_ = state_;
    failsafe_since_ = t;
    go(FlightState::failsafe, t, "no station heard for " + num(config_.link_timeout_s) + " s");
  }
}

void MissionExecutor::check_progress(double t, const Eigen::Vector3d& position) {
  if (braking_) {
    if (t - segment_start_ >= segment_->duration()) begin(t, reference_at(t));
    return;
  }
  const double elapsed = t - segment_start_;
  const bool done = elapsed >= segment_->duration();
  switch (state_) {
    case FlightState::taking_off:
      if (done) {
        const bool plan_left = plan_ && next_waypoint_ < plan_->waypoints.size();
        go(plan_left ? FlightState::flying_plan : FlightState::holding, t, "climb complete");
      }
      break;
    case FlightState::flying_plan:
      next_waypoint_ = plan_path_first_ + plan_path_->target_index(elapsed) - 1;
      if (done) go(FlightState::holding, t, "plan complete");
      break;
    case FlightState::returning_home:
      if (done) go(FlightState::landing, t, "home reached");
      break;
    case FlightState::landing:
      if (position.z() <= ground_z_ + config_.touchdown_height_m) {
        state_ = FlightState::landed;
        reason_ = "touchdown";
        resume_.reset();
        segment_ = hover({position.x(), position.y(), ground_z_}, reference_at(t).yaw);
        segment_start_ = t;
      }
      break;
    case FlightState::failsafe:
      if (!link_lost(t)) {
        state_ = FlightState::holding;
        reason_ = "station heard again";
      } else if (t - failsafe_since_ >= config_.failsafe_hold_s) {
        resume_.reset();
        go(FlightState::returning_home, t, "no station heard: failsafe return");
      }
      break;
    case FlightState::holding:
    case FlightState::idle:
    case FlightState::landed:
      break;
  }
}

void MissionExecutor::go(FlightState next, double t, std::string reason) {
  state_ = next;
  reason_ = std::move(reason);
  const flight::Reference r = reference_at(t);
  if (moving(r)) {
    segment_ = std::make_shared<const flight::Brake>(r, config_.limits);
    segment_start_ = t;
    plan_path_.reset();
    braking_ = true;
  } else {
    begin(t, r);
  }
}

void MissionExecutor::begin(double t, const flight::Reference& from) {
  braking_ = false;
  plan_path_.reset();
  segment_start_ = t;
  const Eigen::Vector3d& p = from.position;
  const auto vertical = [&](double altitude, double speed) {
    const double T = std::max(flight::vertical_time(std::abs(altitude - p.z()), speed), kMinVerticalTime);
    return std::make_shared<const flight::TakeoffHover>(p, altitude, T, from.yaw);
  };
  switch (state_) {
    case FlightState::taking_off:
      segment_ = vertical(config_.cruise_altitude_m, config_.climb_speed_mps);
      return;
    case FlightState::landing:
      segment_ = vertical(ground_z_, config_.descent_speed_mps);
      return;
    case FlightState::flying_plan: {
      std::vector<flight::Waypoint> path{{.position = p, .yaw = from.yaw}};
      for (std::size_t i = next_waypoint_; i < plan_->waypoints.size(); ++i) {
        const Waypoint& w = plan_->waypoints[i];
        path.push_back({.position = w.position_m,
                        .yaw = w.yaw_rad,
                        .hold = w.hold_s,
                        .max_speed = w.speed_mps});
      }
      plan_path_ = std::make_shared<const flight::WaypointPath>(std::move(path), config_.limits);
      plan_path_first_ = next_waypoint_;
      segment_ = plan_path_;
      return;
    }
    case FlightState::returning_home: {
      // Up to the cruise altitude first, so the way home clears whatever is below.
      const double altitude = std::max(p.z(), config_.cruise_altitude_m);
      const Eigen::Vector3d above(p.x(), p.y(), altitude);
      std::vector<flight::Waypoint> path{
          {.position = p, .yaw = from.yaw},
          {.position = above, .yaw = from.yaw, .max_speed = config_.climb_speed_mps}};
      std::vector<Eigen::Vector2d> via{config_.home};
      if (config_.router) {
        try {
          via = config_.router->route(p.head<2>(), config_.home);
        } catch (const std::runtime_error& e) {
          // Inside a zone or outside the fence already: the shortest way out is the way home.
          reason_ += " (straight: " + std::string(e.what()) + ")";
        }
      }
      for (const Eigen::Vector2d& q : via) {
        path.push_back({.position = {q.x(), q.y(), altitude}, .yaw = from.yaw, .max_speed = config_.return_speed_mps});
      }
      segment_ = std::make_shared<const flight::WaypointPath>(std::move(path), config_.limits);
      return;
    }
    case FlightState::holding:
    case FlightState::failsafe:
    case FlightState::idle:
    case FlightState::landed:
      segment_ = hover(p, from.yaw);
      return;
  }
}

}  // namespace sunfleet::vehicle
