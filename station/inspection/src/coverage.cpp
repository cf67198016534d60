#include "sunfleet/inspection/coverage.hpp"

#include <map>

#include "sunfleet/camera/view.hpp"

namespace sunfleet::inspection {

std::vector<report_store::PanelSighting> covered_panels(const field::Field& field,
                                                        const camera::Intrinsics& intrinsics,
                                                        const camera::Pose& pose, double stamp_s,
                                                        const CoverageConfig& config) {
  std::vector<report_store::PanelSighting> out;
  for (const camera::PanelView& v : camera::panels_in_view(field, intrinsics, pose, config.margin_px)) {
    if (v.whole && v.gsd <= config.required_gsd_m) {
      out.push_back({.panel = v.id, .stamp_s = stamp_s, .gsd_m_per_px = v.gsd});
    }
  }
  return out;
}

Coverage mission_coverage(const report_store::ReportStore& store, std::string_view mission_id,
                          const field::Field& field) {
  std::map<field::PanelId, report_store::PanelSeen> seen;
  for (auto& s : store.panels_seen(mission_id)) seen.emplace(s.panel, std::move(s));
  Coverage c;
  for (std::size_t r = 0; r < field.rows.size(); ++r) {
    for (int i = 1; i <= field.rows[r].panels; ++i) {
      const field::PanelId id{.row = static_cast<int>(r) + 1, .index = i};
      ++c.panels;
      const auto it = seen.find(id);
      if (it == seen.end()) {
        c.missing.push_back(id);
      } else {
        c.seen.push_back(it->second);
      }
    }
  }
  return c;
}

}  // namespace sunfleet::inspection
