#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace sunfleet::replay_app {

/// `sunfleet-replay export FILE --mcap OUT.mcap`.
struct ExportCommand {
  CLI::App* command = nullptr;
  std::string file;
  std::string mcap;
  int run() const;
};

void add_export_command(CLI::App& cli, ExportCommand& c);

}  // namespace sunfleet::replay_app
