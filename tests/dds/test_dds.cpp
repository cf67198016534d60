// The DDS layer against real Fast DDS on loopback: every test runs its own participants on a
// random domain so that parallel runs never see each other.
#include <gtest/gtest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <numeric>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <fastrtps/attributes/PublisherAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <sunfleet/dds/participant.hpp>
#include <sunfleet/fleet/contract.hpp>
#include <sunfleet/dds/raw.hpp>
#include <sunfleet/test_messages.hpp>
#include <sunfleet/test_support.hpp>

namespace {

using sunfleet::test::random_domain;
using sunfleet::test::eventually;
using sunfleet::test::sample_telemetry;

namespace sd = sunfleet::dds_io;
namespace msg = sunfleet::msg;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

/// Values handed over from listener threads to the test thread.
template <class T>
class Inbox {
 public:
  void push(T value) {
    const std::lock_guard lock(mutex_);
    values_.push_back(std::move(value));
  }
  std::vector<T> values() const {
    const std::lock_guard lock(mutex_);
    return values_;
  }
  std::size_t size() const {
    const std::lock_guard lock(mutex_);
    return values_.size();
  }

 private:
  mutable std::mutex mutex_;
  std::vector<T> values_;
};

double percentile(std::vector<double> values, double fraction) {
  std::sort(values.begin(), values.end());
  const auto index = static_cast<std::size_t>(fraction * static_cast<double>(values.size() - 1));
  return values.at(index);
}

bool loopback(const sd::Locator& l) {
  return l.kind == sd::LocatorKind::udp_v4 && l.address.starts_with("127.");
}

TEST(Dds, TelemetryRoundTripKeepsEveryField) {
  const int domain = random_domain();
  const sd::Participant vehicle({.domain = domain});
  const sd::Participant station({.domain = domain});
  Inbox<msg::Telemetry> inbox;
  auto reader = station.reader<msg::Telemetry>(
      {.on_sample = [&](const msg::Telemetry& t, const sd::SampleInfo&) { inbox.push(t); }});
  auto writer = vehicle.writer<msg::Telemetry>();
  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  ASSERT_TRUE(reader.wait_for_writers(1, 5s));

  const msg::Telemetry sent = sample_telemetry("uav1");
  // Best effort: repeat until one arrives rather than trusting the first packet.
  ASSERT_TRUE(eventually(
      [&] {
        writer.write(sent);
        return inbox.size() > 0;
      },
      5s));
  const msg::Telemetry got = inbox.values().front();
  EXPECT_TRUE(got == sent);
  EXPECT_EQ(got.vehicle_id(), "uav1");
  EXPECT_EQ(got.state(), msg::FLIGHT_STATE_FLYING_PLAN);
  EXPECT_EQ(got.position_m()[1], -4.25);
  EXPECT_EQ(got.attitude_rad()[2], 1.5707963267948966);
  EXPECT_EQ(got.plan_id(), "row-3-sweep");
  EXPECT_EQ(got.waypoint_index(), 4);
}

template <class T>
void expect_topic_matches(const sd::Participant& a, const sd::Participant& b) {
  const auto writer = a.writer<T>();
  const auto reader = b.reader<T>();
  EXPECT_TRUE(writer.wait_for_readers(1, 5s)) << writer.topic();
  EXPECT_TRUE(reader.wait_for_writers(1, 5s)) << reader.topic();
}

// Every topic's writer and reader profiles exist and offer / request compatible QoS.
TEST(Dds, EveryTopicHasMatchingProfiles) {
  const int domain = random_domain();
  const sd::Participant a({.domain = domain});
  const sd::Participant b({.domain = domain});
  expect_topic_matches<msg::Telemetry>(a, b);
  expect_topic_matches<msg::CameraFrame>(a, b);
  expect_topic_matches<msg::MissionPlan>(a, b);
  expect_topic_matches<msg::MissionAck>(a, b);
  expect_topic_matches<msg::Command>(a, b);
  expect_topic_matches<msg::AnomalyReport>(a, b);
}

// A reliable sample lost on the wire is sent again only after its writer's next heartbeat, and
// newer samples of the writer wait behind it: with Fast DDS's default of 3 s, plans and commands
// took 5 to 6 s over a link that lost 20 % of its packets (test_lossy_link), and drones that had
// not answered three writes of a plan were declared lost.
TEST(Dds, EveryReliableWriterHeartbeatsAtLeastEveryHundredMilliseconds) {
  namespace xml = eprosima::fastrtps::xmlparser;
  ASSERT_EQ(xml::XMLProfileManager::loadXMLFile(sd::default_qos_file().string()), xml::XMLP_ret::XML_OK);
  int reliable = 0;
  for (const sd::TopicDescription& topic : sd::sunfleet_topics()) {
    eprosima::fastrtps::PublisherAttributes writer;
    ASSERT_EQ(xml::XMLProfileManager::fillPublisherAttributes(std::string(topic.writer_profile), writer),
              xml::XMLP_ret::XML_OK)
        << topic.writer_profile;
    if (writer.qos.m_reliability.kind != eprosima::fastrtps::RELIABLE_RELIABILITY_QOS) continue;
    ++reliable;
    EXPECT_LE(writer.times.heartbeatPeriod.to_ns(), 100'000'000) << topic.writer_profile;
  }
  EXPECT_GE(reliable, 4) << "plans, acks, commands and reports are reliable";
}

// Without multicast a participant finds the others only through the ports its initial peer
// expands to: the participant ids 0..maxInitialPeersRange-1. Two participants beyond that range
// never discover each other, so it must hold the largest fleet with its station (its node, its
// inspection and its recorder), a GUI and a replay; and the highest of those ports (RTPS's
// user-traffic unicast port, 7400 + 250 d + 11 + 2 id) must fit in 16 bits on the largest domain.
TEST(Dds, InitialPeersReachTheLargestFleetWithItsStationOnEveryDomain) {
  namespace xml = eprosima::fastrtps::xmlparser;
  ASSERT_EQ(xml::XMLProfileManager::loadXMLFile(sd::default_qos_file().string()), xml::XMLP_ret::XML_OK);
  const auto udp = xml::XMLProfileManager::getTransportById("sunfleet_udp_loopback");
  ASSERT_NE(udp, nullptr);
  const long range = udp->maxInitialPeersRange;
  EXPECT_GE(range, sunfleet::fleet::kMaxFleetSize + 5);
  const auto highest_port = [&](int domain) { return 7400L + 250L * domain + 11L + 2L * (range - 1); };
  EXPECT_LE(highest_port(sd::max_domain), 65535L);
  EXPECT_GT(highest_port(sd::max_domain + 1), 65535L) << "max_domain is the largest domain that fits";
}

// Fast DDS's default resource limits would stop a reader at 10 instances, i.e. 10 vehicles.
TEST(Dds, TelemetryReaderTracksMoreThanTenVehicles) {
  const int domain = random_domain();
  const sd::Participant fleet({.domain = domain});
  const sd::Participant station({.domain = domain});
  auto reader = station.reader<msg::Telemetry>();
  auto writer = fleet.writer<msg::Telemetry>();
  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  ASSERT_TRUE(reader.wait_for_writers(1, 5s));

  constexpr int vehicles = 32;
  std::set<std::string> seen;
  ASSERT_TRUE(eventually(
      [&] {
        for (int i = 0; i < vehicles; ++i)
          writer.write(sample_telemetry("uav" + std::to_string(i)));
        reader.wait(50ms);
        for (const auto& s : reader.take()) {
          if (s.info.valid_data) seen.insert(s.data.vehicle_id().to_string());
        }
        return seen.size() == vehicles;
      },
      5s))
      << "saw " << seen.size() << " of " << vehicles;
}

// What the default profile announces is what every peer will send to: it must be loopback or
// shared memory only, with no multicast anywhere.
TEST(Dds, DefaultProfileAnnouncesLoopbackAndSharedMemoryOnly) {
  const int domain = random_domain();
  Inbox<sd::PeerEvent> peers;
  const sd::Participant observer(
      {.domain = domain, .on_peer = [&](const sd::PeerEvent& e) { peers.push(e); }});
  const sd::Participant localhost({.domain = domain, .name = "check-localhost"});
  const sd::Participant udp_only(
      {.domain = domain, .profile = "sunfleet_udp_only", .name = "check-udp-only"});

  const auto find = [&](const std::string& name) {
    for (const auto& e : peers.values()) {
      if (e.name == name && e.status == sd::PeerStatus::discovered) return std::optional(e);
    }
    return std::optional<sd::PeerEvent>();
  };
  ASSERT_TRUE(eventually([&] { return find("check-localhost") && find("check-udp-only"); }, 10s));

  const sd::PeerEvent local = *find("check-localhost");
  ASSERT_FALSE(local.metatraffic_unicast.empty());
  for (const auto& l : local.metatraffic_unicast) {
    EXPECT_TRUE(loopback(l)) << "metatraffic locator " << l.address << ":" << l.port;
  }
  EXPECT_TRUE(local.metatraffic_multicast.empty());
  EXPECT_TRUE(local.default_multicast.empty());
  ASSERT_FALSE(local.default_unicast.empty());
  bool shm = false;
  for (const auto& l : local.default_unicast) {
    shm = shm || l.kind == sd::LocatorKind::shm;
    EXPECT_TRUE(loopback(l) || l.kind == sd::LocatorKind::shm)
        << "default locator " << l.address << ":" << l.port;
  }
  EXPECT_TRUE(shm) << "the default profile should offer shared memory";

  const sd::PeerEvent udp = *find("check-udp-only");
  EXPECT_TRUE(udp.metatraffic_multicast.empty());
  EXPECT_TRUE(udp.default_multicast.empty());
  ASSERT_FALSE(udp.default_unicast.empty());
  for (const auto& l : udp.default_unicast) EXPECT_TRUE(loopback(l)) << l.address;
}

class LargeFrame : public testing::TestWithParam<const char*> {};

// A raw 640x480 rgb8 frame: every frame must arrive whole with the default profile (shared memory
// and UDP), over shared memory alone and over UDP alone.
TEST_P(LargeFrame, ArrivesWhole) {
  const int domain = random_domain();
  const std::string profile = GetParam();
  const sd::Participant camera({.domain = domain, .profile = profile});
  const sd::Participant detector({.domain = domain, .profile = profile});

  struct Arrival {
    msg::CameraFrame frame;
    double latency_ms;
  };
  std::mutex mutex;
  std::condition_variable arrived;
  std::vector<Arrival> arrivals;
  auto reader = detector.reader<msg::CameraFrame>(
      {.on_sample = [&](const msg::CameraFrame& f, const sd::SampleInfo& info) {
        const auto latency = std::chrono::system_clock::now() - info.source_time;
        {
          const std::lock_guard lock(mutex);
          arrivals.push_back({f, std::chrono::duration<double, std::milli>(latency).count()});
        }
        arrived.notify_all();
      }});
  auto writer = camera.writer<msg::CameraFrame>();
  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  ASSERT_TRUE(reader.wait_for_writers(1, 5s));

  constexpr std::size_t width = 640;
  constexpr std::size_t height = 480;
  constexpr int frames = 20;
  const auto pixel = [](std::size_t i, int seq) {
    return static_cast<std::uint8_t>((i * 7 + static_cast<std::size_t>(seq) * 13) & 0xff);
  };
  msg::CameraFrame frame;
  frame.vehicle_id("uav1");
  frame.encoding("rgb8");
  frame.intrinsics().width_px(width);
  frame.intrinsics().height_px(height);
  frame.data().resize(width * height * 3);
  for (int seq = 0; seq < frames; ++seq) {
    frame.frame_seq(static_cast<std::uint64_t>(seq));
    for (std::size_t i = 0; i < frame.data().size(); ++i) frame.data()[i] = pixel(i, seq);
    writer.write(frame);
    // One frame in flight at a time: keep-last-1 must not hide a loss behind a newer frame.
    std::unique_lock lock(mutex);
    arrived.wait_for(lock, 500ms, [&] { return arrivals.size() > static_cast<std::size_t>(seq); });
  }

  const std::lock_guard lock(mutex);
  ASSERT_EQ(arrivals.size(), static_cast<std::size_t>(frames)) << "frames lost over " << profile;
  std::vector<double> latencies;
  for (int seq = 0; seq < frames; ++seq) {
    const msg::CameraFrame& got = arrivals[static_cast<std::size_t>(seq)].frame;
    ASSERT_EQ(got.frame_seq(), static_cast<std::uint64_t>(seq));
    ASSERT_EQ(got.data().size(), width * height * 3);
    std::size_t wrong = 0;
    for (std::size_t i = 0; i < got.data().size(); ++i) wrong += got.data()[i] != pixel(i, seq);
    ASSERT_EQ(wrong, 0U) << "frame " << seq;
    latencies.push_back(arrivals[static_cast<std::size_t>(seq)].latency_ms);
  }
  // The first frame also pays for growing the reader's buffers; the steady state is the rest.
  const double p50 = percentile(latencies, 0.5);
  const double worst = *std::max_element(latencies.begin(), latencies.end());
  std::cout << "921600-byte frame over " << profile << ": latency p50 " << p50 << " ms, max "
            << worst << " ms (" << frames << " frames)\n";
  RecordProperty("latency_p50_ms", std::to_string(p50));
  RecordProperty("latency_max_ms", std::to_string(worst));
}

INSTANTIATE_TEST_SUITE_P(Profiles, LargeFrame,
                         testing::Values("sunfleet_localhost", "sunfleet_shm_only",
                                         "sunfleet_udp_only"));

msg::MissionPlan plan(const std::string& vehicle, const std::string& id, int waypoints) {
  msg::MissionPlan p;
  p.vehicle_id(vehicle);
  p.plan_id(id);
  for (int i = 0; i < waypoints; ++i) {
    msg::Waypoint w;
    w.position_m({2.0 * i, 1.0, 10.0});
    w.yaw_rad(0.5 * i);
    w.speed_mps(3.0);
    w.capture(i % 2 == 0);
    w.hold_s(1.5);
    p.waypoints().push_back(w);
  }
  return p;
}

// A vehicle that joins after the station published gets the newest plan for it (keep last 1 per
// vehicle), and only its own key's newest one.
TEST(Dds, LateReaderGetsNewestPlanPerVehicle) {
  const int domain = random_domain();
  const sd::Participant station({.domain = domain});
  auto writer = station.writer<msg::MissionPlan>();
  writer.write(plan("uav1", "first", 3));
  writer.write(plan("uav1", "second", 5));
  writer.write(plan("uav2", "only", 2));

  const sd::Participant vehicle({.domain = domain});
  auto reader = vehicle.reader<msg::MissionPlan>();
  std::map<std::string, msg::MissionPlan> plans;
  ASSERT_TRUE(eventually(
      [&] {
        reader.wait(50ms);
        for (const auto& s : reader.take()) {
          if (s.info.valid_data) plans[s.data.vehicle_id().to_string()] = s.data;
        }
        return plans.size() == 2;
      },
      5s));
  std::this_thread::sleep_for(200ms);
  EXPECT_TRUE(reader.take().empty()) << "the replaced plan came too";
  EXPECT_TRUE(plans.at("uav1") == plan("uav1", "second", 5));
  EXPECT_TRUE(plans.at("uav2") == plan("uav2", "only", 2));
}

// Every anomaly report is its own instance; keep last 1 + transient local hands a late reader the
// newest version of every one of them, beyond Fast DDS's default limit of 10 instances.
TEST(Dds, LateReaderGetsEveryAnomalyReport) {
  const int domain = random_domain();
  const sd::Participant detector({.domain = domain});
  auto writer = detector.writer<msg::AnomalyReport>();
  constexpr int reports = 25;
  for (const double update : {0.0, 0.5}) {
    for (int i = 0; i < reports; ++i) {
      msg::AnomalyReport r;
      // Appended rather than "r" + ...: GCC 12 -O3 warns falsely (-Wrestrict) on the latter.
      std::string id = "r";
      id += std::to_string(i);
      r.report_id(id);
      r.anomaly_class(msg::ANOMALY_CLASS_HOT_SPOT);
      r.confidence(update + 0.01 * i);
      writer.write(r);
    }
  }

  const sd::Participant store({.domain = domain});
  std::set<std::string> ids;
  auto reader = store.reader<msg::AnomalyReport>();
  ASSERT_TRUE(eventually(
      [&] {
        reader.wait(50ms);
        for (const auto& s : reader.take()) {
          EXPECT_EQ(s.data.confidence(), 0.5 + 0.01 * std::stoi(s.data.report_id().substr(1)))
              << "not the newest version of " << s.data.report_id();
          EXPECT_TRUE(ids.insert(s.data.report_id()).second) << "twice: " << s.data.report_id();
        }
        return ids.size() == reports;
      },
      5s))
      << "got " << ids.size() << " of " << reports;
}

TEST(Dds, ReliableCommandsArriveInOrder) {
  const int domain = random_domain();
  const sd::Participant station({.domain = domain});
  const sd::Participant vehicle({.domain = domain});
  Inbox<std::uint64_t> seqs;
  auto reader =
      vehicle.reader<msg::Command>({.on_sample = [&](const msg::Command& c, const sd::SampleInfo&) {
        seqs.push(c.command_seq());
      }});
  auto writer = station.writer<msg::Command>();
  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  ASSERT_TRUE(reader.wait_for_writers(1, 5s));

  // A burst as deep as the profile's history (10), written back to back.
  constexpr std::uint64_t commands = 10;
  for (std::uint64_t seq = 1; seq <= commands; ++seq) {
    msg::Command c;
    c.vehicle_id("uav1");
    c.command_seq(seq);
    c.kind(seq % 2 == 0 ? msg::COMMAND_KIND_PAUSE : msg::COMMAND_KIND_RESUME);
    writer.write(c);
  }
  ASSERT_TRUE(eventually([&] { return seqs.size() >= commands; }, 5s));
  std::vector<std::uint64_t> expected(commands);
  std::iota(expected.begin(), expected.end(), 1);
  EXPECT_EQ(seqs.values(), expected);
}

/// Liveliness, instance and deadline events of a telemetry reader.
struct Watch {
  Inbox<sd::LivelinessEvent> liveliness;
  Inbox<sd::SampleInfo> instance_states;
  Inbox<sd::Handle> instances;
  std::atomic<int> deadlines{0};

  sd::ReaderCallbacks<msg::Telemetry> callbacks() {
    return {
        .on_sample = [this](const msg::Telemetry&,
                            const sd::SampleInfo& i) { instances.push(i.instance); },
        .on_instance_state = [this](const sd::SampleInfo& i) { instance_states.push(i); },
        .on_matched = {},
        .on_liveliness_changed = [this](const sd::LivelinessEvent& e) { liveliness.push(e); },
        .on_deadline_missed = [this](const sd::DeadlineEvent&) { ++deadlines; },
    };
  }

  bool alive_writers(int count) const {
    const auto l = liveliness.values();
    return !l.empty() && l.back().alive == count;
  }

  /// How many times `instance` was reported no longer alive with `state`.
  std::size_t reports(const sd::Handle& instance, sd::InstanceState state) const {
    const auto all = instance_states.values();
    return static_cast<std::size_t>(std::count_if(all.begin(), all.end(), [&](const auto& i) {
      return i.instance == instance && i.instance_state == state && !i.valid_data;
    }));
  }
};

constexpr auto lease = 1s;  // telemetry liveliness lease of the profiles

TEST(Dds, DeletedVehicleParticipantLeavesItsInstanceWithoutWriters) {
  const int domain = random_domain();
  const sd::Participant station({.domain = domain});
  Watch watch;
  auto reader = station.reader<msg::Telemetry>(watch.callbacks());
  auto vehicle = std::make_unique<sd::Participant>(sd::ParticipantConfig{.domain = domain});
  auto writer = std::make_unique<sd::Writer<msg::Telemetry>>(vehicle->writer<msg::Telemetry>());
  ASSERT_TRUE(eventually(
      [&] {
        writer->write(sample_telemetry("uav7"));
        return watch.instances.size() > 0 && watch.alive_writers(1);
      },
      5s));
  const sd::Handle instance = watch.instances.values().front();

  const auto gone_at = Clock::now();
  writer.reset();
  vehicle.reset();
  ASSERT_TRUE(eventually([&] { return watch.reports(instance, sd::InstanceState::no_writers) > 0; },
                         2 * lease));
  const double seen_ms = std::chrono::duration<double, std::milli>(Clock::now() - gone_at).count();
  EXPECT_TRUE(watch.alive_writers(0));
  EXPECT_TRUE(eventually([&] { return reader.matched_writers() == 0; }, 2 * lease));
  std::cout << "deleted vehicle participant: instance without writers after " << seen_ms << " ms\n";

  // Fast DDS keeps timing the deadline of the dead instance: none of it may reach the station,
  // and the instance is reported once only.
  const int deadlines = watch.deadlines;
  std::this_thread::sleep_for(500ms);  // 5 deadline periods
  EXPECT_EQ(watch.deadlines, deadlines);
  EXPECT_EQ(watch.reports(instance, sd::InstanceState::no_writers), 1U);
}

TEST(Dds, DisposedPlanIsReportedDisposed) {
  const int domain = random_domain();
  const sd::Participant station({.domain = domain});
  const sd::Participant vehicle({.domain = domain});
  Inbox<sd::SampleInfo> samples;
  Inbox<sd::SampleInfo> ended;
  auto reader = vehicle.reader<msg::MissionPlan>(
      {.on_sample = [&](const msg::MissionPlan&, const sd::SampleInfo& i) { samples.push(i); },
       .on_instance_state = [&](const sd::SampleInfo& i) { ended.push(i); }});
  auto writer = station.writer<msg::MissionPlan>();
  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  writer.write(plan("uav1", "sweep", 2));
  ASSERT_TRUE(eventually([&] { return samples.size() == 1; }, 5s));
  writer.dispose(plan("uav1", "", 0));
  ASSERT_TRUE(eventually([&] { return ended.size() == 1; }, 5s));
  const sd::SampleInfo info = ended.values().front();
  EXPECT_EQ(info.instance_state, sd::InstanceState::disposed);
  EXPECT_FALSE(info.valid_data);
  EXPECT_EQ(info.instance, samples.values().front().instance);
}

/// A child process, SIGKILLed and reaped however the test ends.
class Child {
 public:
  explicit Child(std::vector<std::string> argv) {
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    if (posix_spawn(&pid_, args[0], nullptr, nullptr, args.data(), environ) != 0) pid_ = -1;
  }
  ~Child() { kill(); }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  bool running() const { return pid_ > 0; }
  void kill() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
    // A killed Fast DDS process leaves its 8 MiB shared-memory segment in /dev/shm; Fast DDS's
    // tool removes the segments whose owner is dead, and only those.
    if (std::system("fastdds shm clean > /dev/null 2>&1") != 0) {
      std::cout << "note: 'fastdds shm clean' failed; /dev/shm keeps the child's segment\n";
    }
  }

 private:
  pid_t pid_ = -1;
};

// A vehicle process that dies without a word: its writer misses its liveliness lease, which is the
// station's "vehicle lost" signal.
TEST(Dds, KilledVehicleProcessLosesLivelinessWithinTwoLeases) {
  const int domain = random_domain();
  const sd::Participant station({.domain = domain});
  Watch watch;
  auto reader = station.reader<msg::Telemetry>(watch.callbacks());
  const auto peer =
      std::filesystem::read_symlink("/proc/self/exe").parent_path() / "dds_liveliness_peer";
  Child child({peer.string(), std::to_string(domain), "uav9"});
  ASSERT_TRUE(child.running()) << peer;
  ASSERT_TRUE(
      eventually([&] { return watch.instances.size() > 0 && watch.alive_writers(1); }, 10s));
  const sd::Handle instance = watch.instances.values().front();

  const auto killed_at = Clock::now();
  child.kill();
  ASSERT_TRUE(eventually(
      [&] {
        const auto l = watch.liveliness.values();
        return l.back().alive == 0 && l.back().not_alive == 1 &&
               watch.reports(instance, sd::InstanceState::no_writers) == 1;
      },
      2 * lease));
  const double lost_ms =
      std::chrono::duration<double, std::milli>(Clock::now() - killed_at).count();
  std::cout << "killed vehicle's liveliness lost after " << lost_ms << " ms (lease "
            << std::chrono::milliseconds(lease).count() << " ms)\n";
  RecordProperty("liveliness_lost_ms", std::to_string(lost_ms));
  EXPECT_EQ(watch.liveliness.values().back().writer, watch.liveliness.values().front().writer);
}

// --- bad input --------------------------------------------------------------------------------

/// Sets (or, with nullptr, unsets) an environment variable for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    set(value);
  }
  ~ScopedEnv() { set(old_ ? old_->c_str() : nullptr); }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  void set(const char* value) const {
    if (value) {
      ::setenv(name_, value, 1);
    } else {
      ::unsetenv(name_);
    }
  }

  const char* name_;
  std::optional<std::string> old_;
};

template <class Exception, class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const Exception& e) {
    return e.what();
  }
  return "<no exception>";
}

TEST(DdsErrors, UnknownParticipantProfileIsNamed) {
  const auto what = error_of<std::invalid_argument>(
      [] { sd::Participant({.domain = random_domain(), .profile = "sunfleet_nope"}); });
  EXPECT_NE(what.find("'sunfleet_nope'"), std::string::npos) << what;
}

TEST(DdsErrors, MissingQosFileIsNamed) {
  const auto what = error_of<std::invalid_argument>([] {
    sd::Participant({.domain = random_domain(), .qos_file = "/nonexistent/sunfleet_qos.xml"});
  });
  EXPECT_NE(what.find("/nonexistent/sunfleet_qos.xml"), std::string::npos) << what;
}

TEST(DdsErrors, BrokenQosFileIsNamed) {
  const auto file = std::filesystem::temp_directory_path() /
                    ("sunfleet_broken_qos_" + std::to_string(::getpid()) + ".xml");
  std::ofstream(file) << "<dds><profiles><participant profile_name=\"x\"><rtps>";
  const auto what = error_of<std::invalid_argument>(
      [&] { sd::Participant({.domain = random_domain(), .qos_file = file}); });
  std::filesystem::remove(file);
  EXPECT_NE(what.find(file.string()), std::string::npos) << what;
}

TEST(DdsErrors, DomainOutOfRangeIsRejected) {
  for (const int domain : {-1, sd::max_domain + 1}) {
    const auto what = error_of<std::invalid_argument>([&] { sd::Participant({.domain = domain}); });
    EXPECT_NE(what.find(std::to_string(domain)), std::string::npos) << what;
  }
}

TEST(DdsErrors, DomainFromEnvironment) {
  {
    const ScopedEnv env("SUNFLEET_DOMAIN", "");
    EXPECT_EQ(sd::domain_from_env_or(7), 7);
  }
  {
    const ScopedEnv env("SUNFLEET_DOMAIN", "42");
    EXPECT_EQ(sd::domain_from_env_or(7), 42);
  }
  for (const char* bad : {"abc", "12x", "233", "-3"}) {
    const ScopedEnv env("SUNFLEET_DOMAIN", bad);
    const auto what = error_of<std::invalid_argument>([] { sd::domain_from_env_or(0); });
    EXPECT_NE(what.find("SUNFLEET_DOMAIN"), std::string::npos) << bad << ": " << what;
  }
  EXPECT_THROW(sd::domain_from_env_or(500), std::invalid_argument);
}

TEST(DdsErrors, QosFileFromEnvironmentOrNextToTheExecutable) {
  const auto exe = std::filesystem::read_symlink("/proc/self/exe");
  const ScopedEnv unset("SUNFLEET_QOS_FILE", nullptr);
  EXPECT_EQ(sd::default_qos_file(),
            (exe.parent_path().parent_path() / "share" / "sunfleet" / "sunfleet_qos.xml"));
  EXPECT_TRUE(std::filesystem::exists(sd::default_qos_file()));
  const ScopedEnv set("SUNFLEET_QOS_FILE", "/etc/fleet/qos.xml");
  EXPECT_EQ(sd::default_qos_file(), std::filesystem::path("/etc/fleet/qos.xml"));
}

TEST(DdsErrors, EndpointMistakesAreNamed) {
  const sd::Participant p({.domain = random_domain()});
  auto what = error_of<std::invalid_argument>(
      [&] { p.writer<msg::Telemetry>("sunfleet/telemetry", "telemetry_writter"); });
  EXPECT_NE(what.find("'telemetry_writter'"), std::string::npos) << what;
  what = error_of<std::invalid_argument>(
      [&] { p.reader<msg::Telemetry>("sunfleet/telemetry", "no_such_reader"); });
  EXPECT_NE(what.find("'no_such_reader'"), std::string::npos) << what;

  auto telemetry = p.writer<msg::Telemetry>("sunfleet/telemetry", "telemetry_writer");
  what = error_of<std::invalid_argument>(
      [&] { p.reader<msg::Command>("sunfleet/telemetry", "command_reader"); });
  EXPECT_NE(what.find("sunfleet::msg::Telemetry"), std::string::npos) << what;

  // A vehicle id cannot be too long for its type (string<11>, checked where ids come in); a
  // report id can.
  auto reports = p.writer<msg::AnomalyReport>();
  msg::AnomalyReport long_id;
  long_id.report_id(std::string(300, 'x'));
  what = error_of<std::invalid_argument>([&] { reports.write(long_id); });
  EXPECT_NE(what.find("key"), std::string::npos) << what;

  auto callback_reader =
      p.reader<msg::Telemetry>("sunfleet/telemetry", "telemetry_reader",
                               {.on_sample = [](const msg::Telemetry&, const sd::SampleInfo&) {}});
  EXPECT_THROW(callback_reader.take(), std::logic_error);
  EXPECT_THROW(callback_reader.wait(1ms), std::logic_error);
}

}  // namespace
