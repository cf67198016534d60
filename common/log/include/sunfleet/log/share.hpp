#pragma once
// Where the project's shipped data files (default parameters, gains, fields, QoS
// profiles) are found at run time.

#include <filesystem>
#include <string_view>

namespace sunfleet::log {

/// The folder of shipped data: $SUNFLEET_SHARE_DIR when set, else ../share/sunfleet
/// next to the running program (build/bin → build/share/sunfleet).
std::filesystem::path share_dir();

/// share_dir() / name; throws std::runtime_error naming the path when it does not exist.
std::filesystem::path share_file(std::string_view name);

}  // namespace sunfleet::log
