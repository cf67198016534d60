#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <ctime>
#include <map>
#include <set>
#include <string>

#include "sunfleet/report_store/export.hpp"

namespace sunfleet::report_store {
namespace {

constexpr double kMapMaxWidthPx = 900.0;
constexpr double kMapMaxHeightPx = 700.0;
constexpr double kMapMarginPx = 12.0;
constexpr double kMarkerRadiusPx = 4.5;

/// CSS names and marker colours, by class in kAnomalyClasses order.
constexpr std::array<std::string_view, 5> kClassCss{"soiling", "crack", "bird", "hot_spot", "other"};
constexpr std::array<std::string_view, 5> kClassColour{"#c49a00", "#d62728", "#7b3fb0", "#ff7f0e", "#4d4d4d"};

std::string_view css(AnomalyClass c) { return kClassCss.at(static_cast<std::size_t>(c)); }

std::string escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// RFC 4648 base64 with padding.
std::string base64(std::span<const std::uint8_t> bytes) {
  constexpr std::string_view kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t chunk = 0;
    for (std::size_t k = 0; k < 3; ++k) chunk = (chunk << 8) | (k < n ? bytes[i + k] : 0u);
    for (std::size_t k = 0; k < 4; ++k) out += k <= n ? kAlphabet[(chunk >> (18 - 6 * k)) & 0x3F] : '=';
  }
  return out;
}

std::string time_text(const std::optional<WallTime>& t) {
  if (!t) return "—";
  const std::time_t seconds = std::chrono::system_clock::to_time_t(*t);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  std::array<char, 32> text{};
  std::strftime(text.data(), text.size(), "%Y-%m-%d %H:%M:%S UTC", &utc);
  return text.data();
}

/// Field frame (m, y north) to map pixels (y down).
class MapFrame {
 public:
  explicit MapFrame(Eigen::AlignedBox2d bounds) : bounds_(bounds) {
    const Eigen::Vector2d extent = bounds_.sizes().cwiseMax(1.0);
    scale_ = std::min(kMapMaxWidthPx / extent.x(), kMapMaxHeightPx / extent.y());
    size_ = extent * scale_ + Eigen::Vector2d::Constant(2.0 * kMapMarginPx);
  }
  Eigen::Vector2d operator()(const Eigen::Vector2d& p) const {
    return {kMapMarginPx + (p.x() - bounds_.min().x()) * scale_, kMapMarginPx + (bounds_.max().y() - p.y()) * scale_};
  }
  std::string points(const field::Polygon& polygon) const {
    std::string out;
    for (const auto& p : polygon) {
      const Eigen::Vector2d q = (*this)(p);
      out += fmt::format("{}{:.1f},{:.1f}", out.empty() ? "" : " ", q.x(), q.y());
    }
    return out;
  }
  const Eigen::Vector2d& size() const { return size_; }

 private:
  Eigen::AlignedBox2d bounds_;
  double scale_ = 1.0;  ///< px/m
  Eigen::Vector2d size_;
};

std::vector<field::Panel> all_panels(const field::Field& field) {
  std::vector<field::Panel> panels;
  panels.reserve(field::panel_count(field));
  for (std::size_t r = 0; r < field.rows.size(); ++r)
    for (int i = 1; i <= field.rows[r].panels; ++i)
      panels.push_back(field::make_panel(field.rows[r], static_cast<int>(r) + 1, i));
  return panels;
}

std::string svg_map(const MissionSummary& summary, const field::Field& field) {
  const auto panels = all_panels(field);
  Eigen::AlignedBox2d bounds;
  for (const auto& p : field.geofence) bounds.extend(p);
  for (const auto& zone : field.no_fly_zones)
    for (const auto& p : zone) bounds.extend(p);
  for (const auto& panel : panels)
    for (const auto& p : panel.footprint()) bounds.extend(p);
  for (const auto& r : summary.reports) bounds.extend(Eigen::Vector2d(r.position.head<2>()));
  if (bounds.isEmpty()) bounds.extend(Eigen::Vector2d::Zero());
  const MapFrame map(bounds);

  std::set<PanelId> seen;
  for (const auto& s : summary.panels_seen) seen.insert(s.panel);

  std::string svg = fmt::format(R"(<svg class="map" width="{:.0f}" height="{:.0f}" viewBox="0 0 {:.0f} {:.0f}">)",
                                map.size().x(), map.size().y(), map.size().x(), map.size().y());
  svg += '\n';
  if (!field.geofence.empty())
    svg += fmt::format(R"(<polygon class="geofence" points="{}"/>)", map.points(field.geofence)) + '\n';
  for (const auto& zone : field.no_fly_zones)
    svg += fmt::format(R"(<polygon class="no-fly" points="{}"/>)", map.points(zone)) + '\n';
  for (const auto& panel : panels)
    svg +=
        fmt::format(R"(<polygon class="panel{}" points="{}"><title>{}</title></polygon>)",
                    seen.contains(panel.id) ? " seen" : "", map.points(panel.footprint()), field::to_string(panel.id)) +
        '\n';
  for (const auto& r : summary.reports) {
    const Eigen::Vector2d q = map(r.position.head<2>());
    svg += fmt::format(
        R"(<circle class="finding {}" cx="{:.1f}" cy="{:.1f}" r="{}"><title>{} {} on {}, confidence {:.2f}, observations {}</title></circle>)",
        css(r.anomaly_class), q.x(), q.y(), kMarkerRadiusPx, escape(r.id), field::to_string(r.anomaly_class),
        field::to_string(r.panel), r.confidence, r.observations);
    svg += '\n';
  }
  return svg + "</svg>\n";
}

std::string style() {
  std::string css_text = R"(body { font-family: sans-serif; margin: 1.5em; color: #222; }
table.counts { border-collapse: collapse; margin: 1em 0; }
table.counts td, table.counts th { border: 1px solid #bbb; padding: 0.2em 0.8em; text-align: left; }
.swatch { display: inline-block; width: 0.8em; height: 0.8em; border-radius: 50%; margin-right: 0.4em; }
svg.map { border: 1px solid #bbb; background: #f4f1e8; }
.geofence { fill: none; stroke: #2a7f2a; stroke-width: 1.5; stroke-dasharray: 6 4; }
.no-fly { fill: #e8b0b0; fill-opacity: 0.6; stroke: #b03030; }
.panel { fill: #cfd6de; stroke: #7f8c99; stroke-width: 0.5; }
.panel.seen { fill: #5b8fc7; }
.finding { stroke: #fff; stroke-width: 1.2; }
.thumbs { display: flex; flex-wrap: wrap; gap: 1em; }
figure { margin: 0; }
figcaption { font-size: 0.85em; }
)";
  for (AnomalyClass c : kAnomalyClasses) {
    const auto colour = kClassColour.at(static_cast<std::size_t>(c));
    css_text += fmt::format(".finding.{0} {{ fill: {1}; }} .swatch.{0} {{ background: {1}; }}\n", css(c), colour);
  }
  return css_text;
}

}  // namespace

std::string to_html(const MissionSummary& summary, const field::Field& field) {
  const Mission& m = summary.mission;
  const std::size_t panels = field::panel_count(field);
  const double coverage =
      panels ? 100.0 * static_cast<double>(summary.panels_seen.size()) / static_cast<double>(panels) : 0.0;

  std::string html = fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{} — sunfleet inspection</title>\n"
      "<style>\n{}</style>\n</head>\n<body>\n<h1>{}</h1>\n",
      escape(m.name), style(), escape(m.name));
  html += fmt::format(
      "<p>Mission <code>{}</code> over field <b>{}</b>, {}. Started {}, ended {}.</p>\n"
      "<p>{} reports; {} of {} panels seen ({:.1f} %).</p>\n",
      escape(m.id), escape(m.field_name), to_string(m.state), time_text(m.started), time_text(m.ended),
      summary.reports.size(), summary.panels_seen.size(), panels, coverage);

  std::map<AnomalyClass, int> counts;
  for (const auto& r : summary.reports) ++counts[r.anomaly_class];
  html += "<table class=\"counts\">\n<tr><th>class</th><th>reports</th></tr>\n";
  for (AnomalyClass c : kAnomalyClasses)
    html += fmt::format("<tr><td><span class=\"swatch {}\"></span>{}</td><td>{}</td></tr>\n", css(c),
                        field::to_string(c), counts[c]);
  html += "</table>\n";

  html += "<h2>Map</h2>\n" + svg_map(summary, field);

  html += "<h2>Thumbnails</h2>\n<div class=\"thumbs\">\n";
  for (const auto& r : summary.reports) {
    if (!r.thumbnail) continue;
    const Thumbnail& t = *r.thumbnail;
    html += fmt::format(
        "<figure><img src=\"data:image/jpeg;base64,{}\" width=\"{}\" height=\"{}\" alt=\"{}\">"
        "<figcaption>{} — {} on {}, confidence {:.2f}</figcaption></figure>\n",
        base64(t.jpeg), t.width_px, t.height_px, escape(r.id), escape(r.id), field::to_string(r.anomaly_class),
        field::to_string(r.panel), t.confidence);
  }
  return html + "</div>\n</body>\n</html>\n";
}

}  // namespace sunfleet::report_store
