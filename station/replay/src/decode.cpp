#include <sunfleet/replay/decode.hpp>

#include <algorithm>
#include <string_view>

#include <fmt/format.h>

#include <sunfleet/log/log.hpp>

namespace sunfleet::replay {

namespace detail {

std::string where(const recording::Reader& file, const recording::Sample& sample) {
  const recording::Topic* topic = file.topic(sample.topic);
  return topic ? fmt::format("{}: sample {} of topic {}", file.path().string(), sample.id, topic->name)
               : fmt::format("{}: sample {} of topic #{}", file.path().string(), sample.id, sample.topic);
}

void require_type(const recording::Reader& file, const recording::Sample& sample, const std::string& type) {
  const recording::Topic* topic = file.topic(sample.topic);
  if (topic == nullptr || topic->type != type) {
    throw std::invalid_argument(
        fmt::format("{} is {}, not {}", where(file, sample), topic ? topic->type : "of an unknown topic", type));
  }
}

void log_undecodable(const std::string& message) { log::get("replay")->warn("{}", message); }

}  // namespace detail

bool reports_lack_delta_t(const recording::Reader& file) {
  const std::string_view idl = file.metadata().idl;
  const std::size_t start = idl.find("struct AnomalyReport");
  if (start == std::string_view::npos) return false;
  const std::size_t end = idl.find("};", start);
  const std::string_view body = idl.substr(start, end == std::string_view::npos ? idl.npos : end - start);
  return body.find("delta_t_c;") == std::string_view::npos;
}

std::vector<std::uint8_t> with_unmeasured_delta_t(std::span<const std::uint8_t> old_payload) {
  std::vector<std::uint8_t> out(old_payload.size() + sizeof(double), 0);
  std::copy(old_payload.begin(), old_payload.end(), out.begin());
  return out;
}

std::vector<ReportsLackingDeltaT> report_topics_lacking_delta_t(const recording::Reader& file) {
  std::vector<ReportsLackingDeltaT> out;
  if (!reports_lack_delta_t(file)) return out;
  for (const recording::Topic& t : file.topics()) {
    if (t.type != dds_io::type_name<msg::AnomalyReport>()) continue;
    out.push_back({&t, fmt::format("{}: topic '{}' was recorded before reports carried a hot spot's delta_t_c; its "
                                   "reports are read without it (ΔT not measured)",
                                   file.path().string(), t.name)});
  }
  return out;
}

}  // namespace sunfleet::replay
