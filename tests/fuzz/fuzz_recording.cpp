// Damaged recordings (see damaged_copy.hpp) through what `sunfleet-replay info / play /
// reprocess` read: the header tables, the summary, every sample in order, the latest state per
// vehicle, and each payload decoded as its topic's type. A damaged file may be refused or read in
// part with its problems named, never crash or hang.
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include <sunfleet/dds/cdr.hpp>
#include <sunfleet/dds/types.hpp>
#include <sunfleet/recording/reader.hpp>
#include <sunfleet/recording/writer.hpp>

#include "damaged_copy.hpp"

namespace rec = sunfleet::recording;
namespace msg = sunfleet::msg;
namespace sd = sunfleet::dds_io;

namespace {

/// A recording of two vehicles' telemetry and one camera frame, as the recorder writes it.
const std::vector<std::uint8_t>& original() {
  static const std::vector<std::uint8_t> bytes = [] {
    const auto file = sunfleet::fuzz::scratch_dir() / "original.sfrec";
    std::filesystem::remove(file);
    {
      rec::Writer w(file, {.mission_id = "m1", .field_name = "f.json", .field_json = "{}", .fleet = {"uav1", "uav2"}});
      const int telemetry = w.topic("sunfleet/telemetry", "sunfleet::msg::Telemetry", "vehicle_id");
      const int camera = w.topic("sunfleet/camera", "sunfleet::msg::CameraFrame", "vehicle_id");
      for (int i = 0; i < 40; ++i) {
        msg::Telemetry t;
        t.vehicle_id(i % 2 ? "uav2" : "uav1");
        t.stamp_s(0.02 * i);
        t.position_m({0.1 * i, 2.0, 5.0});
        w.write({.topic = telemetry, .key = t.vehicle_id().to_string(), .sequence = i / 2 + 1,
                 .receive_ns = 1'000'000'000 + 20'000'000LL * i, .payload = sd::to_cdr(t)});
      }
      msg::CameraFrame c;
      c.vehicle_id("uav1");
      c.data(std::vector<std::uint8_t>(300, 7));
      w.write({.topic = camera, .key = "uav1", .sequence = 1, .receive_ns = 2'000'000'000, .payload = sd::to_cdr(c)});
      w.close();
    }
    return sunfleet::fuzz::read_bytes(file);
  }();
  return bytes;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const auto file = sunfleet::fuzz::scratch_dir() / "damaged.sfrec";
  sunfleet::fuzz::write_damaged(in, original(), file);
  try {
    const rec::Reader reader(file);
    (void)reader.summary();
    (void)reader.writers();
    (void)reader.latest("sunfleet/telemetry", reader.last_ns());
    rec::Cursor cursor = reader.cursor();
    while (const auto s = cursor.next()) {
      const rec::Topic* topic = reader.topic(s->topic);
      if (topic == nullptr || s->kind != rec::SampleKind::data) continue;
      try {
        if (topic->name == "sunfleet/telemetry") (void)sd::from_cdr<msg::Telemetry>(s->payload);
        if (topic->name == "sunfleet/camera") (void)sd::from_cdr<msg::CameraFrame>(s->payload);
      } catch (const std::invalid_argument&) {
      }
    }
    (void)reader.problems();
  } catch (const std::runtime_error&) {
  }
  return 0;
}
