// Damaged station databases (see damaged_copy.hpp) through what `sunfleet-station mission
// --resume` reads before it flies again: the mission, the latest plans, the reports with their
// observations, the pending sightings and the panels seen. A damaged store must be refused with
// std::runtime_error naming the file; whatever it hands on must hold values a live mission could
// have stored (finite positions, confidences in [0, 1], panels numbered from 1).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include <sunfleet/report_store/report_store.hpp>

#include "damaged_copy.hpp"

namespace rs = sunfleet::report_store;

namespace {

constexpr const char* kMission = "m1";

/// A store as a station leaves it mid-mission: two reports (one with a thumbnail), their
/// observations, a pending sighting, panels seen and a plan.
const std::vector<std::uint8_t>& original() {
  static const std::vector<std::uint8_t> bytes = [] {
    const auto file = sunfleet::fuzz::scratch_dir() / "original.db";
    std::filesystem::remove(file);
    {
      rs::ReportStore s(file);
      s.record_mission({.id = kMission, .name = "fuzz", .field_name = "f", .state = rs::MissionState::running});
      for (int i = 1; i <= 2; ++i) {
        const std::string id = "m1-r" + std::to_string(i);
        s.upsert_report({.id = id, .mission_id = kMission, .anomaly_class = rs::AnomalyClass::crack,
                         .panel = {.row = 1, .index = i}, .position = {1.5 * i, 2.0, 0.6}, .panel_uv = {0.4, 0.3},
                         .confidence = 0.9, .observations = 2, .first_seen_s = 10.0, .last_seen_s = 11.0,
                         .first_vehicle = "uav1",
                         .thumbnail = i == 1 ? std::optional<rs::Thumbnail>({.jpeg = {0xFF, 0xD8, 0xFF, 0xD9},
                                                                             .width_px = 8, .height_px = 8,
                                                                             .confidence = 0.9})
                                             : std::nullopt});
        const rs::Observation o{.report_id = id, .vehicle_id = "uav1", .frame_seq = 7u + i, .stamp_s = 10.0,
                                .position = {1.5 * i, 2.0, 0.6}, .confidence = 0.9};
        s.add_observations({&o, 1});
      }
      const rs::PendingSighting p{.report_id = "m1-r3", .mission_id = kMission, .anomaly_class = rs::AnomalyClass::bird,
                                  .panel = {.row = 2, .index = 1}, .vehicle_id = "uav2", .frame_seq = 3,
                                  .stamp_s = 12.0, .position = {1.0, 5.0, 0.6}, .panel_uv = {0.2, 0.2},
                                  .extent_m = 0.1, .confidence = 0.7};
      s.add_pending_sightings({&p, 1});
      const rs::PanelSighting seen{.panel = {.row = 1, .index = 1}, .stamp_s = 9.0, .gsd_m_per_px = 0.02};
      s.mark_panels_seen(kMission, {&seen, 1});
      s.save_plan({.mission_id = kMission, .vehicle_id = "uav1", .version = 1, .plan = {{"plan_id", "p1"}}});
    }
    return sunfleet::fuzz::read_bytes(file);
  }();
  return bytes;
}

bool unit(double v) { return v >= 0.0 && v <= 1.0; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const auto file = sunfleet::fuzz::scratch_dir() / "damaged.db";
  for (const char* side : {"-wal", "-shm"}) std::filesystem::remove(file.string() + side);
  sunfleet::fuzz::write_damaged(in, original(), file);
  try {
    const rs::ReportStore store(file);
    if (!store.mission(kMission)) return 0;
    (void)store.latest_plans(kMission);
    for (const rs::Report& r : store.reports(kMission)) {
      if (!r.position.allFinite() || !r.panel_uv.allFinite() || !unit(r.confidence) || r.panel.row < 1 ||
          r.panel.index < 1 || r.observations < 1) {
        __builtin_trap();
      }
      for (const rs::Observation& o : store.observations(r.id)) {
        if (!o.position.allFinite() || !unit(o.confidence) || !std::isfinite(o.stamp_s)) __builtin_trap();
      }
    }
    for (const rs::PendingSighting& p : store.pending_sightings(kMission)) {
      if (!p.position.allFinite() || !unit(p.confidence) || !std::isfinite(p.extent_m) || p.extent_m < 0.0) {
        __builtin_trap();
      }
    }
    for (const rs::PanelSeen& p : store.panels_seen(kMission)) {
      if (p.panel.row < 1 || p.panel.index < 1 || !(p.best_gsd_m_per_px > 0.0)) __builtin_trap();
    }
  } catch (const std::runtime_error&) {
  }
  return 0;
}
