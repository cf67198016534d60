#include <sunfleet/replay/decode.hpp>

#include <sunfleet/log/log.hpp>

namespace sunfleet::replay::detail {

void log_undecodable(const std::string& message) { log::get("replay")->warn("{}", message); }

}  // namespace sunfleet::replay::detail
