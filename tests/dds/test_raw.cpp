// Raw-CDR endpoints against the typed ones of other participants, on real Fast DDS: a raw reader
// gets the bytes a typed writer serialized, with its instance and writer; a raw writer's bytes
// reach typed readers as the same sample, on the same instance, disposals included; CDR round
// trips and refuses what is not a sample.
#include <gtest/gtest.h>

#include <mutex>
#include <optional>
#include <vector>

#include <sunfleet/dds/cdr.hpp>
#include <sunfleet/dds/participant.hpp>
#include <sunfleet/test_messages.hpp>
#include <sunfleet/test_support.hpp>

namespace {

using namespace std::chrono_literals;
namespace sd = sunfleet::dds_io;
namespace msg = sunfleet::msg;
using sunfleet::test::eventually;
using sunfleet::test::random_domain;
using sunfleet::test::sample_telemetry;

template <class T>
class Inbox {
 public:
  void push(T v) {
    const std::lock_guard lock(mutex_);
    values_.push_back(std::move(v));
  }
  std::vector<T> values() const {
    const std::lock_guard lock(mutex_);
    return values_;
  }
  std::size_t size() const { return values().size(); }

 private:
  mutable std::mutex mutex_;
  std::vector<T> values_;
};

TEST(Cdr, RoundTripsAndNamesWhatIsWrong) {
  const msg::Telemetry t = sample_telemetry("uav7");
  const auto bytes = sd::to_cdr(t);
  EXPECT_EQ(sd::from_cdr<msg::Telemetry>(bytes), t);
  EXPECT_EQ(sd::type_name<msg::Telemetry>(), "sunfleet::msg::Telemetry");
  EXPECT_EQ(sd::key_of(*sd::find_topic("sunfleet/telemetry"), bytes), "uav7");
  const std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + 30);
  try {
    sd::from_cdr<msg::Telemetry>(cut);
    ADD_FAILURE() << "a truncated payload deserialized";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("30-byte payload is not a sunfleet::msg::Telemetry"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(sd::from_cdr<msg::Telemetry>(std::vector<std::uint8_t>{1, 2}), std::invalid_argument);
  EXPECT_THROW(sd::from_cdr<msg::Telemetry>(std::vector<std::uint8_t>{0, 9, 0, 0, 0, 0, 0, 0}),
               std::invalid_argument);
}

// A recording made before vehicle ids were bounded (string<11>) may hold a longer id, which the
// generated type would silently cut to 11 characters: refused instead, naming the length.
TEST(Cdr, AVehicleIdLongerThanTheKeyIsRefusedNotTruncated) {
  const auto short_id = sd::to_cdr(sample_telemetry("uav7"));
  // Header, length 5, "uav7\0", padding to the 8-byte alignment of stamp_s (body offset 16).
  ASSERT_EQ(short_id[4 + (short_id[1] == 1 ? 0 : 3)], 5);
  const std::string long_id = "uav-long-name-1";  // 15 characters
  std::vector<std::uint8_t> bytes(short_id.begin(), short_id.begin() + 4);
  const std::uint32_t length = static_cast<std::uint32_t>(long_id.size() + 1);
  for (int i = 0; i < 4; ++i) {
    bytes.push_back(static_cast<std::uint8_t>(length >> (8 * (short_id[1] == 1 ? i : 3 - i))));
  }
  bytes.insert(bytes.end(), long_id.begin(), long_id.end());
  bytes.resize(bytes.size() + 1 + 4);  // NUL, then padding to body offset 24
  bytes.insert(bytes.end(), short_id.begin() + 20, short_id.end());
  try {
    sd::from_cdr<msg::Telemetry>(bytes);
    ADD_FAILURE() << "a 15-character vehicle id deserialized";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle_id has 15 characters, at most 11 fit the key"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(sd::key_of(*sd::find_topic("sunfleet/telemetry"), bytes), std::invalid_argument);
}

TEST(RawDds, ARawReaderGetsTheTypedWritersBytesInstanceAndWriter) {
  const int domain = random_domain();
  sd::Participant typed({.domain = domain});
  sd::Participant raw({.domain = domain});
  Inbox<sd::RawSample> got;
  Inbox<sd::Sample<msg::Telemetry>> typed_got;
  auto reader = raw.raw_reader(*sd::find_topic("sunfleet/telemetry"),
                               {.on_sample = [&](sd::RawSample&& s) { got.push(std::move(s)); }});
  auto typed_reader = typed.reader<msg::Telemetry>(
      {.on_sample = [&](const msg::Telemetry& t, const sd::SampleInfo& i) { typed_got.push({t, i}); }});
  sd::Participant writer_side({.domain = domain});
  auto writer = writer_side.writer<msg::Telemetry>();
  // Matched on both sides: telemetry is best effort, and a reader drops what a writer it has
  // not matched yet sends it, though that writer already counts the reader.
  ASSERT_TRUE(writer.wait_for_readers(2, 10s));
  ASSERT_TRUE(reader.wait_for_writers(1, 10s));
  ASSERT_TRUE(typed_reader.wait_for_writers(1, 10s));
  for (int i = 0; i < 5; ++i) {
    msg::Telemetry t = sample_telemetry(i % 2 ? "uav1" : "uav2");
    t.stamp_s(i);
    writer.write(t);
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_TRUE(eventually([&] { return got.size() == 5 && typed_got.size() == 5; }, 10s));
  const auto raws = got.values();
  const auto typeds = typed_got.values();
  for (std::size_t i = 0; i < raws.size(); ++i) {
    EXPECT_EQ(sd::from_cdr<msg::Telemetry>(raws[i].payload), typeds[i].data);
    EXPECT_EQ(raws[i].info.instance, typeds[i].info.instance);
    EXPECT_EQ(raws[i].info.writer, typeds[i].info.writer);
    EXPECT_EQ(raws[i].sequence, static_cast<std::int64_t>(i + 1));
    EXPECT_GT(raws[i].reception_time.time_since_epoch().count(), 0);
  }
  EXPECT_NE(raws[0].info.instance, raws[1].info.instance);
  EXPECT_EQ(raws[0].info.instance, raws[2].info.instance);
}

TEST(RawDds, ARawWritersBytesReachTypedReadersOnTheirInstanceDisposalsToo) {
  const int domain = random_domain();
  sd::Participant source({.domain = domain});
  sd::Participant raw({.domain = domain});
  sd::Participant sink({.domain = domain});
  // The handles a typed writer gives the instances, learnt by a raw reader as a recorder does.
  Inbox<sd::RawSample> recorded;
  auto recorder = raw.raw_reader(*sd::find_topic("sunfleet/plan"),
                                 {.on_sample = [&](sd::RawSample&& s) { recorded.push(std::move(s)); }});
  {
    auto plans = source.writer<msg::MissionPlan>();
    ASSERT_TRUE(plans.wait_for_readers(1, 10s));
    msg::MissionPlan p;
    p.vehicle_id("uav3");
    p.plan_id("p1");
    plans.write(p);
    ASSERT_TRUE(eventually([&] { return recorded.size() == 1; }, 10s));
  }
  const sd::RawSample original = recorded.values().front();

  Inbox<sd::Sample<msg::MissionPlan>> delivered;
  Inbox<sd::SampleInfo> ended;
  auto reader = sink.reader<msg::MissionPlan>(
      {.on_sample = [&](const msg::MissionPlan& p, const sd::SampleInfo& i) { delivered.push({p, i}); },
       .on_instance_state = [&](const sd::SampleInfo& i) { ended.push(i); }});
  sd::Participant player({.domain = domain});
  auto writer = player.raw_writer(*sd::find_topic("sunfleet/plan"));
  ASSERT_TRUE(writer.wait_for_readers(1, 10s));
  writer.write(original.payload, original.info.instance);
  ASSERT_TRUE(eventually([&] { return delivered.size() == 1; }, 10s));
  EXPECT_EQ(delivered.values()[0].data.plan_id(), "p1");
  EXPECT_EQ(delivered.values()[0].info.instance, original.info.instance);
  writer.dispose(original.info.instance);
  ASSERT_TRUE(eventually([&] { return ended.size() == 1; }, 10s));
  EXPECT_EQ(ended.values()[0].instance_state, sd::InstanceState::disposed);
  EXPECT_EQ(ended.values()[0].instance, original.info.instance);
}

TEST(RawDds, OneParticipantCannotCarryATypeBothRawAndTyped) {
  sd::Participant p({.domain = random_domain()});
  auto typed = p.reader<msg::Command>();
  try {
    auto raw = p.raw_reader(*sd::find_topic("sunfleet/command"));
    ADD_FAILURE() << "a raw reader shared a participant with a typed one";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("already used typed"), std::string::npos) << e.what();
  }
}

}  // namespace
