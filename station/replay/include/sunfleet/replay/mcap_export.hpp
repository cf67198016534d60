#pragma once
// A recording as MCAP: one channel per topic, the recorded IDL as each type's schema (encoding
// omgidl), the CDR payloads unchanged as messages (log time: receive time, publish time: the
// writer's source time), and the recording's metadata as MCAP metadata records.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <sunfleet/recording/reader.hpp>

namespace sunfleet::replay {

struct McapExportStats {
  std::uint64_t messages = 0;
  std::uint64_t skipped = 0;  ///< samples without data (instance news) and of unknown types
  std::vector<std::string> problems;
};

/// Writes `out` (replacing it). Throws std::runtime_error naming it when it cannot be written.
McapExportStats export_mcap(const recording::Reader& recording, const std::filesystem::path& out);

}  // namespace sunfleet::replay
