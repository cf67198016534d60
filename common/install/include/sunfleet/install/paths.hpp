#pragma once
// The running program's installation: its own path, the programs beside it and the shipped data
// files (default parameters, gains, fields, camera, QoS profiles).

#include <filesystem>
#include <string_view>

namespace sunfleet::install {

/// The running program's file. Throws std::runtime_error when the system does not say.
std::filesystem::path running_program();

/// The folder of shipped data: $SUNFLEET_SHARE_DIR when set, else ../share/sunfleet
/// next to the running program (build/bin → build/share/sunfleet).
std::filesystem::path share_dir();

/// share_dir() / name; throws std::runtime_error naming the path when it does not exist.
std::filesystem::path share_file(std::string_view name);

}  // namespace sunfleet::install
