#pragma once

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include <sunfleet/fleet/contract.hpp>
#include <sunfleet/station/clock.hpp>

namespace sunfleet::station {

using fleet::FlightState;
using fleet::to_string;

/// One telemetry sample of a vehicle: what the station keeps of the Telemetry topic.
struct Telemetry {
  std::string vehicle_id;
  double stamp_s = 0.0;  ///< sim time of the state, s
  FlightState state = FlightState::idle;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();    ///< world ENU, m
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();  ///< world ENU, m/s
  Eigen::Vector3d attitude_rad = Eigen::Vector3d::Zero();  ///< roll, pitch, yaw, rad
  double battery_percent = 0.0;                            ///< state of charge, 0..100 %
  std::string plan_id;                                     ///< the loaded plan, empty without one
  int waypoint_index = -1;        ///< index of the waypoint being flown to, -1 without a plan
  double tracking_error_m = 0.0;  ///< distance from the reference trajectory, m
  Eigen::Vector3d reference_m = Eigen::Vector3d::Zero();  ///< position the controller tracks, m
  /// Achieved u1 thrust (N), u2..u4 roll, pitch, yaw torques (N m); zero on the ground.
  Eigen::Vector4d inputs = Eigen::Vector4d::Zero();
};

/// Whether the station still hears a vehicle. Late is not lost: a vehicle whose telemetry is late
/// (a busy machine, a congested link) is degraded and keeps its work; only a vehicle not heard
/// for the link-loss time, or one that said it leaves, is lost.
enum class Link { online, degraded, lost };

std::string_view to_string(Link link);

/// How far a vehicle is through its plan, from its telemetry.
struct PlanProgress {
  std::string plan_id;      ///< empty: no plan loaded
  int waypoint_index = -1;  ///< the waypoint being flown to, -1 without a plan
  /// Waypoints of the plan; 0 when the station does not know the plan (it was sent by another
  /// station, or before this one started).
  std::size_t total = 0;
  /// The vehicle has flown every waypoint of this plan: it reports the plan's length as its
  /// waypoint index, after having reported a smaller one since the station gave it the plan
  /// (so that an earlier flight of a plan sent again under the same id does not count).
  bool complete = false;
};

struct VehicleStatus {
  Telemetry telemetry;  ///< the latest sample
  Link link = Link::online;
  std::string link_reason;  ///< why the vehicle is degraded or lost; empty while online
  /// Two live vehicles publish telemetry under this id (their samples alternate between two
  /// writers): its position is either one's, and it must not be commanded.
  bool duplicate = false;
  TimePoint first_seen{};   ///< station clock at its first sample
  TimePoint last_seen{};    ///< station clock at its latest sample
  std::uint64_t samples = 0;
  PlanProgress progress;
};

enum class FleetEventKind {
  discovered,     ///< first sample of a vehicle
  state_changed,  ///< its flight state changed (previous says from what)
  progress,       ///< its plan or waypoint index changed
  degraded,       ///< telemetry late or its writer's liveliness lost (reason says which)
  lost,           ///< not heard for the link-loss time, or it left (reason says which)
  reappeared,     ///< a sample of a degraded or lost vehicle
  duplicate_id,        ///< two live writers publish under its id (reason says so)
  duplicate_resolved,  ///< only one of them is left
};

std::string_view to_string(FleetEventKind kind);

/// A change the station saw, for a CLI or a GUI to show.
struct FleetEvent {
  FleetEventKind kind = FleetEventKind::discovered;
  std::string vehicle_id;
  TimePoint at{};                         ///< station clock
  double stamp_s = 0.0;                   ///< sim time of the vehicle's latest sample, s
  FlightState state = FlightState::idle;  ///< the state after the event
  std::optional<FlightState> previous;    ///< state_changed: the state before
  PlanProgress progress;                  ///< after the event
  std::string reason;                     ///< degraded, lost, duplicate_id: why
};

/// The transport's opaque id of one vehicle's telemetry stream (the DDS instance handle), which
/// the transport's "stream ended" signal names instead of a vehicle id.
using StreamKey = std::array<std::uint8_t, 16>;
/// The transport's opaque id of the writer that sent a sample (the DDS publication handle).
using WriterKey = std::array<std::uint8_t, 16>;

struct RegistryConfig {
  /// A vehicle whose latest sample is older than this on the station clock is degraded: shown
  /// as such, given no new work, its work kept. Fast DDS 2.9 reports the end of a writer's
  /// AUTOMATIC liveliness lease only when no other participant asserts the same kind (fixed
  /// upstream in Fast DDS PR 4501), so the age of the latest sample is what notices a silent
  /// vehicle. 1.5 s is two telemetry leases (2 × 1 s) and 75 samples at 50 Hz.
  std::chrono::milliseconds degraded_after{1500};
  /// A vehicle not heard for this long is lost, and its work goes to others: the link-loss time,
  /// PX4's COM_DL_LOSS_T (10 s by default). A stream that ended with a dispose (the vehicle
  /// stopped cleanly) is lost at once.
  std::chrono::milliseconds lost_after{10000};
};

/// The vehicles the station knows, built from their telemetry. Every method is thread-safe (one
/// mutex); the time of each input is given by the caller, so tests drive it with a fake clock.
/// Every change is queued as a FleetEvent: drain them regularly (drain_events / wait_events).
class FleetRegistry {
 public:
  /// Throws std::invalid_argument for a degraded_after that is not positive or a lost_after
  /// below it.
  explicit FleetRegistry(RegistryConfig config = {});

  /// A sample received at `now`. `stream` identifies its stream for stream_ended(), `writer` the
  /// writer that sent it (for duplicate ids). Throws std::invalid_argument for an empty vehicle
  /// id.
  void ingest(const Telemetry& sample, TimePoint now, std::optional<StreamKey> stream = {},
              std::optional<WriterKey> writer = {});
  /// The stream of some vehicle ended: disposed (`left`: the vehicle stopped cleanly, lost at
  /// once), or its writer lost liveliness or went away (degraded: a frozen process and a killed
  /// one look alike until the link-loss time passes). Unknown streams are ignored: they never
  /// carried a sample.
  void stream_ended(const StreamKey& stream, std::string_view reason, bool left, TimePoint now);
  /// Marks online vehicles whose latest sample is older than degraded_after as degraded, those
  /// older than lost_after as lost, and ends duplicates no longer alternating.
  void expire(TimePoint now);
  /// The plan the station gave a vehicle, so that its progress knows the plan's length.
  void set_plan(const std::string& vehicle_id, const std::string& plan_id, std::size_t waypoints);

  /// Every vehicle, sorted by id.
  std::vector<VehicleStatus> snapshot() const;
  std::optional<VehicleStatus> find(const std::string& vehicle_id) const;

  /// The events queued since the last call, oldest first.
  std::vector<FleetEvent> drain_events();
  /// Like drain_events(), but waits up to `timeout` (real time) for one when none is queued.
  std::vector<FleetEvent> wait_events(std::chrono::milliseconds timeout);

 private:
  struct Record {
    VehicleStatus status;
    /// Plan lengths by plan id, from set_plan().
    std::map<std::string, std::size_t> plan_lengths;
    /// The current plan was seen unfinished since set_plan(), for PlanProgress::complete.
    bool plan_started = false;
    std::optional<WriterKey> last_writer;
    /// When the writer of its samples changed, within degraded_after: one change is a vehicle
    /// restarted, two or more are two vehicles taking turns.
    std::vector<TimePoint> writer_changes;
  };

  void degrade(Record& record, std::string reason, TimePoint now);
  void lose(Record& record, std::string reason, TimePoint now);
  void track_writer(Record& record, const WriterKey& writer, TimePoint now);
  void forget_old_changes(Record& record, TimePoint now);
  void push(FleetEventKind kind, const Record& record, TimePoint now,
            std::optional<FlightState> previous = {}, std::string reason = {});
  static void update_progress(Record& record);

  RegistryConfig config_;
  mutable std::mutex mutex_;
  std::condition_variable queued_;
  std::map<std::string, Record> vehicles_;
  std::map<StreamKey, std::string> streams_;
  std::vector<FleetEvent> events_;
};

}  // namespace sunfleet::station
