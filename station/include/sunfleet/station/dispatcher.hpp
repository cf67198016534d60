#pragma once

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <sunfleet/station/clock.hpp>
#include <sunfleet/station/plan.hpp>

namespace sunfleet::station {

struct DispatchPolicy {
  /// How long to wait for the vehicle's answer after each write of the plan.
  std::chrono::milliseconds ack_timeout{2000};
  /// Writes of the plan before giving up (the first included).
  int attempts = 3;
};

enum class DispatchOutcome { accepted, rejected, timed_out };

std::string_view to_string(DispatchOutcome outcome);

/// A vehicle's answer to a plan (the MissionAck topic).
struct PlanAck {
  std::string vehicle_id;
  std::string plan_id;
  bool accepted = false;
  std::string reason;  ///< why it was rejected
};

struct DispatchResult {
  std::string vehicle_id;
  std::string plan_id;
  DispatchOutcome outcome = DispatchOutcome::timed_out;
  /// The vehicle's reason for a rejection; for an acceptance known from telemetry, that.
  std::string reason;
  int attempts = 0;    ///< writes of the plan made
  TimePoint started{};
  TimePoint finished{};
};

/// A plan to write to a vehicle now.
struct PlanWrite {
  std::string vehicle_id;
  Plan plan;
};

/// Hands plans to vehicles and waits for their answers, retrying on silence. Pure: it never
/// writes nor waits itself. The caller writes what begin() and poll() ask for, feeds the answers
/// to on_ack() and calls poll() at next_deadline(). Not thread-safe; one instance per station.
class Dispatcher {
 public:
  /// Throws std::invalid_argument for a non-positive ack_timeout or attempts.
  explicit Dispatcher(DispatchPolicy policy = {});

  /// Starts dispatching `plan` to `vehicle_id`: the caller writes it now (attempt 1). Throws
  /// std::invalid_argument for an empty vehicle or plan id, or while a dispatch to that vehicle
  /// is pending.
  void begin(const std::string& vehicle_id, Plan plan, TimePoint now);
  /// An answer from a vehicle; true when it answered a pending dispatch, which then finishes.
  /// Answers to other plans (an older one, another station's) and repeated answers are ignored.
  bool on_ack(const PlanAck& ack, TimePoint now);
  /// The plan a vehicle's telemetry says it holds; true when that is the plan a pending dispatch
  /// waits on, which then finishes accepted. An answer can be lost where telemetry is not (the
  /// ack topic is volatile: an ack written before the vehicle matched this station's reader is
  /// never delivered), and a vehicle holds only a plan it accepted.
  bool on_plan_held(const std::string& vehicle_id, const std::string& plan_id, TimePoint now);
  /// The plans whose answer is overdue and that have attempts left, to write again now; those
  /// out of attempts finish timed out.
  std::vector<PlanWrite> poll(TimePoint now);
  /// Forgets a pending dispatch without a result, for a plan that could not be written at all.
  void cancel(const std::string& vehicle_id) { pending_.erase(vehicle_id); }
  /// When poll() has work next; std::nullopt while nothing is pending.
  std::optional<TimePoint> next_deadline() const;

  bool pending(const std::string& vehicle_id) const;
  /// The finished dispatch to `vehicle_id`, handed out once.
  std::optional<DispatchResult> take_result(const std::string& vehicle_id);

  const DispatchPolicy& policy() const { return policy_; }

 private:
  struct Pending {
    Plan plan;
    int attempts = 1;
    TimePoint started;
    TimePoint deadline;
  };

  void finish(const std::string& vehicle_id, const Pending& pending, DispatchOutcome outcome,
              std::string reason, TimePoint now);

  DispatchPolicy policy_;
  std::map<std::string, Pending> pending_;
  std::map<std::string, DispatchResult> finished_;
};

}  // namespace sunfleet::station
