#pragma once
// Samples of a recording as the generated message types, for programs that read a recording
// directly (the GUI's replay, reprocess):
//
//   recording::Reader file("mission.sfrec");
//   auto cursor = file.cursor({.topics = {"sunfleet/telemetry"}});
//   while (auto s = cursor.next()) {
//     if (auto t = replay::decode<msg::Telemetry>(file, *s)) use(*t);
//   }

#include <optional>
#include <stdexcept>
#include <string>

#include <sunfleet/dds/cdr.hpp>
#include <sunfleet/recording/reader.hpp>

namespace sunfleet::replay {

namespace detail {
/// "<file>: sample <id> of topic <name>", for messages about the sample.
std::string where(const recording::Reader& file, const recording::Sample& sample);
/// Throws std::invalid_argument unless the sample's topic carries `type`.
void require_type(const recording::Reader& file, const recording::Sample& sample, const std::string& type);
/// Logs a sample that does not decode on the "replay" logger.
void log_undecodable(const std::string& message);
}  // namespace detail

/// The sample's payload as a T. Throws std::invalid_argument naming the file, the sample id and
/// the topic when the sample's topic does not carry T or its payload does not deserialize.
template <dds_io::Message T>
T decode_or_throw(const recording::Reader& file, const recording::Sample& sample) {
  detail::require_type(file, sample, dds_io::type_name<T>());
  try {
    return dds_io::from_cdr<T>(sample.payload);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(detail::where(file, sample) + ": " + e.what());
  }
}

/// As decode_or_throw, but logs the problem on the "replay" logger and returns nothing.
template <dds_io::Message T>
std::optional<T> decode(const recording::Reader& file, const recording::Sample& sample) {
  try {
    return decode_or_throw<T>(file, sample);
  } catch (const std::invalid_argument& e) {
    detail::log_undecodable(e.what());
    return std::nullopt;
  }
}

}  // namespace sunfleet::replay
