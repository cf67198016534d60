#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace sunfleet::replay_app {

/// `sunfleet-replay reprocess FILE --out DIR [--truth T] [--field F]`: the recorded camera frames
/// through today's inspection, into DIR/station.db with its exports and DIR/diff.csv against the
/// reports recorded live.
struct ReprocessCommand {
  CLI::App* command = nullptr;
  std::string file;
  std::string out;
  std::string truth;
  std::string field;
  std::string mission;
  std::optional<double> required_gsd_m;  ///< default: the recorded mission's, else 0.03 m/px
  bool json = false;
  int run() const;
};

void add_reprocess_command(CLI::App& cli, ReprocessCommand& c);

}  // namespace sunfleet::replay_app
