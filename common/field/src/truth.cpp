#include "sunfleet/field/truth.hpp"

#include <array>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "reader.hpp"
#include "text.hpp"

namespace sunfleet::field {

namespace {

using nlohmann::json;

/// Slack (m) on an anomaly's extent against its panel's edges: millimetre positions written as
/// decimals do not add up exactly.
constexpr double kEdgeSlack = 1e-9;

constexpr std::array<std::pair<AnomalyClass, std::string_view>, 5> kClassNames{{
    {AnomalyClass::soiling, "SOILING"},
    {AnomalyClass::crack, "CRACK"},
    {AnomalyClass::bird, "BIRD"},
    {AnomalyClass::hot_spot, "HOT_SPOT"},
    {AnomalyClass::other, "OTHER"},
}};

std::string class_list() {
  std::string list;
  for (const auto& [c, name] : kClassNames) list += (list.empty() ? "" : ", ") + std::string(name);
  return list;
}

Anomaly read_anomaly(const json& j, const std::string& path, Reader& r) {
  Anomaly a;
  if (!r.object(j, path)) return a;
  r.unknown_keys(j, path, {"id", "class", "panel", "position", "size", "severity"});
  a.id = r.member(j, path, "id", &Reader::string).value_or("");
  a.position = r.member(j, path, "position", &Reader::pair).value_or(a.position);
  a.size = r.member(j, path, "size", &Reader::pair).value_or(a.size);
  a.severity = r.member(j, path, "severity", &Reader::number).value_or(0.0);
  const auto named = [&](const json& v, const std::string& p, auto&& parse, std::string_view what) {
    const auto name = r.string(v, p);
    if (!name) return decltype(parse(*name)){};
    auto parsed = parse(*name);
    if (!parsed) r.invalid(p + " \"" + *name + "\" is not " + std::string(what));
    return parsed;
  };
  if (const json* c = r.required(j, path, "class")) {
    const auto parsed = named(*c, Reader::join(path, "class"), parse_anomaly_class,
                              "an anomaly class (" + class_list() + ")");
    a.anomaly_class = parsed.value_or(AnomalyClass::other);
  }
  if (const json* p = r.required(j, path, "panel")) {
    const auto parsed =
        named(*p, Reader::join(path, "panel"), parse_panel_id, "a panel id like R03-P17");
    a.panel = parsed.value_or(PanelId{});
  }
  return a;
}

Truth read_truth(const json& j, Reader& r) {
  Truth t;
  if (!r.object(j, "")) return t;
  r.unknown_keys(j, "", {"field", "anomalies"});
  if (j.contains("field")) t.field = r.string(j.at("field"), "field").value_or("");
  if (const json* list = r.required(j, "", "anomalies");
      list != nullptr && r.array(*list, "anomalies", "anomaly objects")) {
    for (std::size_t i = 0; i < list->size(); ++i) {
      t.anomalies.push_back(read_anomaly((*list)[i], Reader::element("anomalies", i), r));
    }
  }
  return t;
}

std::vector<std::string> problems_of(const json& j, const Field& field, Truth& truth) {
  Reader r;
  truth = read_truth(j, r);
  std::vector<std::string> problems = r.problems();
  if (!r.incomplete()) {
    const auto more = validate(truth, field);
    problems.insert(problems.end(), more.begin(), more.end());
  }
  return problems;
}

/// The anomaly's rectangle in panel coordinates, m.
Eigen::AlignedBox2d extent(const Anomaly& a) {
  return {a.position - 0.5 * a.size, a.position + 0.5 * a.size};
}

void check_anomaly(std::vector<std::string>& out, const Anomaly& a, const std::string& name,
                   const Field& field) {
  if (!a.position.allFinite()) out.push_back(name + " has a non-finite position");
  if (!(a.size.x() > 0.0 && a.size.y() > 0.0 && a.size.allFinite())) {
    out.push_back(name + " size must be positive and finite, got [" + text::num(a.size.x()) + ", " +
                  text::num(a.size.y()) + "] m");
  }
  if (!(a.severity >= 0.0 && a.severity <= 1.0)) {
    out.push_back(name + " severity must be in [0, 1], got " + text::num(a.severity));
  }
  if (!has_panel(field, a.panel)) {
    out.push_back(name + " refers to panel " + to_string(a.panel) + " which does not exist (" +
                  text::why_missing(field, a.panel) + ")");
    return;
  }
  const Panel p = panel(field, a.panel);
  const Eigen::AlignedBox2d on_panel(Eigen::Vector2d::Constant(-kEdgeSlack),
                                     Eigen::Vector2d(p.width, p.length).array() + kEdgeSlack);
  if (a.position.allFinite() && a.size.allFinite() && !on_panel.contains(extent(a))) {
    out.push_back(name + " (" + text::num(a.size.x()) + " x " + text::num(a.size.y()) + " m at u " +
                  text::num(a.position.x()) + ", v " + text::num(a.position.y()) +
                  ") reaches beyond panel " + to_string(a.panel) + " (" + text::num(p.width) +
                  " x " + text::num(p.length) + " m)");
  }
}

}  // namespace

std::string_view to_string(AnomalyClass c) {
  for (const auto& [value, name] : kClassNames) {
    if (value == c) return name;
  }
  throw std::invalid_argument("anomaly class " + std::to_string(static_cast<int>(c)) +
                              " has no name");
}

std::optional<AnomalyClass> parse_anomaly_class(std::string_view name) {
  for (const auto& [value, n] : kClassNames) {
    if (n == name) return value;
  }
  return std::nullopt;
}

std::vector<std::string> validate(const Truth& truth, const Field& field) {
  std::vector<std::string> out;
  if (!truth.field.empty() && truth.field != field.name) {
    out.push_back("the truth is for field \"" + truth.field + "\", not for field \"" + field.name +
                  "\"");
  }
  std::map<std::string, std::size_t> first_of_id;
  std::map<PanelId, std::vector<std::size_t>> on_panel;
  for (std::size_t i = 0; i < truth.anomalies.size(); ++i) {
    const Anomaly& a = truth.anomalies[i];
    const std::string index = "anomalies[" + std::to_string(i) + "]";
    if (a.id.empty()) {
      out.push_back(index + " has an empty id");
    } else if (const auto [it, fresh] = first_of_id.emplace(a.id, i); !fresh) {
      out.push_back("anomaly id \"" + a.id + "\" is used twice (anomalies[" +
                    std::to_string(it->second) + "] and " + index + ")");
    }
    check_anomaly(out, a, a.id.empty() ? index : "anomaly " + a.id, field);
    if (has_panel(field, a.panel)) on_panel[a.panel].push_back(i);
  }
  for (const auto& [id, members] : on_panel) {
    for (std::size_t k = 0; k < members.size(); ++k) {
      for (std::size_t l = k + 1; l < members.size(); ++l) {
        const Anomaly& a = truth.anomalies[members[k]];
        const Anomaly& b = truth.anomalies[members[l]];
        const Eigen::AlignedBox2d common = extent(a).intersection(extent(b));
        // Rectangles that only touch share no area and stay two findings.
        if (!common.isEmpty() && common.volume() > 0.0) {
          out.push_back("anomalies " + a.id + " and " + b.id + " overlap on panel " +
                        to_string(id));
        }
      }
    }
  }
  return out;
}

Truth truth_from_json(const json& j, const std::string& source, const Field& field) {
  Truth truth;
  if (const auto problems = problems_of(j, field, truth); !problems.empty()) {
    throw std::invalid_argument(joined(source, problems));
  }
  return truth;
}

json to_json(const Truth& truth) {
  json anomalies = json::array();
  for (const Anomaly& a : truth.anomalies) {
    anomalies.push_back({{"id", a.id},
                         {"class", std::string(to_string(a.anomaly_class))},
                         {"panel", to_string(a.panel)},
                         {"position", {a.position.x(), a.position.y()}},
                         {"size", {a.size.x(), a.size.y()}},
                         {"severity", a.severity}});
  }
  return {{"field", truth.field}, {"anomalies", anomalies}};
}

std::vector<std::string> check_truth_file(const std::filesystem::path& file, const Field& field) {
  return check_file(file, [&](const json& j) {
    Truth truth;
    return problems_of(j, field, truth);
  });
}

Truth load_truth(const std::filesystem::path& file, const Field& field) {
  return truth_from_json(read_json_file(file), file.string(), field);
}

void save_truth(const std::filesystem::path& file, const Truth& truth) {
  write_json_file(file, to_json(truth));
}

}  // namespace sunfleet::field
