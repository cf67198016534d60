#pragma once

#include <memory>
#include <string>

#include <spdlog/logger.h>

namespace sunfleet::log {

/// The logger of one component ("flight", "tune", "vehicle", "station", ...), created on first
/// use; the same name always yields the same logger. Thread-safe.
///
/// All loggers share one stderr sink with the pattern "[%H:%M:%S.%e] [%n] [%l] %v". The initial
/// level comes from the environment variable SUNFLEET_LOG_LEVEL (trace, debug, info, warn, error,
/// critical, off; default info), read once; a bad value is reported once and ignored.
/// Throws std::invalid_argument for an empty component name.
std::shared_ptr<spdlog::logger> get(const std::string& component);

/// Sets the level of all current loggers and of those created later. Thread-safe.
void set_level(spdlog::level::level_enum level);

}  // namespace sunfleet::log
