#pragma once
// Samples of a recording as the generated message types, for programs that read a recording
// directly (the GUI's replay, reprocess):
//
//   recording::Reader file("mission.sfrec");
//   auto cursor = file.cursor({.topics = {"sunfleet/telemetry"}});
//   while (auto s = cursor.next()) {
//     if (auto t = replay::decode<msg::Telemetry>(file, *s)) use(*t);
//   }

#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <sunfleet/dds/cdr.hpp>
#include <sunfleet/msg/sunfleet.h>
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

/// Whether `file` was recorded before AnomalyReport gained its last member, delta_t_c: the IDL
/// the recording embeds (its schema) has an AnomalyReport without it. Such files hold report
/// samples 8 bytes shorter than this build's. A file without an embedded IDL is taken to be of
/// this build's layout.
bool reports_lack_delta_t(const recording::Reader& file);

/// An AnomalyReport payload of the layout before delta_t_c in this build's layout, with
/// delta_t_c = 0, which the topic defines as "not measured": the member was appended last and
/// is a double following a double, so it starts 8-aligned and the old payload plus its 8 zero
/// bytes (0.0 in either byte order) is exactly this build's serialization.
std::vector<std::uint8_t> with_unmeasured_delta_t(std::span<const std::uint8_t> old_payload);

/// A topic of reports without delta_t_c, and the one warning that names it and the file.
struct ReportsLackingDeltaT {
  const recording::Topic* topic;
  std::string warning;
};
/// The AnomalyReport topics of `file` when it was recorded before delta_t_c
/// (reports_lack_delta_t), each with its warning; none otherwise.
std::vector<ReportsLackingDeltaT> report_topics_lacking_delta_t(const recording::Reader& file);

/// The sample's payload as a T. Throws std::invalid_argument naming the file, the sample id and
/// the topic when the sample's topic does not carry T or its payload does not deserialize.
/// AnomalyReport samples of a file recorded before delta_t_c (reports_lack_delta_t) decode with
/// delta_t_c = 0, not measured.
template <dds_io::Message T>
T decode_or_throw(const recording::Reader& file, const recording::Sample& sample) {
  detail::require_type(file, sample, dds_io::type_name<T>());
  try {
    if constexpr (std::is_same_v<T, msg::AnomalyReport>) {
      if (reports_lack_delta_t(file)) return dds_io::from_cdr<T>(with_unmeasured_delta_t(sample.payload));
    }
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
