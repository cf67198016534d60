#include "sunfleet/station/station_node.hpp"

#include <atomic>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <stop_token>
#include <thread>

#include <sunfleet/dds/contract.hpp>
#include <sunfleet/dds/participant.hpp>
#include <sunfleet/station/sample_checks.hpp>
#include <sunfleet/log/log.hpp>
#include <sunfleet/station/from_msg.hpp>

namespace sunfleet::station {
namespace {

namespace sd = dds_io;

std::string ended_reason(sd::InstanceState state) {
  return state == sd::InstanceState::disposed ? "left: it disposed its telemetry"
                                              : "liveliness lost: no live telemetry writer";
}

}  // namespace

struct StationNode::Impl {
  explicit Impl(StationConfig c)
      : config(std::move(c)),
        registry(config.registry),
        dispatcher(config.dispatch),
        sequencer(config.first_command_seq != 0
                      ? config.first_command_seq
                      : first_sequence_at(std::chrono::system_clock::now())),
        participant(sd::ParticipantConfig{
            .domain = config.domain,
            .profile = config.profile.empty() ? std::string(sd::default_profile) : config.profile,
            .qos_file = {},
            .name = "sunfleet-station",
            .on_peer = {},
            .security = config.security}),
        plans(participant.writer<msg::MissionPlan>()),
        commands(participant.writer<msg::Command>()),
        acks(participant.reader<msg::MissionAck>(
            {.on_sample = [this](const msg::MissionAck& a, const sd::SampleInfo&) { on_ack(a); }})),
        telemetry(participant.reader<msg::Telemetry>(
            {.on_sample =
                 [this](const msg::Telemetry& t, const sd::SampleInfo& info) { on_telemetry(t, info); },
             .on_instance_state =
                 [this](const sd::SampleInfo& info) {
                   registry.stream_ended(info.instance, ended_reason(info.instance_state),
                                         info.instance_state == sd::InstanceState::disposed,
                                         Clock::now());
                 },
             .on_matched = [this](const sd::MatchEvent& e) { on_telemetry_writer(e); },
             .on_liveliness_changed =
                 [this](const sd::LivelinessEvent& e) {
                   log->debug("telemetry writers: {} alive ({:+}), {} not alive ({:+})", e.alive,
                              e.alive_change, e.not_alive, e.not_alive_change);
                 },
             .on_deadline_missed = {}})),
        housekeeping([this](std::stop_token stop) { expire_until(stop); }) {}

  void on_ack(const msg::MissionAck& a) {
    const PlanAck ack{.vehicle_id = a.vehicle_id().to_string(),
                      .plan_id = a.plan_id(),
                      .accepted = a.accepted(),
                      .reason = a.reason()};
    bool answered = false;
    {
      const std::lock_guard lock(mutex);
      answered = dispatcher.on_ack(ack, Clock::now());
    }
    if (answered) {
      answer.notify_all();
    } else {
      log->debug("ack of {} for plan '{}' answers no pending dispatch", ack.vehicle_id,
                 ack.plan_id);
    }
  }

  void on_telemetry_writer(const sd::MatchEvent& e) {
    const std::lock_guard lock(writers_mutex);
    if (e.change > 0) {
      unheard_writers.insert(e.remote);
    } else if (e.change < 0) {
      unheard_writers.erase(e.remote);
    }
    unheard_count = static_cast<int>(unheard_writers.size());
  }

  void on_telemetry(const msg::Telemetry& m, const sd::SampleInfo& info) {
    // The counts keep this callback free of locks while no writer is new and no plan is out.
    if (unheard_count.load(std::memory_order_relaxed) > 0) {
      const std::lock_guard lock(writers_mutex);
      if (unheard_writers.erase(info.writer) > 0) last_writer_heard = Clock::now();
      unheard_count = static_cast<int>(unheard_writers.size());
    }
    std::optional<std::string> problem;
    Telemetry t;
    try {
      t = from_msg(m);
      problem = telemetry_problem(t);
    } catch (const std::exception& e) {
      problem = e.what();
    }
    if (!problem) {
      const TimePoint now = Clock::now();
      registry.ingest(t, now, info.instance, info.writer);
      if (dispatches_out.load(std::memory_order_relaxed) > 0) {
        bool answered = false;
        {
          const std::lock_guard lock(mutex);
          answered = dispatcher.on_plan_held(t.vehicle_id, t.plan_id, now);
        }
        if (answered) answer.notify_all();
      }
      return;
    }
    std::uint64_t count = 0;
    {
      const std::lock_guard lock(refused_mutex);
      count = ++refused.count;
      refused.last_vehicle = m.vehicle_id().to_string();
      refused.last_reason = *problem;
    }
    // Logged the first time and then every 100th, so a flood cannot flood the log too.
    if (count == 1 || count % 100 == 0) {
      log->warn("telemetry sample of '{}' refused ({} so far): {}", m.vehicle_id().to_string(), count, *problem);
    }
  }

  void expire_until(const std::stop_token& stop) {
    std::mutex sleep_mutex;
    std::condition_variable_any wake;
    std::unique_lock lock(sleep_mutex);
    for (;;) {
      wake.wait_for(lock, stop, config.housekeeping_period, [] { return false; });
      if (stop.stop_requested()) return;
      registry.expire(Clock::now());
    }
  }

  /// The sim time to stamp an outgoing sample with: the vehicle's latest, 0 before any.
  double stamp_for(const std::string& vehicle_id) const {
    const auto status = registry.find(vehicle_id);
    return status ? status->telemetry.stamp_s : 0.0;
  }

  /// Discovery of the vehicles already flying, from the station's start: a participant that
  /// missed the initial announcements is found at the next one, which the shipped profiles send
  /// every second; two periods.
  static constexpr auto kIdentitySettle = std::chrono::milliseconds(2000);
  /// After a writer's first sample, long enough for two writers on one id to alternate a few
  /// times at the default 50 Hz telemetry (a vehicle sending below 8 Hz may alternate later).
  static constexpr auto kAlternation = std::chrono::milliseconds(250);

  StationConfig config;
  TimePoint started = Clock::now();
  std::shared_ptr<spdlog::logger> log = sunfleet::log::get("station");
  std::mutex writers_mutex;
  /// Telemetry writers matched and not heard yet, and their number.
  std::set<sd::Handle> unheard_writers;
  std::atomic<int> unheard_count{0};
  TimePoint last_writer_heard{};
  FleetRegistry registry;
  /// Guards dispatcher and sequencer; `answer` signals a finished dispatch.
  std::mutex mutex;
  /// Calls of dispatch() under way.
  std::atomic<int> dispatches_out{0};
  std::condition_variable answer;
  Dispatcher dispatcher;
  CommandSequencer sequencer;
  mutable std::mutex refused_mutex;
  RefusedSamples refused;
  /// The last plan each vehicle accepted, as it was written.
  std::map<std::string, msg::MissionPlan> accepted;
  // DDS last, so that no callback outlives what it touches; the thread stops first.
  sd::Participant participant;
  sd::Writer<msg::MissionPlan> plans;
  sd::Writer<msg::Command> commands;
  sd::Reader<msg::MissionAck> acks;
  sd::Reader<msg::Telemetry> telemetry;
  std::jthread housekeeping;
};

StationNode::StationNode(StationConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {
  impl_->log->info("station on domain {}", impl_->participant.domain());
}

StationNode::~StationNode() = default;

FleetRegistry& StationNode::fleet() { return impl_->registry; }
const FleetRegistry& StationNode::fleet() const { return impl_->registry; }
int StationNode::domain() const { return impl_->participant.domain(); }
const std::string& StationNode::profile() const { return impl_->participant.profile(); }
const std::optional<dds_io::Security>& StationNode::security() const {
  return impl_->config.security;
}

RefusedSamples StationNode::refused() const {
  const std::lock_guard lock(impl_->refused_mutex);
  return impl_->refused;
}

void StationNode::settle_identities(std::chrono::milliseconds timeout) {
  Impl& s = *impl_;
  const TimePoint end = Clock::now() + timeout;
  for (;;) {
    const TimePoint now = Clock::now();
    bool settled = now - s.started >= Impl::kIdentitySettle;
    if (settled) {
      const std::lock_guard lock(s.writers_mutex);
      settled = s.unheard_writers.empty() && now - s.last_writer_heard >= Impl::kAlternation;
    }
    if (settled || now >= end) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

DispatchResult StationNode::dispatch(const std::string& vehicle_id, const Plan& plan) {
  Impl& s = *impl_;
  settle_identities(s.config.dispatch.ack_timeout);
  if (const auto v = s.registry.find(vehicle_id); v && v->duplicate) {
    const DuplicateVehicle why(vehicle_id);
    s.log->error("plan '{}' not sent: {}", plan.plan_id, why.what());
    const TimePoint now = Clock::now();
    return {.vehicle_id = vehicle_id,
            .plan_id = plan.plan_id,
            .outcome = DispatchOutcome::rejected,
            .reason = std::string("not sent: ") + why.what(),
            .attempts = 0,
            .started = now,
            .finished = now};
  }
  wait_for_endpoints(s.config.dispatch.ack_timeout);
  const msg::MissionPlan sample = sd::to_msg(vehicle_id, plan, s.stamp_for(vehicle_id));

  std::unique_lock lock(s.mutex);
  // Counted before the plan is written, so that the telemetry holding it is looked at.
  struct Counted {
    std::atomic<int>& n;
    explicit Counted(std::atomic<int>& count) : n(count) { ++n; }
    ~Counted() { --n; }
    Counted(const Counted&) = delete;
    Counted& operator=(const Counted&) = delete;
  } counted(s.dispatches_out);
  s.dispatcher.begin(vehicle_id, plan, Clock::now());
  try {
    s.plans.write(sample);
  } catch (...) {
    s.dispatcher.cancel(vehicle_id);
    throw;
  }
  s.log->info("plan '{}' ({} waypoints) sent to {}", plan.plan_id, plan.waypoints.size(),
              vehicle_id);
  for (;;) {
    if (auto result = s.dispatcher.take_result(vehicle_id)) {
      // Only a plan the vehicle took replaces the one whose progress the registry follows.
      if (result->outcome == DispatchOutcome::accepted) {
        s.registry.set_plan(vehicle_id, plan.plan_id, plan.waypoints.size());
        s.accepted[vehicle_id] = sample;
      } else if (result->outcome == DispatchOutcome::rejected) {
        // The plan topic keeps one sample per vehicle for whoever (re)joins: put the plan the
        // vehicle flies back there, so a restarted vehicle resumes it instead of meeting the
        // rejected one. The vehicle answers a plan it already flies without flying it again.
        if (const auto it = s.accepted.find(vehicle_id); it != s.accepted.end()) {
          s.plans.write(it->second);
        } else {
          s.plans.dispose(sample);
        }
      }
      s.log->info("plan '{}' for {}: {}{}{} after {} attempt(s)", result->plan_id, vehicle_id,
                  to_string(result->outcome), result->reason.empty() ? "" : ": ", result->reason,
                  result->attempts);
      return *result;
    }
    // Another thread's dispatch may be due first: whoever wakes writes every overdue plan.
    s.answer.wait_until(lock, s.dispatcher.next_deadline().value_or(Clock::now()));
    for (const PlanWrite& retry : s.dispatcher.poll(Clock::now())) {
      s.log->warn("no answer from {} to plan '{}': sending it again", retry.vehicle_id,
                  retry.plan.plan_id);
      s.plans.write(sd::to_msg(retry.vehicle_id, retry.plan, s.stamp_for(retry.vehicle_id)));
    }
  }
}

Command StationNode::command(const std::string& vehicle_id, CommandKind kind) {
  Impl& s = *impl_;
  settle_identities(s.config.dispatch.ack_timeout);
  if (const auto v = s.registry.find(vehicle_id); v && v->duplicate) throw DuplicateVehicle(vehicle_id);
  const std::lock_guard lock(s.mutex);
  const Command c = s.sequencer.next(vehicle_id, kind);
  msg::Command m;
  m.vehicle_id(c.vehicle_id);
  m.command_seq(c.seq);
  m.stamp_s(s.stamp_for(vehicle_id));
  m.kind(sd::to_msg(kind));
  s.commands.write(m);
  s.log->info("command {} #{} sent to {}", to_string(kind), c.seq, vehicle_id);
  return c;
}

std::vector<Command> StationNode::command_all(CommandKind kind) {
  std::vector<Command> sent;
  for (const VehicleStatus& v : impl_->registry.snapshot()) {
    if (v.duplicate) {
      impl_->log->error("command {} not sent to {}: {}", to_string(kind), v.telemetry.vehicle_id,
                        DuplicateVehicle(v.telemetry.vehicle_id).what());
    } else if (v.link != Link::lost) {
      // A degraded vehicle is likely still there: an abort or a pause must reach it too.
      sent.push_back(command(v.telemetry.vehicle_id, kind));
    }
  }
  return sent;
}

bool StationNode::wait_for_endpoints(std::chrono::milliseconds timeout) const {
  const Impl& s = *impl_;
  const auto end = Clock::now() + timeout;
  for (;;) {
    int online = 0;
    for (const VehicleStatus& v : s.registry.snapshot()) online += v.link == Link::online;
    if (s.plans.matched_readers() >= online && s.commands.matched_readers() >= online &&
        s.acks.matched_writers() >= online) {
      return true;
    }
    if (Clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace sunfleet::station
