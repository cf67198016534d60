#pragma once

#include <filesystem>
#include <stdexcept>

#include <sunfleet/recording/reader.hpp>

namespace sunfleet::replay_app {

/// The recording `file` opened for reading; a file that cannot be opened is a bad file (exit
/// code 2), so what Reader throws becomes std::invalid_argument.
inline recording::Reader open_recording(const std::filesystem::path& file) {
  try {
    return recording::Reader(file);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(e.what());
  }
}

}  // namespace sunfleet::replay_app
