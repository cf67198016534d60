#pragma once
// The mission on the station: the thin shell that carries out what Mission decides. Each step()
// reads the coverage the inspection wrote to the station database, gives Mission the fleet's
// telemetry, saves every new plan in the database before it is sent, sends plans (each on its
// own thread: FleetLink::dispatch blocks until the answer) and commands, logs what moved from
// whom to whom, and keeps the mission's record (running, paused, completed, aborted) up to date.

#include <chrono>
#include <filesystem>
#include <functional>
#include <future>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sunfleet/mission/mission.hpp"
#include "sunfleet/report_store/report_store.hpp"
#include "sunfleet/station/fleet_link.hpp"

namespace sunfleet::mission {

/// Something the operator may want to see, as the log has it.
struct RunnerEvent {
  enum class Kind { note, reassignment, dispatch, command };
  Kind kind = Kind::note;
  std::string vehicle_id;  ///< empty for the fleet
  std::string text;
};

/// "note", "reassignment", "dispatch", "command".
std::string_view to_string(RunnerEvent::Kind kind);

struct RunnerConfig {
  /// How often the coverage is read back from the store.
  std::chrono::milliseconds coverage_period{200};
  std::function<void(const RunnerEvent&)> on_event{};
};

/// Not thread-safe: step() and the fleet-wide commands from one thread. Not movable.
class MissionRunner {
 public:
  /// Opens its own connection to `store` (the file the inspection writes). Throws what
  /// ReportStore throws.
  MissionRunner(station::FleetLink& link, Mission& mission, const std::filesystem::path& store,
                RunnerConfig config = {});
  /// Waits for the dispatches still on their way (each ends within the dispatch policy).
  ~MissionRunner();
  MissionRunner(const MissionRunner&) = delete;
  MissionRunner& operator=(const MissionRunner&) = delete;

  /// Carries out `actions` (those of Mission::start, say) now.
  void carry_out(Actions actions);
  /// One round: answers, coverage, update, actions. Call every 100 ms or so.
  void step();

  /// Pause / resume / abort (return home and land) / return home every drone online, and the
  /// mission with them.
  void pause();
  void resume();
  void abort();
  void return_home();

  Progress progress() const { return mission_.progress(link_.fleet().snapshot()); }
  /// Each re-plan's time from noticing its cause to the last of its plans accepted, s.
  const std::vector<double>& replan_latencies_s() const { return latencies_; }

 private:
  struct Pending {
    std::future<station::DispatchResult> answer;
    std::optional<std::size_t> replan;  ///< index into replans_
  };
  struct Replan {
    station::TimePoint noticed;
    std::size_t waiting = 0;  ///< its dispatches not answered yet
  };

  void report(RunnerEvent::Kind kind, const std::string& vehicle, const std::string& text) const;
  void record_state(report_store::MissionState state);
  void command_all(station::CommandKind kind);

  station::FleetLink& link_;
  Mission& mission_;
  report_store::ReportStore store_;
  RunnerConfig config_;
  std::vector<Pending> pending_;
  std::vector<Replan> replans_;
  std::vector<double> latencies_;
  std::map<std::string, station::TimePoint> lost_at_;  ///< the registry's loss of each drone
  station::TimePoint next_coverage_{};
  bool recorded_end_ = false;
};

}  // namespace sunfleet::mission
