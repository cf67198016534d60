#include <fmt/format.h>

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <ctime>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>

#include "sunfleet/report_store/export.hpp"

namespace sunfleet::report_store {
namespace {

constexpr double kMapMaxWidthPx = 900.0;
constexpr double kMapMaxHeightPx = 700.0;
constexpr double kMapMarginPx = 12.0;
constexpr double kMarkerRadiusPx = 4.5;
/// Thumbnails are cut 64 px and up; shown smaller than this a defect cannot be made out.
constexpr int kThumbnailMinWidthPx = 200;

/// false_colour()'s palette, cold to hot, RGB; the pixels and the scale bar both come from it.
constexpr std::array<std::array<int, 3>, 6> kIron{
    {{0, 0, 16}, {60, 0, 120}, {160, 20, 130}, {230, 80, 30}, {255, 180, 0}, {255, 250, 210}}};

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

/// The palette's colour at t in [0, 1], RGB.
std::array<int, 3> iron(double t) {
  const double at = std::clamp(t, 0.0, 1.0) * (kIron.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(at), kIron.size() - 2);
  const double f = at - static_cast<double>(i);
  std::array<int, 3> rgb{};
  for (std::size_t k = 0; k < 3; ++k)
    rgb[k] = static_cast<int>(std::lround(kIron[i][k] + f * (kIron[i + 1][k] - kIron[i][k])));
  return rgb;
}

}  // namespace

std::optional<FalseColour> false_colour(const ThermalCrop& crop) {
  const cv::Mat raw(1, static_cast<int>(crop.png.size()), CV_8UC1, const_cast<std::uint8_t*>(crop.png.data()));
  const cv::Mat grey = cv::imdecode(raw, cv::IMREAD_GRAYSCALE);
  if (grey.empty()) return std::nullopt;
  double lo = 0.0, hi = 0.0;
  cv::minMaxLoc(grey, &lo, &hi);
  hi = std::max(hi, lo + 1.0);
  cv::Mat lut(1, 256, CV_8UC3);
  for (int v = 0; v < 256; ++v) {
    const auto rgb = iron((v - lo) / (hi - lo));
    lut.at<cv::Vec3b>(v) = cv::Vec3b(static_cast<std::uint8_t>(rgb[2]), static_cast<std::uint8_t>(rgb[1]),
                                     static_cast<std::uint8_t>(rgb[0]));
  }
  cv::Mat grey3, coloured;
  cv::cvtColor(grey, grey3, cv::COLOR_GRAY2BGR);
  cv::LUT(grey3, lut, coloured);
  FalseColour out;
  cv::imencode(".png", coloured, out.png);
  const double per_level = (crop.max_c - crop.min_c) / 255.0;
  out.low_c = crop.min_c + lo * per_level;
  out.high_c = crop.min_c + hi * per_level;
  return out;
}

namespace {

/// The palette as a CSS gradient, cold at the bottom.
std::string iron_gradient() {
  std::string stops;
  for (std::size_t i = 0; i < kIron.size(); ++i)
    stops += fmt::format(", rgb({}, {}, {}) {:.0f}%", kIron[i][0], kIron[i][1], kIron[i][2],
                         100.0 * static_cast<double>(i) / static_cast<double>(kIron.size() - 1));
  return "linear-gradient(to top" + stops + ")";
}

/// An image shown `scale` times its size with the detector's box drawn over it.
std::string crop_html(std::string_view mime, std::span<const std::uint8_t> bytes, const Thumbnail& t, double scale,
                      std::string_view alt) {
  const int width = static_cast<int>(std::lround(t.width_px * scale));
  const int height = static_cast<int>(std::lround(t.height_px * scale));
  std::string out = fmt::format(
      "<div class=\"crop\" style=\"width: {0}px; height: {1}px\"><img src=\"data:{2};base64,{3}\" width=\"{0}\" "
      "height=\"{1}\" alt=\"{4}\">",
      width, height, mime, base64(bytes), escape(alt));
  if (const auto& b = t.box)
    out += fmt::format("<span class=\"box\" style=\"left: {:.0f}px; top: {:.0f}px; width: {:.0f}px; height: {:.0f}px\"></span>",
                       b->x * scale, b->y * scale, b->width * scale, b->height * scale);
  return out + "</div>";
}

/// A report's thumbnails: the visible crop, and beside it the thermal crop in false colour with its
/// scale in °C, both at least kThumbnailMinWidthPx wide with the detector's box on them.
std::string thumbnail_html(const Report& r) {
  const Thumbnail& t = *r.thumbnail;
  const double scale = t.width_px > 0 ? std::max(1.0, static_cast<double>(kThumbnailMinWidthPx) / t.width_px) : 1.0;
  std::string out = "<figure><div class=\"pair\">" + crop_html("image/jpeg", t.jpeg, t, scale, r.id + " visible");
  std::string note;
  if (t.thermal) {
    if (const auto fc = false_colour(*t.thermal)) {
      const int height = static_cast<int>(std::lround(t.height_px * scale));
      out += crop_html("image/png", fc->png, t, scale, r.id + " thermal");
      out += fmt::format(
          "<div class=\"scale\"><span>{:.1f} °C</span><div class=\"bar\" style=\"height: {}px; background: {}\">"
          "</div><span>{:.1f} °C</span></div>",
          fc->high_c, std::max(40, height - 40), iron_gradient(), fc->low_c);
    } else {
      note = "; the stored thermal crop does not decode";
    }
  } else {
    note = t.box ? "; the frame had no thermal channel" : "; stored before thermal crops were kept";
  }
  const std::string delta = r.delta_t_c ? fmt::format(", ΔT {:.1f} °C", *r.delta_t_c) : std::string();
  return out + fmt::format("</div><figcaption>{} — {} on {}, {}{}, confidence {:.2f}{}</figcaption></figure>\n",
                           escape(r.id), field::to_string(r.anomaly_class), field::to_string(r.panel),
                           to_string(severity(r)), delta, t.confidence, note);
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
  std::map<PanelId, std::string> unreachable;
  for (const auto& u : summary.unreachable) unreachable.emplace(u.panel, u.reason);

  std::string svg = fmt::format(R"(<svg class="map" width="{:.0f}" height="{:.0f}" viewBox="0 0 {:.0f} {:.0f}">)",
                                map.size().x(), map.size().y(), map.size().x(), map.size().y());
  svg += '\n';
  svg +=
      "<defs><pattern id=\"unreachable\" width=\"5\" height=\"5\" patternUnits=\"userSpaceOnUse\" "
      "patternTransform=\"rotate(45)\"><rect width=\"5\" height=\"5\" fill=\"#cfd6de\"/>"
      "<rect width=\"2\" height=\"5\" fill=\"#b03030\"/></pattern></defs>\n";
  if (!field.geofence.empty())
    svg += fmt::format(R"(<polygon class="geofence" points="{}"/>)", map.points(field.geofence)) + '\n';
  for (const auto& zone : field.no_fly_zones)
    svg += fmt::format(R"(<polygon class="no-fly" points="{}"/>)", map.points(zone)) + '\n';
  for (const auto& panel : panels) {
    const auto out_of_reach = unreachable.find(panel.id);
    const std::string title = out_of_reach == unreachable.end()
                                  ? field::to_string(panel.id)
                                  : field::to_string(panel.id) + ": unreachable, " + escape(out_of_reach->second);
    svg += fmt::format(R"(<polygon class="panel{}{}" points="{}"><title>{}</title></polygon>)",
                       seen.contains(panel.id) ? " seen" : "", out_of_reach == unreachable.end() ? "" : " unreachable",
                       map.points(panel.footprint()), title) +
           '\n';
  }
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

/// The map's key: what each colour and outline stands for.
std::string legend() {
  std::string out = "<ul class=\"legend\">\n";
  for (AnomalyClass c : kAnomalyClasses)
    out += fmt::format("<li><span class=\"swatch {}\"></span>{}</li>\n", css(c), field::to_string(c));
  out +=
      "<li><span class=\"key panel seen\"></span>panel seen</li>\n"
      "<li><span class=\"key panel\"></span>panel not seen</li>\n"
      "<li><span class=\"key panel unreachable\"></span>panel unreachable (no-fly zone)</li>\n"
      "<li><span class=\"key no-fly\"></span>no-fly zone</li>\n"
      "<li><span class=\"key geofence\"></span>geofence</li>\n";
  return out + "</ul>\n";
}

/// The panel's size, m, when the field has its row; a report may name a panel of another
/// version of the field.
std::optional<Eigen::Vector2d> panel_size(const field::Field& field, PanelId id) {
  if (id.row < 1 || static_cast<std::size_t>(id.row) > field.rows.size()) return std::nullopt;
  const field::Row& row = field.rows[static_cast<std::size_t>(id.row) - 1];
  if (id.index < 1 || id.index > row.panels) return std::nullopt;
  return Eigen::Vector2d(row.panel_width, row.panel_length);
}

std::string findings_table(const MissionSummary& summary, const field::Field& field) {
  std::string out =
      "<table class=\"findings\">\n<tr><th>id</th><th>class</th><th>severity</th><th>row</th><th>panel</th>"
      "<th>on the panel (u along the row, v up the slope)</th><th>latitude, longitude</th><th>first seen</th>"
      "<th>ΔT against the panel's median</th><th>observations</th><th>confidence</th><th>recommended action</th>"
      "</tr>\n";
  for (const Report& r : summary.reports) {
    const auto size = panel_size(field, r.panel);
    const std::string on_panel =
        size ? fmt::format("u {:.2f} of {:.2f} m, v {:.2f} of {:.2f} m", r.panel_uv.x(), size->x(), r.panel_uv.y(),
                           size->y())
             : fmt::format("u {:.2f} m, v {:.2f} m (panel not in the field)", r.panel_uv.x(), r.panel_uv.y());
    std::string where = "—";
    if (field.wgs84_origin) {
      const Eigen::Vector2d ll = lat_lon(r, *field.wgs84_origin);
      where = fmt::format("{:.7f}, {:.7f}", ll.x(), ll.y());
    }
    const Severity sev = severity(r);
    const std::string delta = r.delta_t_c ? fmt::format("{:.1f} °C", *r.delta_t_c)
                              : r.anomaly_class == AnomalyClass::hot_spot ? std::string("not measured")
                                                                          : std::string("—");
    out += fmt::format(
        "<tr><td>{}</td><td><span class=\"swatch {}\"></span>{}</td><td class=\"sev {}\">{}</td><td>{}</td>"
        "<td>{}</td><td>{}</td><td>{}</td><td>{:.1f} s</td><td>{}</td><td>{}</td><td>{:.2f}</td><td>{}</td></tr>\n",
        escape(r.id), css(r.anomaly_class), field::to_string(r.anomaly_class), to_string(sev), to_string(sev),
        field::row_name(r.panel.row), field::to_string(r.panel), on_panel, where, r.first_seen_s, delta,
        r.observations, r.confidence, escape(recommended_action(r)));
  }
  return out + "</table>\n";
}

/// Seen panels per row, counting only the panels the field has.
std::string row_coverage(const MissionSummary& summary, const field::Field& field) {
  std::set<PanelId> seen;
  for (const auto& s : summary.panels_seen) seen.insert(s.panel);
  std::string out =
      "<table class=\"coverage\">\n<tr><th>row</th><th>panels</th><th>seen</th><th></th><th>not seen</th></tr>\n";
  for (std::size_t r = 0; r < field.rows.size(); ++r) {
    const int row = static_cast<int>(r) + 1;
    int n = 0;
    std::string missing;
    for (int i = 1; i <= field.rows[r].panels; ++i) {
      if (seen.contains({row, i})) {
        ++n;
      } else {
        missing += (missing.empty() ? "" : ", ") + field::to_string({row, i});
      }
    }
    const double percent = 100.0 * n / std::max(1, field.rows[r].panels);
    out += fmt::format(
        "<tr><td>{}</td><td>{}</td><td>{} ({:.0f} %)</td><td><span class=\"bar\"><span style=\"width: {:.0f}%\">"
        "</span></span></td><td>{}</td></tr>\n",
        field::row_name(row), field.rows[r].panels, n, percent, percent, missing.empty() ? "—" : missing);
  }
  return out + "</table>\n";
}

/// The power the findings take: each panel's affected share times the rating.
std::string power_affected(const MissionSummary& summary, const field::Field& field) {
  const std::map<PanelId, double> share = affected_shares(summary.reports, field);
  double affected_w = 0.0;
  for (const auto& [panel, s] : share) affected_w += s * kDefaultPanelRatingW;
  const double installed_w = static_cast<double>(field::panel_count(field)) * kDefaultPanelRatingW;
  const auto elsewhere = std::count_if(summary.reports.begin(), summary.reports.end(),
                                       [&](const Report& r) { return !field::has_panel(field, r.panel); });
  return fmt::format(
      "<p class=\"power\">Estimated power affected: <b>{:.0f} W</b> of {:.1f} kW installed ({:.2f} %), on {} panels{}. "
      "The field file gives no panel rating, so every panel is taken as {:.0f} W. {}</p>\n",
      affected_w, installed_w / 1000.0, installed_w > 0 ? 100.0 * affected_w / installed_w : 0.0, share.size(),
      elsewhere > 0 ? fmt::format(" ({} findings on panels the field does not have are not counted)", elsewhere) : "",
      kDefaultPanelRatingW, kAffectedMethod);
}

/// ", 2 unreachable: under no-fly zone 0" (counts per reason when they differ); empty for none.
std::string unreachable_text(const std::vector<UnreachablePanel>& unreachable) {
  if (unreachable.empty()) return {};
  std::map<std::string, std::size_t> reasons;
  for (const auto& u : unreachable) ++reasons[u.reason];
  std::string parts;
  for (const auto& [reason, n] : reasons) {
    parts += (parts.empty() ? "" : ", ") + (reasons.size() == 1 ? reason : fmt::format("{} {}", n, reason));
  }
  return fmt::format(", {} unreachable: {}", unreachable.size(), parts);
}

std::string style() {
  std::string css_text = R"(body { font-family: sans-serif; margin: 1.5em; color: #222; }
table { border-collapse: collapse; margin: 1em 0; }
td, th { border: 1px solid #bbb; padding: 0.2em 0.6em; text-align: left; vertical-align: top; }
table.findings { font-size: 0.85em; }
.sev.major { background: #f4b6b6; font-weight: bold; }
.sev.moderate { background: #fbe0a8; }
.sev.minor { background: #e3efd9; }
.swatch { display: inline-block; width: 0.8em; height: 0.8em; border-radius: 50%; margin-right: 0.4em; }
.map-box { display: flex; gap: 1.5em; align-items: flex-start; }
ul.legend { list-style: none; padding: 0; margin: 0; }
ul.legend li { margin: 0.3em 0; }
.key { display: inline-block; width: 1.4em; height: 0.9em; margin-right: 0.4em; vertical-align: middle; }
span.key.geofence { border: 2px dashed #2a7f2a; background: none; }
span.key.no-fly { background: #e8b0b0; border: 1px solid #b03030; }
span.key.panel { background: #cfd6de; border: 1px solid #7f8c99; }
span.key.panel.seen { background: #5b8fc7; }
span.key.panel.unreachable { background: repeating-linear-gradient(45deg, #b03030 0 2px, #cfd6de 2px 5px); }
.bar { display: inline-block; width: 10em; height: 0.8em; background: #ddd; }
.bar span { display: block; height: 100%; background: #5b8fc7; }
svg.map { border: 1px solid #bbb; background: #f4f1e8; }
.geofence { fill: none; stroke: #2a7f2a; stroke-width: 1.5; stroke-dasharray: 6 4; }
.no-fly { fill: #e8b0b0; fill-opacity: 0.6; stroke: #b03030; }
.panel { fill: #cfd6de; stroke: #7f8c99; stroke-width: 0.5; }
.panel.seen { fill: #5b8fc7; }
.panel.unreachable { fill: url(#unreachable); stroke: #b03030; stroke-width: 1; }
.finding { stroke: #fff; stroke-width: 1.2; }
.thumbs { display: flex; flex-wrap: wrap; gap: 1.5em; }
figure { margin: 0; }
.pair { display: flex; gap: 0.5em; align-items: center; }
.crop { position: relative; border: 1px solid #888; }
.crop img { display: block; }
.crop .box { position: absolute; box-sizing: border-box; border: 2px solid #00e5ff; box-shadow: 0 0 0 1px #000; }
.scale { display: flex; flex-direction: column; align-items: center; font-size: 0.75em; gap: 0.2em; }
.scale .bar { width: 1em; border: 1px solid #888; }
figcaption { font-size: 0.85em; max-width: 480px; }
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
  std::size_t seen = 0;
  for (const auto& s : summary.panels_seen) seen += panel_size(field, s.panel) ? 1 : 0;
  const double coverage = panels ? 100.0 * static_cast<double>(seen) / static_cast<double>(panels) : 0.0;

  std::string html = fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{} — sunfleet inspection</title>\n"
      "<style>\n{}</style>\n</head>\n<body>\n<h1>{}</h1>\n",
      escape(m.name), style(), escape(m.name));
  html += fmt::format(
      "<p>Mission <code>{}</code> over field <b>{}</b>, {}. Started {}, ended {}.</p>\n"
      "<p>{} reports; {} of {} panels seen ({:.1f} %){}.</p>\n",
      escape(m.id), escape(m.field_name), to_string(m.state), time_text(m.started), time_text(m.ended),
      summary.reports.size(), seen, panels, coverage, escape(unreachable_text(summary.unreachable)));

  std::map<AnomalyClass, int> counts;
  std::map<Severity, int> by_severity;
  for (const auto& r : summary.reports) {
    ++counts[r.anomaly_class];
    ++by_severity[severity(r)];
  }
  html += "<table class=\"counts\">\n<tr><th>class</th><th>reports</th></tr>\n";
  for (AnomalyClass c : kAnomalyClasses)
    html += fmt::format("<tr><td><span class=\"swatch {}\"></span>{}</td><td>{}</td></tr>\n", css(c),
                        field::to_string(c), counts[c]);
  html += "</table>\n";
  html += fmt::format("<p>By severity: {} major, {} moderate, {} minor.</p>\n", by_severity[Severity::major],
                      by_severity[Severity::moderate], by_severity[Severity::minor]);
  html += power_affected(summary, field);

  html +=
      "<h2>Findings</h2>\n<p>Severity after IEC TS 62446-3's classes of abnormality: major is safety relevant (CoA 3), "
      "moderate an abnormality that costs output (CoA 2), minor a maintenance item. A hot spot's is set by its ΔT, "
      "its hottest point above the median of its panel's glass in the thermal frames (the largest of its sightings): "
      "below 10 °C minor, 10 to 20 °C moderate, above 20 °C major; the other classes' by the class.</p>\n";
  html += summary.reports.empty()
              ? fmt::format("<p class=\"none\">No findings: nothing was found on the {} panels seen.</p>\n", seen)
              : findings_table(summary, field);

  html += "<h2>Map</h2>\n<div class=\"map-box\">\n" + svg_map(summary, field) + legend() + "</div>\n";
  html += "<h2>Coverage per row</h2>\n" + row_coverage(summary, field);

  html +=
      "<h2>Thumbnails</h2>\n<p>Each finding's best frame cut around the detector's box (drawn in cyan), centred on "
      "it, twice its longest side or larger: the visible image, and beside it the thermal image over the same "
      "crop in false colour, its scale in °C stretched over the temperatures the crop holds. Shown at least 200 px "
      "wide.</p>\n<div class=\"thumbs\">\n";
  for (const auto& r : summary.reports)
    if (r.thumbnail) html += thumbnail_html(r);
  return html + "</div>\n</body>\n</html>\n";
}

}  // namespace sunfleet::report_store
