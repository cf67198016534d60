#include "sunfleet/install/paths.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <system_error>

namespace sunfleet::install {

std::filesystem::path running_program() {
  std::error_code ec;
  auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot locate the running program (/proc/self/exe): " + ec.message());
  return exe;
}

std::filesystem::path share_dir() {
  if (const char* env = std::getenv("SUNFLEET_SHARE_DIR"); env && *env) return env;
  return running_program().parent_path().parent_path() / "share" / "sunfleet";
}

std::filesystem::path share_file(std::string_view name) {
  auto p = share_dir() / name;
  if (!std::filesystem::exists(p))
    throw std::runtime_error(p.string() + ": shipped data file not found (set SUNFLEET_SHARE_DIR to the folder that holds it)");
  return p;
}

}  // namespace sunfleet::install
