#include <sunfleet/replay/decode.hpp>

#include <fmt/format.h>

#include <sunfleet/log/log.hpp>

namespace sunfleet::replay::detail {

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

}  // namespace sunfleet::replay::detail
