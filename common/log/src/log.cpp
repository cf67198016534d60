#include "sunfleet/log/log.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdlib>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <unordered_map>

#include <spdlog/sinks/stdout_sinks.h>

namespace sunfleet::log {
namespace {

constexpr char kLevelVariable[] = "SUNFLEET_LOG_LEVEL";

struct NamedLevel {
  std::string_view name;
  spdlog::level::level_enum level;
};

constexpr std::array<NamedLevel, 9> kLevels{{{"trace", spdlog::level::trace},
                                             {"debug", spdlog::level::debug},
                                             {"info", spdlog::level::info},
                                             {"warn", spdlog::level::warn},
                                             {"warning", spdlog::level::warn},
                                             {"error", spdlog::level::err},
                                             {"err", spdlog::level::err},
                                             {"critical", spdlog::level::critical},
                                             {"off", spdlog::level::off}}};

std::optional<spdlog::level::level_enum> parse_level(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const auto it = std::find_if(kLevels.begin(), kLevels.end(),
                               [&](const NamedLevel& l) { return l.name == text; });
  if (it == kLevels.end()) return std::nullopt;
  return it->level;
}

/// The process-wide set of component loggers. It is a function-local static because every
/// component must share one sink and one level without passing a context object around; spdlog's
/// own registry is not used so that names registered by third-party code cannot collide.
class Registry {
 public:
  static Registry& instance() {
    static Registry registry;
    return registry;
  }

  std::shared_ptr<spdlog::logger> get(const std::string& component) {
    if (component.empty()) throw std::invalid_argument("sunfleet::log::get: empty component name");
    const std::lock_guard lock(mutex_);
    auto& logger = loggers_[component];
    if (!logger) {
      logger = std::make_shared<spdlog::logger>(component, sink_);
      logger->set_level(level_);
    }
    return logger;
  }

  void set_level(spdlog::level::level_enum level) {
    const std::lock_guard lock(mutex_);
    level_ = level;
    for (auto& [name, logger] : loggers_) logger->set_level(level);
  }

 private:
  Registry() : sink_(std::make_shared<spdlog::sinks::stderr_sink_mt>()) {
    sink_->set_pattern("[%H:%M:%S.%e] [%n] [%l] %v");
    const char* requested = std::getenv(kLevelVariable);
    if (requested == nullptr) return;
    if (const auto level = parse_level(requested)) {
      level_ = *level;
      return;
    }
    // Constructed exactly once, so the warning is too.
    spdlog::logger("log", sink_)
        .warn("{}='{}' is not one of trace, debug, info, warn, error, critical, off; using info",
              kLevelVariable, requested);
  }

  std::mutex mutex_;
  std::shared_ptr<spdlog::sinks::sink> sink_;
  spdlog::level::level_enum level_ = spdlog::level::info;
  std::unordered_map<std::string, std::shared_ptr<spdlog::logger>> loggers_;
};

}  // namespace

std::shared_ptr<spdlog::logger> get(const std::string& component) {
  return Registry::instance().get(component);
}

void set_level(spdlog::level::level_enum level) { Registry::instance().set_level(level); }

}  // namespace sunfleet::log
