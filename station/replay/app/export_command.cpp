#include "export_command.hpp"

#include <iostream>

#include <fmt/format.h>

#include <sunfleet/replay/mcap_export.hpp>

#include "cli.hpp"
#include "open_recording.hpp"

namespace sunfleet::replay_app {

void add_export_command(CLI::App& cli, ExportCommand& c) {
  c.command = cli.add_subcommand("export", "write the recording in another format: MCAP (Foxglove, rosbag2)");
  c.command->add_option("file", c.file, "recording")->required();
  c.command->add_option("--mcap", c.mcap, "MCAP file to write (replaced)")->required();
}

int ExportCommand::run() const {
  const recording::Reader reader = open_recording(file);
  const replay::McapExportStats stats = replay::export_mcap(reader, mcap);
  std::cout << fmt::format("wrote {} messages to {} ({} samples without data left out)\n", stats.messages, mcap,
                           stats.skipped);
  for (const auto& p : stats.problems) std::cerr << "sunfleet-replay export: " << p << '\n';
  return stats.problems.empty() ? station_app::exit_code::ok : station_app::exit_code::usage;
}

}  // namespace sunfleet::replay_app
