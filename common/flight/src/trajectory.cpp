#include "sunfleet/flight/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace sunfleet::flight {

namespace {

/// The quintic's peak ds/dτ and d²s/dτ²: a segment of length d flown in T seconds peaks
/// at 15/8 d/T m/s and 10/√3 d/T² m/s².
constexpr double kPeakFirstDerivative = 15.0 / 8.0;
constexpr double kPeakSecondDerivative = 10.0 / std::numbers::sqrt3;
/// Keeps a segment between coincident waypoints from dividing by zero, s.
constexpr double kMinSegmentTime = 0.1;

void require_finite(double v, const std::string& what) {
  if (!std::isfinite(v)) {
    throw std::invalid_argument(what + " must be finite, got " + std::to_string(v));
  }
}

void require_finite(const Eigen::Vector3d& v, const std::string& what) {
  if (!v.allFinite()) {
    throw std::invalid_argument(what + " must be finite, got (" + std::to_string(v.x()) + ", " +
                                std::to_string(v.y()) + ", " + std::to_string(v.z()) + ")");
  }
}

void require_positive(double v, const std::string& what) {
  require_finite(v, what);
  if (v <= 0.0) throw std::invalid_argument(what + " must be positive, got " + std::to_string(v));
}

Reference hover(const Eigen::Vector3d& position, double yaw) {
  Reference r;
  r.position = position;
  r.yaw = yaw;
  return r;
}

/// Rest-to-rest move from (`from`, `yaw_from`) to (`to`, `yaw_to`) in T seconds, at time
/// t since it started.
Reference quintic_move(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double yaw_from,
                       double yaw_to, double t, double T) {
  const Quintic q = quintic(t / T);
  const Eigen::Vector3d delta = to - from;
  const double dyaw = yaw_to - yaw_from;
  const double rate = q.ds / T;
  const double accel = q.dds / (T * T);
  Reference r;
  r.position = from + q.s * delta;
  r.velocity = rate * delta;
  r.acceleration = accel * delta;
  r.yaw = yaw_from + q.s * dyaw;
  r.yaw_rate = rate * dyaw;
  r.yaw_acceleration = accel * dyaw;
  return r;
}

}  // namespace

Quintic quintic(double tau) {
  const double c = std::clamp(tau, 0.0, 1.0);
  const double c2 = c * c;
  const double c3 = c2 * c;
  return {.s = c3 * (10.0 - 15.0 * c + 6.0 * c2),
          .ds = 30.0 * c2 * (1.0 - 2.0 * c + c2),
          .dds = 60.0 * c * (1.0 - 3.0 * c + 2.0 * c2),
          .integral = c2 * c2 * (2.5 - 3.0 * c + c2) + std::max(tau - 1.0, 0.0)};
}

TakeoffHover::TakeoffHover(const Eigen::Vector3d& start, double altitude, double climb_time,
                           double yaw)
    : start_(start), altitude_(altitude), climb_time_(climb_time), yaw_(yaw) {
  require_finite(start, "TakeoffHover start");
  require_finite(altitude, "TakeoffHover altitude");
  require_positive(climb_time, "TakeoffHover climb_time");
  require_finite(yaw, "TakeoffHover yaw");
}

Reference TakeoffHover::at(double t) const {
  return quintic_move(start_, {start_.x(), start_.y(), altitude_}, yaw_, yaw_, t, climb_time_);
}

Helix::Helix(const Eigen::Vector3d& center, double radius, double angular_rate, double climb_rate,
             double duration, double ramp_time)
    : center_(center),
      radius_(radius),
      rate_(angular_rate),
      climb_(climb_rate),
      duration_(duration),
      ramp_(ramp_time) {
  require_finite(center, "Helix center");
  require_positive(radius, "Helix radius");
  require_finite(angular_rate, "Helix angular_rate");
  require_finite(climb_rate, "Helix climb_rate");
  require_positive(duration, "Helix duration");
  require_positive(ramp_time, "Helix ramp_time");
}

Reference Helix::at(double t) const {
  // The rates follow the quintic, so angle and height are its integral times the rate.
  const Quintic q = quintic(std::min(t, duration_) / ramp_);
  const double angle = rate_ * ramp_ * q.integral;
  const double angle_rate = rate_ * q.s;
  const double angle_accel = rate_ * q.ds / ramp_;
  const Eigen::Vector3d radial(std::cos(angle), std::sin(angle), 0.0);
  const Eigen::Vector3d tangential(-radial.y(), radial.x(), 0.0);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();

  Reference r;
  r.position = center_ + radius_ * radial + climb_ * ramp_ * q.integral * up;
  if (t <= duration_) {
    r.velocity = radius_ * angle_rate * tangential + climb_ * q.s * up;
    r.acceleration = radius_ * angle_accel * tangential -
                     radius_ * angle_rate * angle_rate * radial + climb_ * q.ds / ramp_ * up;
  }
  return r;
}

WaypointPath::WaypointPath(std::vector<Waypoint> waypoints, const MotionLimits& limits)
    : waypoints_(std::move(waypoints)) {
  if (waypoints_.empty()) throw std::invalid_argument("WaypointPath: the waypoint list is empty");
  require_positive(limits.max_speed, "WaypointPath max_speed");
  require_positive(limits.max_acceleration, "WaypointPath max_acceleration");
  require_positive(limits.max_yaw_rate, "WaypointPath max_yaw_rate");
  for (std::size_t i = 0; i < waypoints_.size(); ++i) {
    const std::string name = "WaypointPath waypoint " + std::to_string(i);
    require_finite(waypoints_[i].position, name + " position");
    require_finite(waypoints_[i].yaw, name + " yaw");
    require_finite(waypoints_[i].hold, name + " hold");
    if (waypoints_[i].hold < 0.0) {
      throw std::invalid_argument(name + " hold must not be negative, got " +
                                  std::to_string(waypoints_[i].hold));
    }
    require_finite(waypoints_[i].max_speed, name + " max_speed");
    if (waypoints_[i].max_speed < 0.0) {
      throw std::invalid_argument(name + " max_speed must not be negative, got " +
                                  std::to_string(waypoints_[i].max_speed));
    }
  }

  const std::size_t segments = waypoints_.size() - 1;
  start_.reserve(segments);
  duration_.reserve(segments);
  yaw_.reserve(waypoints_.size());
  yaw_.push_back(waypoints_.front().yaw);
  double t = waypoints_.front().hold;
  for (std::size_t i = 0; i < segments; ++i) {
    const double d = (waypoints_[i + 1].position - waypoints_[i].position).norm();
    const double dyaw = wrap_angle(waypoints_[i + 1].yaw - yaw_[i]);
    const double cap = waypoints_[i + 1].max_speed;
    const double speed = cap > 0.0 ? std::min(cap, limits.max_speed) : limits.max_speed;
    const double T = std::max({kPeakFirstDerivative * d / speed,
                               std::sqrt(kPeakSecondDerivative * d / limits.max_acceleration),
                               kPeakFirstDerivative * std::abs(dyaw) / limits.max_yaw_rate,
                               kMinSegmentTime});
    yaw_.push_back(yaw_[i] + dyaw);
    start_.push_back(t);
    duration_.push_back(T);
    t += T + waypoints_[i + 1].hold;
  }
}

Reference WaypointPath::at(double t) const {
  if (start_.empty()) return hover(waypoints_.front().position, yaw_.front());
  // Before the first segment starts, segment 0 at negative time is its start at rest.
  const auto next = std::upper_bound(start_.begin(), start_.end(), t);
  const auto i = static_cast<std::size_t>(std::max(next - start_.begin(), std::ptrdiff_t{1}) - 1);
  return quintic_move(waypoints_[i].position, waypoints_[i + 1].position, yaw_[i], yaw_[i + 1],
                      t - start_[i], duration_[i]);
}

double WaypointPath::duration() const {
  return arrival_time(waypoints_.size() - 1) + waypoints_.back().hold;
}

std::size_t WaypointPath::target_index(double t) const {
  if (t >= duration()) return waypoints_.size();
  return static_cast<std::size_t>(std::upper_bound(start_.begin(), start_.end(), t) -
                                  start_.begin());
}

double WaypointPath::arrival_time(std::size_t i) const {
  if (i >= waypoints_.size()) {
    throw std::invalid_argument("WaypointPath::arrival_time: waypoint " + std::to_string(i) +
                                " does not exist, the path has " +
                                std::to_string(waypoints_.size()));
  }
  return i == 0 ? 0.0 : start_[i - 1] + duration_[i - 1];
}

Brake::Brake(const Reference& from, const MotionLimits& limits) : from_(from) {
  require_finite(from.position, "Brake position");
  require_finite(from.velocity, "Brake velocity");
  require_finite(from.yaw, "Brake yaw");
  require_finite(from.yaw_rate, "Brake yaw_rate");
  require_positive(limits.max_acceleration, "Brake max_acceleration");
  require_positive(limits.max_yaw_rate, "Brake max_yaw_rate");
  // Velocity v0 (1 − s(τ)) decelerates at most 15/8 |v0| / T.
  duration_ = std::max({kPeakFirstDerivative * from.velocity.norm() / limits.max_acceleration,
                        kPeakFirstDerivative * std::abs(from.yaw_rate) / limits.max_yaw_rate,
                        kMinSegmentTime});
}

Reference Brake::at(double t) const {
  const double T = duration_;
  const double tau = std::max(t, 0.0) / T;
  const Quintic q = quintic(tau);
  // Position is the integral of v0 (1 − s): v0 T (τ − ∫s), which is v0 T / 2 once stopped;
  // `coast` is that as seconds at the initial velocity.
  const double coast = T * (std::min(tau, 1.0) - std::min(q.integral, 0.5));
  Reference r;
  r.position = from_.position + coast * from_.velocity;
  r.velocity = (1.0 - q.s) * from_.velocity;
  r.acceleration = -q.ds / T * from_.velocity;
  r.yaw = from_.yaw + coast * from_.yaw_rate;
  r.yaw_rate = (1.0 - q.s) * from_.yaw_rate;
  r.yaw_acceleration = -q.ds / T * from_.yaw_rate;
  return r;
}

SampledTrajectory::SampledTrajectory(std::shared_ptr<const Trajectory> original, double dt, double until)
    : original_(std::move(original)), dt_(dt), inv_dt_(1.0 / dt) {
  if (!original_) throw std::invalid_argument("SampledTrajectory: no trajectory to sample");
  require_positive(dt, "SampledTrajectory dt");
  require_finite(until, "SampledTrajectory until");
  const auto steps = static_cast<std::size_t>(std::max(0.0, std::ceil(until * inv_dt_))) + 1;
  table_.reserve(steps);
  // t = k·dt as the closed loop computes it, so that its lookups hit.
  for (std::size_t k = 0; k < steps; ++k) table_.push_back(original_->at(static_cast<double>(k) * dt_));
}

Reference SampledTrajectory::at(double t) const {
  const double k = t * inv_dt_ + 0.5;
  if (k >= 0.0 && k < static_cast<double>(table_.size())) {
    const auto i = static_cast<std::size_t>(k);
    if (static_cast<double>(i) * dt_ == t) return table_[i];
  }
  return original_->at(t);
}

std::shared_ptr<const WaypointPath> inspection_sweep() {
  // Rows 5 m long, 1.5 m apart: the rows exercise x, the turns y, the climb onto the last
  // row z. The final hover gives the run a settling phase.
  const std::vector<Waypoint> sweep = {
      {.position = {0.0, 0.0, 2.0}},
      {.position = {5.0, 0.0, 2.0}},
      {.position = {5.0, 1.5, 2.0}},
      {.position = {0.0, 1.5, 2.0}},
      {.position = {0.0, 3.0, 2.5}},
      {.position = {5.0, 3.0, 2.5}, .hold = 1.0},
  };
  return std::make_shared<const WaypointPath>(
      sweep, MotionLimits{.max_speed = 2.0, .max_acceleration = 1.5, .max_yaw_rate = 1.0});
}

}  // namespace sunfleet::flight
