#include "sunfleet/field/truth.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "checks.hpp"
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

constexpr std::array<std::pair<Shape, std::string_view>, 11> kShapeNames{{
    {Shape::line, "line"},
    {Shape::branching, "branching"},
    {Shape::star, "star"},
    {Shape::shattered, "shattered"},
    {Shape::dropping, "dropping"},
    {Shape::nest, "nest"},
    {Shape::blob, "blob"},
    {Shape::streak, "streak"},
    {Shape::drift, "drift"},
    {Shape::cell, "cell"},
    {Shape::substring, "substring"},
}};

/// Hot spots the renderer can draw, °C above the panel.
constexpr double kMaxRise = 80.0;

std::string class_list() {
  std::string list;
  for (const auto& [c, name] : kClassNames) list += (list.empty() ? "" : ", ") + std::string(name);
  return list;
}

Anomaly read_anomaly(const json& j, const std::string& path, Reader& r) {
  Anomaly a;
  if (!r.object(j, path)) return a;
  r.unknown_keys(j, path, {"id", "class", "panel", "position", "size", "severity", "shape", "angle", "rise_c", "look"});
  a.id = r.member(j, path, "id", &Reader::string).value_or("");
  if (j.contains("angle")) a.angle = r.number(j.at("angle"), Reader::join(path, "angle")).value_or(0.0);
  if (j.contains("rise_c")) a.rise_c = r.number(j.at("rise_c"), Reader::join(path, "rise_c")).value_or(0.0);
  if (const auto look = j.find("look"); look != j.end()) {
    const std::string at = Reader::join(path, "look");
    if (r.object(*look, at)) {
      r.unknown_keys(*look, at, {"colour", "opacity", "line_width_m"});
      if (const auto c = look->find("colour"); c != look->end()) {
        const std::string cp = Reader::join(at, "colour");
        if (c->is_array() && c->size() == 3) {
          Eigen::Vector3d rgb;
          for (int k = 0; k < 3; ++k) rgb[k] = r.number((*c)[static_cast<std::size_t>(k)], Reader::element(cp, static_cast<std::size_t>(k))).value_or(-1.0);
          a.look.colour = rgb;
        } else {
          r.invalid(cp, bounded_json::must_be("an array of 3 numbers [r, g, b]", *c));
        }
      }
      if (look->contains("opacity")) a.look.opacity = r.number(look->at("opacity"), Reader::join(at, "opacity")).value_or(0.0);
      if (look->contains("line_width_m")) {
        a.look.line_width_m = r.number(look->at("line_width_m"), Reader::join(at, "line_width_m")).value_or(0.0);
      }
    }
  }
  a.position = r.member(j, path, "position", &Reader::pair).value_or(a.position);
  a.size = r.member(j, path, "size", &Reader::pair).value_or(a.size);
  a.severity = r.member(j, path, "severity", &Reader::number).value_or(0.0);
  const auto named = [&](const json& v, const std::string& p, auto&& parse, std::string_view what) {
    const auto name = r.string(v, p);
    if (!name) return decltype(parse(*name)){};
    auto parsed = parse(*name);
    if (!parsed) r.invalid(p, bounded_json::must_be(what, v));
    return parsed;
  };
  if (const json* c = r.required(j, path, "class")) {
    const auto parsed = named(*c, Reader::join(path, "class"), parse_anomaly_class,
                              "an anomaly class (" + class_list() + ")");
    a.anomaly_class = parsed.value_or(AnomalyClass::other);
  }
  if (const auto sh = j.find("shape"); sh != j.end()) {
    const auto parsed = named(*sh, Reader::join(path, "shape"), parse_shape, "a shape (line, branching, star, shattered, dropping, nest, blob, streak, drift, cell, substring)");
    a.shape = parsed.value_or(Shape::unspecified);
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
  Reader r("the truth file");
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

/// The shapes of class `c`, "line, branching, ...".
std::string shape_list(AnomalyClass c) {
  std::string list;
  for (const Shape s : shapes_of(c)) list += (list.empty() ? "" : ", ") + std::string(to_string(s));
  return list;
}

/// The problems of anomaly `a`, at `key` ("anomalies[3]") in the file.
void check_anomaly(std::vector<std::string>& out, const Anomaly& a, const std::string& key, const Field& field) {
  // Named by its id where it has one: the file's reader finds "anomaly a07" faster than its index.
  const std::string which = a.id.empty() ? "" : "(anomaly " + a.id + ")";
  const auto problem = [&](std::string_view member, const std::string& what) {
    out.push_back(text::about(key + "." + std::string(member), which, what));
  };
  const auto in = [&](std::string_view member, double x, const bounded_json::Range& range, std::string_view unit) {
    if (!range.contains(x)) problem(member, bounded_json::out_of(range, text::num(x), unit));
  };
  if (!a.position.allFinite()) problem("position", "must be finite, got " + text::pair(a.position));
  if (!(a.size.x() > 0.0 && a.size.y() > 0.0 && a.size.allFinite())) {
    problem("size", "must be positive and finite, got " + text::pair(a.size) + " m");
  }
  in("severity", a.severity, bounded_json::Range::between(0.0, 1.0), "");
  if (!has_panel(field, a.panel)) {
    problem("panel", "refers to panel " + to_string(a.panel) + " which does not exist (" +
                         text::why_missing(field, a.panel) + ")");
    return;
  }
  if (a.shape != Shape::unspecified) {
    const auto allowed = shapes_of(a.anomaly_class);
    if (std::find(allowed.begin(), allowed.end(), a.shape) == allowed.end()) {
      const std::string of_class = "class " + std::string(to_string(a.anomaly_class));
      problem("shape", (allowed.empty() ? "must be left out for " + of_class + ", which has no shapes"
                                        : "must be a shape of " + of_class + " (" + shape_list(a.anomaly_class) + ")") +
                           ", got \"" + std::string(to_string(a.shape)) + "\"");
    }
  }
  in("angle", a.angle, bounded_json::Range::any(), "");
  // 0 is no rise at all: an anomaly that is not a hot spot.
  if (a.rise_c != 0.0) in("rise_c", a.rise_c, {.lo = 0.0, .hi = kMaxRise, .lo_open = true}, "°C");
  if (a.look.colour && !(a.look.colour->array() >= 0.0 && a.look.colour->array() <= 255.0).all()) {
    const Eigen::Vector3d& c = *a.look.colour;
    problem("look.colour", "must be 3 numbers in [0, 255], got [" + text::num(c.x()) + ", " + text::num(c.y()) + ", " +
                               text::num(c.z()) + "]");
  }
  in("look.opacity", a.look.opacity, bounded_json::Range::between(0.0, 1.0), "");
  in("look.line_width_m", a.look.line_width_m, bounded_json::Range::between(0.0, 0.1), "m");
  const std::string name = a.id.empty() ? key : "anomaly " + a.id;
  const Panel p = panel(field, a.panel);
  const Row& row = field.rows[static_cast<std::size_t>(a.panel.row - 1)];
  const double pitch = panel_pitch(row);
  // Along the row the rectangle may reach over the neighbours, up to the row's ends.
  const Eigen::AlignedBox2d on_row(Eigen::Vector2d(-(a.panel.index - 1) * pitch - kEdgeSlack, -kEdgeSlack),
                                   Eigen::Vector2d((row.panels - a.panel.index) * pitch + p.width + kEdgeSlack,
                                                   p.length + kEdgeSlack));
  if (a.position.allFinite() && a.size.allFinite() && !on_row.contains(extent(a))) {
    out.push_back(name + " (" + text::num(a.size.x()) + " x " + text::num(a.size.y()) + " m at u " +
                  text::num(a.position.x()) + ", v " + text::num(a.position.y()) +
                  ") reaches beyond panel " + to_string(a.panel) + " (" + text::num(p.width) +
                  " x " + text::num(p.length) + " m) past the ends of its row or its low or high edge");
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

std::string_view to_string(Shape s) {
  for (const auto& [value, name] : kShapeNames) {
    if (value == s) return name;
  }
  return "";
}

std::optional<Shape> parse_shape(std::string_view name) {
  for (const auto& [value, n] : kShapeNames) {
    if (n == name) return value;
  }
  return std::nullopt;
}

std::vector<Shape> shapes_of(AnomalyClass c) {
  switch (c) {
    case AnomalyClass::soiling: return {Shape::blob, Shape::streak, Shape::drift};
    case AnomalyClass::crack: return {Shape::line, Shape::branching, Shape::star, Shape::shattered};
    case AnomalyClass::bird: return {Shape::dropping, Shape::nest};
    case AnomalyClass::hot_spot: return {Shape::cell, Shape::substring};
    case AnomalyClass::other: break;
  }
  return {};
}

std::vector<AnomalyOnPanel> panels_touched(const Field& field, const Anomaly& a) {
  std::vector<AnomalyOnPanel> out{{a.panel, a.position}};
  if (!has_panel(field, a.panel)) return out;
  const Row& row = field.rows[static_cast<std::size_t>(a.panel.row - 1)];
  const double pitch = panel_pitch(row);
  const double lo = a.position.x() - 0.5 * a.size.x(), hi = a.position.x() + 0.5 * a.size.x();
  // An extent not checked yet may be far beyond any panel, or beyond int: bounded to the row's
  // panels in double before the cast.
  if (!std::isfinite(lo) || !std::isfinite(hi)) return out;
  const double k_min = 1 - a.panel.index, k_max = row.panels - a.panel.index;
  // Panel index + k spans u in [k pitch, k pitch + width] of the anomaly's own panel.
  const int first = static_cast<int>(std::clamp(std::floor(lo / pitch), k_min, k_max + 1));
  const int last = static_cast<int>(std::clamp(std::floor(hi / pitch), k_min - 1, k_max));
  for (int k = first; k <= last; ++k) {
    if (k == 0) continue;
    const double start = k * pitch;
    if (std::min(hi, start + row.panel_width) - std::max(lo, start) <= kEdgeSlack) continue;
    out.push_back({{a.panel.row, a.panel.index + k}, {a.position.x() - start, a.position.y()}});
  }
  std::sort(out.begin() + 1, out.end(), [](const AnomalyOnPanel& x, const AnomalyOnPanel& y) { return x.panel < y.panel; });
  return out;
}

std::optional<AnomalyClass> parse_anomaly_class(std::string_view name) {
  for (const auto& [value, n] : kClassNames) {
    if (n == name) return value;
  }
  return std::nullopt;
}

namespace {

/// Anomalies one panel may hold: far more than a panel can show apart, and a bound on the
/// pairwise overlap check of each panel.
constexpr std::size_t kMaxAnomaliesPerPanel = 1000;

}  // namespace

std::vector<std::string> validate(const Truth& truth, const Field& field) {
  std::vector<std::string> out;
  if (!truth.field.empty() && truth.field != field.name) {
    out.push_back(text::about("field", "", "must be the field's name \"" + field.name + "\", got \"" + truth.field + "\""));
  }
  std::map<std::string, std::size_t> first_of_id;
  std::map<PanelId, std::vector<std::pair<std::size_t, Eigen::Vector2d>>> on_panel;
  for (std::size_t i = 0; i < truth.anomalies.size(); ++i) {
    const Anomaly& a = truth.anomalies[i];
    const std::string index = "anomalies[" + std::to_string(i) + "]";
    if (a.id.empty()) {
      out.push_back(text::about(index + ".id", "", "must not be empty"));
    } else if (const auto [it, fresh] = first_of_id.emplace(a.id, i); !fresh) {
      out.push_back(text::about(index + ".id", "", "must differ from the id of anomalies[" + std::to_string(it->second) +
                                                       "], got \"" + a.id + "\""));
    }
    check_anomaly(out, a, index, field);
    if (has_panel(field, a.panel)) {
      for (const AnomalyOnPanel& part : panels_touched(field, a)) on_panel[part.panel].emplace_back(i, part.position);
    }
  }
  std::size_t overlaps = 0;
  for (const auto& [id, members] : on_panel) {
    if (members.size() > kMaxAnomaliesPerPanel) {
      out.push_back("panel " + to_string(id) + " holds " + std::to_string(members.size()) +
                    " anomalies, more than the limit of " + std::to_string(kMaxAnomaliesPerPanel));
      continue;
    }
    for (std::size_t k = 0; k < members.size() && overlaps <= checks::kMaxListed; ++k) {
      for (std::size_t l = k + 1; l < members.size() && overlaps <= checks::kMaxListed; ++l) {
        const Anomaly& a = truth.anomalies[members[k].first];
        const Anomaly& b = truth.anomalies[members[l].first];
        // Different kinds may lie on each other: a hot spot under its crack.
        if (a.anomaly_class != b.anomaly_class) continue;
        const Eigen::AlignedBox2d common = Eigen::AlignedBox2d(members[k].second - 0.5 * a.size, members[k].second + 0.5 * a.size)
                                               .intersection(Eigen::AlignedBox2d(members[l].second - 0.5 * b.size,
                                                                                 members[l].second + 0.5 * b.size));
        // Rectangles that only touch share no area and stay two findings.
        if (common.isEmpty() || common.volume() <= 0.0) continue;
        if (++overlaps > checks::kMaxListed) {
          out.push_back(checks::more_not_listed("anomalies"));
        } else {
          out.push_back("anomalies " + a.id + " and " + b.id + " overlap on panel " + to_string(id));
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
    json& j = anomalies.back();
    if (a.shape != Shape::unspecified) j["shape"] = std::string(to_string(a.shape));
    if (a.angle != 0.0) j["angle"] = a.angle;
    if (a.rise_c != 0.0) j["rise_c"] = a.rise_c;
    json look = json::object();
    if (a.look.colour) look["colour"] = {a.look.colour->x(), a.look.colour->y(), a.look.colour->z()};
    if (a.look.opacity != 0.0) look["opacity"] = a.look.opacity;
    if (a.look.line_width_m != 0.0) look["line_width_m"] = a.look.line_width_m;
    if (!look.empty()) j["look"] = look;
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
