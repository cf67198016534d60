#include "sunfleet/station/dispatcher.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace sunfleet::station {

std::string_view to_string(DispatchOutcome outcome) {
  switch (outcome) {
    case DispatchOutcome::accepted: return "accepted";
    case DispatchOutcome::rejected: return "rejected";
    case DispatchOutcome::timed_out: return "timed_out";
  }
  return "unknown";
}

Dispatcher::Dispatcher(DispatchPolicy policy) : policy_(policy) {
  if (policy_.ack_timeout.count() <= 0) {
    throw std::invalid_argument("dispatcher: ack_timeout must be positive, got " +
                                std::to_string(policy_.ack_timeout.count()) + " ms");
  }
  if (policy_.attempts < 1) {
    throw std::invalid_argument("dispatcher: attempts must be at least 1, got " +
                                std::to_string(policy_.attempts));
  }
}

void Dispatcher::begin(const std::string& vehicle_id, Plan plan, TimePoint now) {
  if (vehicle_id.empty()) throw std::invalid_argument("dispatcher: plan without a vehicle id");
  if (plan.plan_id.empty())
    throw std::invalid_argument("dispatcher: plan for " + vehicle_id + " without a plan id");
  if (const auto it = pending_.find(vehicle_id); it != pending_.end()) {
    throw std::invalid_argument("dispatcher: plan '" + it->second.plan.plan_id + "' for " +
                                vehicle_id + " is still waiting for its answer");
  }
  finished_.erase(vehicle_id);
  pending_.emplace(vehicle_id, Pending{.plan = std::move(plan),
                                       .attempts = 1,
                                       .started = now,
                                       .deadline = now + policy_.ack_timeout});
}

bool Dispatcher::on_ack(const PlanAck& ack, TimePoint now) {
  const auto it = pending_.find(ack.vehicle_id);
  if (it == pending_.end() || it->second.plan.plan_id != ack.plan_id) return false;
  const Pending done = std::move(it->second);
  pending_.erase(it);
  finish(ack.vehicle_id, done, ack.accepted ? DispatchOutcome::accepted : DispatchOutcome::rejected,
         ack.accepted ? std::string() : ack.reason, now);
  return true;
}

bool Dispatcher::on_plan_held(const std::string& vehicle_id, const std::string& plan_id, TimePoint now) {
  const auto it = pending_.find(vehicle_id);
  if (it == pending_.end() || plan_id.empty() || it->second.plan.plan_id != plan_id) return false;
  const Pending done = std::move(it->second);
  pending_.erase(it);
  finish(vehicle_id, done, DispatchOutcome::accepted, "no answer heard; its telemetry holds the plan", now);
  return true;
}

std::vector<PlanWrite> Dispatcher::poll(TimePoint now) {
  std::vector<PlanWrite> writes;
  for (auto it = pending_.begin(); it != pending_.end();) {
    Pending& p = it->second;
    if (now < p.deadline) {
      ++it;
    } else if (p.attempts < policy_.attempts) {
      ++p.attempts;
      p.deadline = now + policy_.ack_timeout;
      writes.push_back({it->first, p.plan});
      ++it;
    } else {
      finish(it->first, p, DispatchOutcome::timed_out, {}, now);
      it = pending_.erase(it);
    }
  }
  return writes;
}

std::optional<TimePoint> Dispatcher::next_deadline() const {
  if (pending_.empty()) return std::nullopt;
  return std::min_element(
             pending_.begin(), pending_.end(),
             [](const auto& a, const auto& b) { return a.second.deadline < b.second.deadline; })
      ->second.deadline;
}

bool Dispatcher::pending(const std::string& vehicle_id) const {
  return pending_.contains(vehicle_id);
}

std::optional<DispatchResult> Dispatcher::take_result(const std::string& vehicle_id) {
  const auto it = finished_.find(vehicle_id);
  if (it == finished_.end()) return std::nullopt;
  DispatchResult result = std::move(it->second);
  finished_.erase(it);
  return result;
}

void Dispatcher::finish(const std::string& vehicle_id, const Pending& pending,
                        DispatchOutcome outcome, std::string reason, TimePoint now) {
  finished_[vehicle_id] = {.vehicle_id = vehicle_id,
                           .plan_id = pending.plan.plan_id,
                           .outcome = outcome,
                           .reason = std::move(reason),
                           .attempts = pending.attempts,
                           .started = pending.started,
                           .finished = now};
}

}  // namespace sunfleet::station
