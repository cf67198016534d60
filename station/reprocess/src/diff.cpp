#include <sunfleet/reprocess/reprocess.hpp>

#include <algorithm>
#include <limits>
#include <tuple>

#include <fmt/format.h>

namespace sunfleet::reprocess {

std::string_view to_string(Change c) {
  switch (c) {
    case Change::same: return "same";
    case Change::moved: return "moved";
    case Change::reclassified: return "reclassified";
    case Change::added: return "new";
    case Change::lost: return "lost";
  }
  return "same";
}

std::vector<DiffEntry> diff(std::vector<Finding> live, std::vector<Finding> fresh, const DiffConfig& config) {
  // Every candidate pair on one panel within the radius, closest first; ties by ids, so that the
  // pairing never depends on the input order.
  struct Pair {
    double distance;
    std::size_t live, fresh;
  };
  const auto by_id = [](const Finding& a, const Finding& b) { return a.id < b.id; };
  std::sort(live.begin(), live.end(), by_id);
  std::sort(fresh.begin(), fresh.end(), by_id);
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < live.size(); ++i) {
    for (std::size_t j = 0; j < fresh.size(); ++j) {
      if (live[i].panel != fresh[j].panel) continue;
      const double d = (live[i].position - fresh[j].position).norm();
      if (d <= config.match_radius_m) pairs.push_back({d, i, j});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return std::tie(a.distance, a.live, a.fresh) < std::tie(b.distance, b.live, b.fresh);
  });
  std::vector<bool> live_used(live.size()), fresh_used(fresh.size());
  std::vector<DiffEntry> out;
  for (const Pair& p : pairs) {
    if (live_used[p.live] || fresh_used[p.fresh]) continue;
    live_used[p.live] = fresh_used[p.fresh] = true;
    const Finding& l = live[p.live];
    const Finding& f = fresh[p.fresh];
    const Change c = l.anomaly_class != f.anomaly_class ? Change::reclassified
                     : p.distance > config.moved_m     ? Change::moved
                                                       : Change::same;
    out.push_back({c, l.id, f.id, l.panel, l.anomaly_class, f.anomaly_class, p.distance});
  }
  for (std::size_t i = 0; i < live.size(); ++i) {
    if (!live_used[i]) out.push_back({Change::lost, live[i].id, "", live[i].panel, live[i].anomaly_class, "", 0.0});
  }
  for (std::size_t j = 0; j < fresh.size(); ++j) {
    if (!fresh_used[j])
      out.push_back({Change::added, "", fresh[j].id, fresh[j].panel, "", fresh[j].anomaly_class, 0.0});
  }
  std::sort(out.begin(), out.end(), [](const DiffEntry& a, const DiffEntry& b) {
    return std::tie(a.panel, a.live_id, a.fresh_id) < std::tie(b.panel, b.live_id, b.fresh_id);
  });
  return out;
}

namespace {

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string quoted = "\"";
  for (const char c : s) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

}  // namespace

std::string diff_csv(const std::vector<DiffEntry>& entries) {
  std::string out = "change,panel,live_id,fresh_id,live_class,fresh_class,distance_m\r\n";
  for (const DiffEntry& e : entries) {
    out += fmt::format("{},{},{},{},{},{},{:.4f}\r\n", to_string(e.change), csv_field(e.panel),
                       csv_field(e.live_id), csv_field(e.fresh_id), e.live_class, e.fresh_class, e.distance_m);
  }
  return out;
}

}  // namespace sunfleet::reprocess
