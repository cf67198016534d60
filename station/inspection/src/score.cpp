#include "sunfleet/inspection/score.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <tuple>

namespace sunfleet::inspection {

namespace {

double ratio(int num, int den) { return den == 0 ? 1.0 : static_cast<double>(num) / den; }

/// Nearest-rank percentile of sorted values.
double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(sorted.size())));
  return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}

/// The records of RFC 4180 text: fields split at commas, quoted fields unquoted, CRLF or LF line ends.
std::vector<std::vector<std::string>> csv_records(std::string_view text, const std::string& source) {
  std::vector<std::vector<std::string>> records;
  std::vector<std::string> record;
  std::string field;
  bool quoted = false, any = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c != '"') {
        field += c;
      } else if (i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else {
        quoted = false;
      }
    } else if (c == '"') {
      quoted = true;
      any = true;
    } else if (c == ',') {
      record.push_back(std::move(field));
      field.clear();
      any = true;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      if (any || !field.empty()) {
        record.push_back(std::move(field));
        records.push_back(std::move(record));
      }
      field.clear();
      record.clear();
      any = false;
    } else {
      field += c;
      any = true;
    }
  }
  if (quoted) throw std::invalid_argument(source + ": a quoted field is not closed");
  if (any || !field.empty()) {
    record.push_back(std::move(field));
    records.push_back(std::move(record));
  }
  return records;
}

double number(const std::string& text, const std::string& where) {
  double x = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(x)) {
    throw std::invalid_argument(where + ": '" + text + "' is not a number");
  }
  return x;
}

}  // namespace

double ClassScore::precision() const { return ratio(true_positives, true_positives + false_positives); }
double ClassScore::recall() const { return ratio(true_positives, true_positives + false_negatives); }
double ClassScore::f1() const {
  const double p = precision(), r = recall();
  return p + r == 0.0 ? 0.0 : 2.0 * p * r / (p + r);
}

double Score::median_error_m() const {
  if (errors_m.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t n = errors_m.size();
  return n % 2 == 1 ? errors_m[n / 2] : 0.5 * (errors_m[n / 2 - 1] + errors_m[n / 2]);
}
double Score::p95_error_m() const { return percentile(errors_m, 0.95); }

Score score(const field::Field& field, const field::Truth& truth, std::span<const report_store::Report> reports,
            const ScoreConfig& config) {
  if (!(config.tolerance_m >= 0.0)) throw std::invalid_argument("score: tolerance must not be negative");
  // The panels each anomaly touches, for the matching and for naming what lies near a false report.
  std::vector<std::vector<field::AnomalyOnPanel>> parts;
  parts.reserve(truth.anomalies.size());
  for (const field::Anomaly& anomaly : truth.anomalies) parts.push_back(field::panels_touched(field, anomaly));
  // Every admissible (distance, anomaly, report) pair, on any panel the anomaly touches.
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t a = 0; a < truth.anomalies.size(); ++a) {
    const field::Anomaly& anomaly = truth.anomalies[a];
    const Eigen::Vector2d reach = 0.5 * anomaly.size + Eigen::Vector2d::Constant(config.tolerance_m);
    for (const field::AnomalyOnPanel& part : parts[a]) {
      const field::Panel panel = field::panel(field, part.panel);
      // The middle of the piece on this panel: where a report of that piece belongs.
      const Eigen::AlignedBox2d piece =
          Eigen::AlignedBox2d(part.position - 0.5 * anomaly.size, part.position + 0.5 * anomaly.size)
              .intersection(Eigen::AlignedBox2d(Eigen::Vector2d::Zero(), Eigen::Vector2d(panel.width, panel.length)));
      const Eigen::Vector3d centre = panel.point(piece.center());
      for (std::size_t r = 0; r < reports.size(); ++r) {
        const report_store::Report& report = reports[r];
        if (report.panel != part.panel || report.anomaly_class != anomaly.anomaly_class) continue;
        const Eigen::Vector2d off = (report.panel_uv - part.position).cwiseAbs();
        if (off.x() > reach.x() || off.y() > reach.y()) continue;
        pairs.emplace_back((report.position - centre).norm(), a, r);
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> anomaly_matched(truth.anomalies.size()), report_matched(reports.size());
  // An anomaly over several panels may have one report on each: the first finds it, the others
  // are the same finding on their panels, neither found twice nor false.
  std::vector<std::set<field::PanelId>> panels_reported(truth.anomalies.size());
  Score s;
  for (const auto& [distance, a, r] : pairs) {
    if (report_matched[r] || panels_reported[a].count(reports[r].panel) != 0) continue;
    report_matched[r] = true;
    panels_reported[a].insert(reports[r].panel);
    if (anomaly_matched[a]) continue;
    anomaly_matched[a] = true;
    ++s.by_class[truth.anomalies[a].anomaly_class].true_positives;
    s.errors_m.push_back(distance);
  }
  for (std::size_t a = 0; a < truth.anomalies.size(); ++a) {
    if (anomaly_matched[a]) continue;
    ++s.by_class[truth.anomalies[a].anomaly_class].false_negatives;
    s.missed.push_back(a);
  }
  for (std::size_t r = 0; r < reports.size(); ++r) {
    if (report_matched[r]) continue;
    ++s.by_class[reports[r].anomaly_class].false_positives;
    Score::FalseReport wrong{.report = r, .nearest = std::nullopt, .nearest_m = 0.0};
    for (std::size_t a = 0; a < truth.anomalies.size(); ++a) {
      for (const field::AnomalyOnPanel& part : parts[a]) {
        if (part.panel != reports[r].panel) continue;
        const double d = (reports[r].panel_uv - part.position).norm();
        if (!wrong.nearest || d < wrong.nearest_m) wrong = {.report = r, .nearest = a, .nearest_m = d};
      }
    }
    s.false_reports.push_back(wrong);
  }
  for (const auto& [c, cs] : s.by_class) {
    s.overall.true_positives += cs.true_positives;
    s.overall.false_positives += cs.false_positives;
    s.overall.false_negatives += cs.false_negatives;
  }
  std::sort(s.errors_m.begin(), s.errors_m.end());
  return s;
}

std::vector<report_store::Report> reports_from_csv(std::string_view text, const std::string& source) {
  const auto records = csv_records(text, source);
  if (records.empty()) throw std::invalid_argument(source + ": empty, expected a header line of report columns");
  const std::vector<std::string>& header = records.front();
  const auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw std::invalid_argument(source + ": no column '" + name + "' in the header");
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t id = column("report_id"), mission = column("mission_id"), cls = column("class"),
                    panel = column("panel_id"), x = column("x_m"), y = column("y_m"), z = column("z_m"),
                    u = column("u_m"), v = column("v_m"), confidence = column("confidence"),
                    observations = column("observations");
  std::vector<report_store::Report> reports;
  for (std::size_t line = 1; line < records.size(); ++line) {
    const auto& r = records[line];
    const std::string at = source + " line " + std::to_string(line + 1);
    if (r.size() != header.size()) {
      throw std::invalid_argument(at + ": " + std::to_string(r.size()) + " fields, the header has " +
                                  std::to_string(header.size()));
    }
    const auto c = field::parse_anomaly_class(r[cls]);
    if (!c) throw std::invalid_argument(at + " class: unknown anomaly class '" + r[cls] + "'");
    const auto p = field::parse_panel_id(r[panel]);
    if (!p) throw std::invalid_argument(at + " panel_id: '" + r[panel] + "' is not a panel id like R03-P17");
    report_store::Report report;
    report.id = r[id];
    report.mission_id = r[mission];
    report.anomaly_class = *c;
    report.panel = *p;
    report.position = {number(r[x], at + " x_m"), number(r[y], at + " y_m"), number(r[z], at + " z_m")};
    report.panel_uv = {number(r[u], at + " u_m"), number(r[v], at + " v_m")};
    report.confidence = number(r[confidence], at + " confidence");
    report.observations = static_cast<int>(number(r[observations], at + " observations"));
    reports.push_back(std::move(report));
  }
  return reports;
}

}  // namespace sunfleet::inspection
