#include "sunfleet/vehicle/camera_config.hpp"

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <nlohmann/json.hpp>
#include <sunfleet/bounded_json/parse.hpp>
#include <stdexcept>
#include <string>

namespace sunfleet::vehicle {

namespace {

using nlohmann::json;

constexpr double kDeg = M_PI / 180.0;

/// Reads the keys of one JSON object, each error naming the file and the key's full path.
class Keys {
 public:
  Keys(const json& j, std::string source, std::string prefix, std::initializer_list<const char*> known)
      : j_(j), source_(std::move(source)), prefix_(std::move(prefix)) {
    if (!j.is_object()) fail(prefix_.empty() ? "" : prefix_.substr(0, prefix_.size() - 1), "must be an object");
    for (const auto& [key, value] : j.items()) {
      bool found = false;
      std::string list;
      for (const char* k : known) {
        found = found || key == k;
        list += (list.empty() ? "" : ", ") + std::string(k);
      }
      if (!found) fail(key, "is not a known key (" + list + ")");
    }
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    if (key.empty()) throw std::invalid_argument(source_ + ": the camera file " + what);
    throw std::invalid_argument(source_ + ": key \"" + prefix_ + key + "\" " + what);
  }

  const json* find(const char* key) const {
    const auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }

  /// A number in [lo, hi]; `fallback` when the key is absent.
  double number(const char* key, double fallback, double lo, double hi) const {
    const json* v = find(key);
    if (!v) return fallback;
    if (!v->is_number()) fail(key, "must be a number, got " + v->dump());
    const double x = v->get<double>();
    if (!(std::isfinite(x) && x >= lo && x <= hi)) {
      fail(key, "must be in [" + str(lo) + ", " + str(hi) + "], got " + v->dump());
    }
    return x;
  }
  int integer(const char* key, int fallback, int lo, int hi) const {
    const json* v = find(key);
    if (!v) return fallback;
    if (!v->is_number_integer()) fail(key, "must be a whole number, got " + v->dump());
    const auto x = v->get<long long>();
    if (x < lo || x > hi) fail(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + v->dump());
    return static_cast<int>(x);
  }
  bool boolean(const char* key, bool fallback) const {
    const json* v = find(key);
    if (!v) return fallback;
    if (!v->is_boolean()) fail(key, "must be true or false, got " + v->dump());
    return v->get<bool>();
  }
  std::string choice(const char* key, const std::string& fallback, std::initializer_list<const char*> options) const {
    const json* v = find(key);
    if (!v) return fallback;
    std::string list;
    for (const char* o : options) {
      if (v->is_string() && v->get<std::string>() == o) return o;
      list += (list.empty() ? "\"" : ", \"") + std::string(o) + "\"";
    }
    fail(key, "must be one of " + list + ", got " + v->dump());
  }
  Keys object(const char* key, std::initializer_list<const char*> known) const {
    static const json empty = json::object();
    const json* v = find(key);
    return Keys(v ? *v : empty, source_, prefix_ + key + ".", known);
  }

 private:
  static std::string str(double v) {
    std::ostringstream out;
    out << v;
    return out.str();
  }

  const json& j_;
  std::string source_;
  std::string prefix_;
};

}  // namespace

CameraConfig camera_config_from_json(const json& j, const std::string& source) {
  const Keys top(j, source, "",
                 {"resolution", "horizontal_fov_deg", "mount", "max_frame_rate_hz", "exposure_time_s",
                  "exposure_variation", "noise_sigma", "jpeg_quality", "seed", "thermal", "navigation_error"});
  CameraConfig c;
  renderer::Settings& r = c.render;
  int width = r.intrinsics.width, height = r.intrinsics.height;
  if (const json* res = top.find("resolution")) {
    if (!res->is_array() || res->size() != 2 || !(*res)[0].is_number_integer() || !(*res)[1].is_number_integer() ||
        (*res)[0].get<long long>() < 16 || (*res)[1].get<long long>() < 16 || (*res)[0].get<long long>() > 8192 ||
        (*res)[1].get<long long>() > 8192) {
      top.fail("resolution", "must be [width, height] in whole pixels from 16 to 8192, got " + res->dump());
    }
    width = (*res)[0].get<int>();
    height = (*res)[1].get<int>();
  }
  const double default_fov = 2.0 * std::atan(0.5 * r.intrinsics.width / r.intrinsics.fx) / kDeg;
  r.intrinsics = camera::from_fov(width, height, top.number("horizontal_fov_deg", default_fov, 5.0, 150.0) * kDeg);
  c.mount = top.choice("mount", "fixed", {"fixed", "gimbal"}) == "gimbal" ? camera::MountKind::gimbal
                                                                         : camera::MountKind::fixed;
  c.max_frame_rate_hz = top.number("max_frame_rate_hz", c.max_frame_rate_hz, 0.01, 120.0);
  r.exposure_s = top.number("exposure_time_s", r.exposure_s, 0.0, 0.1);
  r.exposure_variation = top.number("exposure_variation", r.exposure_variation, 0.0, 0.5);
  r.noise_sigma = top.number("noise_sigma", r.noise_sigma, 0.0, 50.0);
  c.jpeg_quality = top.integer("jpeg_quality", c.jpeg_quality, 1, 100);
  r.seed = static_cast<std::uint64_t>(top.integer("seed", static_cast<int>(r.seed), 0, 2147483647));

  const Keys thermal = top.object("thermal", {"enabled", "encoding", "min_c", "max_c", "noise_c"});
  r.thermal = thermal.boolean("enabled", r.thermal);
  c.thermal_encoding = thermal.choice("encoding", c.thermal_encoding, {"mono8", "jpeg"});
  r.thermal_min_c = thermal.number("min_c", r.thermal_min_c, -100.0, 500.0);
  r.thermal_max_c = thermal.number("max_c", r.thermal_max_c, -100.0, 500.0);
  if (!(r.thermal_min_c < r.thermal_max_c)) thermal.fail("min_c", "must be below thermal.max_c");
  r.thermal_noise_c = thermal.number("noise_c", r.thermal_noise_c, 0.0, 10.0);

  const Keys nav = top.object("navigation_error", {"position_noise_m", "position_drift_m", "drift_time_s",
                                                   "vertical_factor", "attitude_noise_deg"});
  NavigationErrorConfig& n = c.navigation;
  n.position_noise_m = nav.number("position_noise_m", n.position_noise_m, 0.0, 10.0);
  n.position_drift_m = nav.number("position_drift_m", n.position_drift_m, 0.0, 10.0);
  n.drift_time_s = nav.number("drift_time_s", n.drift_time_s, 0.01, 1e6);
  n.vertical_factor = nav.number("vertical_factor", n.vertical_factor, 0.0, 100.0);
  n.attitude_noise_rad = nav.number("attitude_noise_deg", n.attitude_noise_rad / kDeg, 0.0, 10.0) * kDeg;
  return c;
}

CameraConfig load_camera_config(const std::filesystem::path& file) {
  return camera_config_from_json(bounded_json::read_file(file), file.string());
}

}  // namespace sunfleet::vehicle
