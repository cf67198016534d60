#include <sunfleet/replay/player.hpp>

#include <algorithm>
#include <condition_variable>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include <sunfleet/dds/participant.hpp>
#include <sunfleet/dds/raw.hpp>
#include <sunfleet/log/log.hpp>
#include <sunfleet/replay/decode.hpp>
#include <sunfleet/replay/playback_clock.hpp>

namespace sunfleet::replay {

namespace {

using Steady = std::chrono::steady_clock;
using recording::Nanoseconds;

constexpr auto kProgressPeriod = std::chrono::milliseconds(100);
/// While paused, writers assert their liveliness this often, well within telemetry's 1 s lease,
/// so that a paused fleet does not look lost.
constexpr auto kLivelinessPeriod = std::chrono::milliseconds(250);
/// The participant profile a replay publishes with unless told otherwise: user data over UDP on
/// 127.0.0.1 only. The default profile sends each sample over shared memory and UDP at once, and
/// a reader takes whichever copy its transport threads deliver first, so at 100x a command
/// overtook the telemetry recorded after it; one transport, one socket, keeps the recorded order.
constexpr const char* kOrderedProfile = "sunfleet_udp_only";

}  // namespace

struct Player::Impl {
  const recording::Reader& file;
  PlayOptions options;
  std::optional<dds_io::Participant> participant;
  /// Per topic id: how to publish it, or nothing for a type this build does not know.
  std::map<int, std::optional<dds_io::TopicDescription>> topics;
  /// Report topics of a file recorded before delta_t_c: republished in this build's layout, since
  /// every reader of today would drop the shorter samples.
  std::set<int> lacking_delta_t;
  std::map<std::pair<int, recording::Handle>, std::unique_ptr<dds_io::RawWriter>> writers;
  std::set<std::string, std::less<>> vehicles;
  Nanoseconds from = 0;
  Nanoseconds to = 0;

  mutable std::mutex mutex;
  std::condition_variable wake;
  PlaybackClock clock{0, Steady::now(), 1.0, false};
  std::optional<Nanoseconds> seek_request;
  bool stopping = false;
  PlayProgress state;
  PlayStats stats;
  std::set<std::string> noted;

  Impl(const recording::Reader& f, PlayOptions o) : file(f), options(std::move(o)) {}

  void problem(std::string message) {
    if (noted.insert(message).second) {
      log::get("replay")->warn("{}", message);
      stats.problems.push_back(std::move(message));
    }
  }

  bool wanted(const recording::Sample& s, const dds_io::TopicDescription& topic) const {
    return vehicles.empty() || !topic.vehicle_keyed || vehicles.contains(s.key);
  }

  dds_io::RawWriter& writer_for(int topic, const recording::Handle& guid, const dds_io::TopicDescription& d) {
    auto& w = writers[{topic, guid}];
    if (!w) w = std::make_unique<dds_io::RawWriter>(participant->raw_writer(d));
    return *w;
  }

  void prepare();
  void publish(const recording::Sample& s);
  /// Waits until `t` is due; false when the sample must not be published (stop or seek).
  bool wait_until_due(Nanoseconds t, recording::Cursor& cursor);
  void report_progress(Nanoseconds position);
};

void Player::Impl::prepare() {
  const Nanoseconds first = file.first_ns();
  const Nanoseconds last = file.last_ns();
  from = first + (options.from ? options.from->count() : 0);
  // A damaged file whose last sample cannot be read (last < first) is played as far as it reads.
  const Nanoseconds end = last >= first ? last : std::numeric_limits<Nanoseconds>::max();
  to = options.to ? first + options.to->count() : end;
  if (options.from && options.from->count() < 0) throw std::invalid_argument("--from must not be negative");
  if (to < from) {
    throw std::invalid_argument(fmt::format("the range ends ({:.3f} s) before it starts ({:.3f} s)",
                                            static_cast<double>(to - first) * 1e-9,
                                            static_cast<double>(from - first) * 1e-9));
  }
  clock = PlaybackClock(from, Steady::now(), options.speed, options.paused);
  vehicles.insert(options.vehicles.begin(), options.vehicles.end());
  for (const std::string& name : options.topics) {
    if (file.topic(name) == nullptr) {
      throw std::invalid_argument(fmt::format("{}: has no topic '{}'", file.path().string(), name));
    }
  }
  for (const recording::Topic& t : file.topics()) {
    const auto* known = dds_io::find_topic(t.type);
    if (known == nullptr) {
      problem(fmt::format("{}: topic '{}' has type '{}', which this sunfleet does not know; its samples are skipped",
                          file.path().string(), t.name, t.type));
      topics[t.id] = std::nullopt;
      continue;
    }
    dds_io::TopicDescription d = *known;
    d.name = t.name;
    topics[t.id] = d;
  }
  for (const ReportsLackingDeltaT& old : report_topics_lacking_delta_t(file)) {
    lacking_delta_t.insert(old.topic->id);
    stats.warnings.push_back(old.warning);
    log::get("replay")->warn("{}", old.warning);
  }
  dds_io::ParticipantConfig pc{.domain = options.domain, .qos_file = options.qos_file, .name = "sunfleet-replay play"};
  pc.profile = options.profile.empty() ? kOrderedProfile : options.profile;
  participant.emplace(std::move(pc));
  // Every writer up front, so that discovery is over before the first sample goes out.
  for (const auto& w : file.writers()) {
    const recording::Topic* t = file.topic(w.topic);
    if (t == nullptr || !topics[t->id]) continue;
    if (!options.topics.empty() &&
        std::find(options.topics.begin(), options.topics.end(), t->name) == options.topics.end())
      continue;
    const auto& d = *topics[t->id];
    if (!vehicles.empty() && d.vehicle_keyed &&
        std::none_of(w.keys.begin(), w.keys.end(), [&](const std::string& k) { return vehicles.contains(k); }))
      continue;
    writer_for(t->id, w.guid, d);
  }
  const auto deadline = Steady::now() + options.discovery;
  for (auto& [key, w] : writers) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Steady::now());
    if (left.count() <= 0 || !w->wait_for_readers(1, left)) break;
  }
}

void Player::Impl::publish(const recording::Sample& s) {
  const auto& d = topics[s.topic];
  if (!d) {
    ++stats.skipped;
    return;
  }
  if (!wanted(s, *d)) return;
  if (s.kind == recording::SampleKind::data) {
    const bool upgrade = lacking_delta_t.contains(s.topic);
    const std::vector<std::uint8_t> upgraded = upgrade ? with_unmeasured_delta_t(s.payload) : std::vector<std::uint8_t>{};
    const std::span<const std::uint8_t> payload = upgrade ? std::span<const std::uint8_t>(upgraded) : s.payload;
    // A payload that does not deserialize would only be dropped (or worse) by every reader.
    try {
      dds_io::key_of(*d, payload);
    } catch (const std::invalid_argument& e) {
      ++stats.skipped;
      problem(fmt::format("{}: sample {} of topic '{}' does not deserialize, skipped: {}", file.path().string(),
                          s.id, d->name, e.what()));
      return;
    }
    writer_for(s.topic, s.writer, *d).write(payload, s.instance);
  } else if (s.kind == recording::SampleKind::disposed) {
    // Fast DDS refuses to dispose an instance this replay never wrote (every data sample of it
    // was skipped, e.g. a vehicle id longer than the key holds).
    try {
      writer_for(s.topic, s.writer, *d).dispose(s.instance);
    } catch (const std::runtime_error& e) {
      ++stats.skipped;
      problem(fmt::format("{}: sample {} of topic '{}' (a dispose) skipped: {}", file.path().string(), s.id, d->name,
                          e.what()));
      return;
    }
  } else {
    // An instance left without writers: in the replay, its writer's silence says the same.
    return;
  }
  ++stats.published;
  if (options.on_published) options.on_published(s);
}

void Player::Impl::report_progress(Nanoseconds position) {
  PlayProgress p;
  {
    const std::lock_guard lock(mutex);
    state.position = position;
    state.from = from;
    state.to = to;
    state.speed = clock.speed();
    state.paused = clock.paused();
    state.published = stats.published;
    state.loop = stats.loops;
    p = state;
  }
  if (options.on_progress) options.on_progress(p);
}

bool Player::Impl::wait_until_due(Nanoseconds t, recording::Cursor& cursor) {
  auto next_progress = Steady::now();
  std::unique_lock lock(mutex);
  for (;;) {
    const auto now = Steady::now();
    if (stopping) return false;
    if (seek_request) {
      const Nanoseconds target = std::exchange(seek_request, std::nullopt).value();
      cursor.seek(target);
      clock.seek(target, now);
      return false;
    }
    const auto due = clock.due(t, now);
    if (due && *due <= now) return true;
    if (now >= next_progress) {
      const Nanoseconds position = clock.position(now);
      lock.unlock();
      report_progress(position);
      if (!due) {
        for (auto& [key, w] : writers) w->assert_liveliness();
      }
      lock.lock();
      next_progress = now + (due ? kProgressPeriod : kLivelinessPeriod);
      continue;
    }
    wake.wait_until(lock, due ? std::min(*due, next_progress) : next_progress);
  }
}

Player::Player(const recording::Reader& recording, PlayOptions options)
    : impl_(std::make_unique<Impl>(recording, std::move(options))) {
  impl_->prepare();
}

Player::~Player() = default;

PlayStats Player::run() {
  Impl& p = *impl_;
  const auto started = Steady::now();
  recording::Cursor cursor = p.file.cursor({.topics = p.options.topics, .from = p.from, .to = p.to});
  {
    const std::lock_guard lock(p.mutex);
    p.clock.seek(p.from, Steady::now());
  }
  auto last_progress = Steady::now();
  for (;;) {
    std::optional<recording::Sample> s = cursor.next();
    if (!s) {
      const std::lock_guard lock(p.mutex);
      if (!p.options.loop || p.stopping) break;
      ++p.stats.loops;
      cursor.seek(p.from);
      p.clock.seek(p.from, Steady::now());
      continue;
    }
    if (!p.wait_until_due(s->receive_ns, cursor)) {
      const std::lock_guard lock(p.mutex);
      if (p.stopping) break;
      continue;
    }
    p.publish(*s);
    {
      const std::lock_guard lock(p.mutex);
      p.clock.advance_to(s->receive_ns);
    }
    if (const auto now = Steady::now(); now - last_progress >= kProgressPeriod) {
      last_progress = now;
      p.report_progress(s->receive_ns);
    }
  }
  p.report_progress(std::min(p.to, p.clock.position(Steady::now())));
  for (std::string& problem : p.file.problems()) {
    if (p.noted.insert(problem).second) p.stats.problems.push_back(std::move(problem));
  }
  PlayStats out = p.stats;
  out.wall_s = std::chrono::duration<double>(Steady::now() - started).count();
  out.played_ns = p.to - p.from;
  return out;
}

void Player::toggle_pause() {
  {
    const std::lock_guard lock(impl_->mutex);
    const auto now = Steady::now();
    if (impl_->clock.paused()) {
      impl_->clock.resume(now);
    } else {
      impl_->clock.pause(now);
    }
  }
  impl_->wake.notify_all();
}

void Player::pause() {
  {
    const std::lock_guard lock(impl_->mutex);
    impl_->clock.pause(Steady::now());
  }
  impl_->wake.notify_all();
}

void Player::resume() {
  {
    const std::lock_guard lock(impl_->mutex);
    impl_->clock.resume(Steady::now());
  }
  impl_->wake.notify_all();
}

void Player::seek_by(std::chrono::nanoseconds delta) {
  {
    const std::lock_guard lock(impl_->mutex);
    const Nanoseconds base = impl_->seek_request.value_or(impl_->clock.position(Steady::now()));
    impl_->seek_request = std::clamp(base + delta.count(), impl_->from, impl_->to);
  }
  impl_->wake.notify_all();
}

void Player::change_speed(bool faster) {
  {
    const std::lock_guard lock(impl_->mutex);
    const double speed = impl_->clock.speed();
    const double next = speed == 0.0 ? PlaybackClock::max_speed
                                     : std::clamp(faster ? speed * 2.0 : speed / 2.0, PlaybackClock::min_speed,
                                                  PlaybackClock::max_speed);
    impl_->clock.set_speed(next, Steady::now());
  }
  impl_->wake.notify_all();
}

void Player::stop() {
  {
    const std::lock_guard lock(impl_->mutex);
    impl_->stopping = true;
  }
  impl_->wake.notify_all();
}

PlayProgress Player::progress() const {
  const std::lock_guard lock(impl_->mutex);
  return impl_->state;
}

}  // namespace sunfleet::replay
