#pragma once
// `sunfleet-station inspect` (camera frames on a domain into the station database) and
// `sunfleet-station score` (a mission's reports against the ground truth).

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include <sunfleet/cli/cli.hpp>
#include <sunfleet/dds/participant.hpp>

#include "sunfleet/inspection/coverage.hpp"
#include "sunfleet/inspection/merge.hpp"

namespace sunfleet::station_app {

struct InspectCommands {
  CLI::App* inspect = nullptr;
  CLI::App* score = nullptr;
  /// Runs whichever of the two was parsed; `inspect` listens on `domain` and prints JSON lines when
  /// `json`, with the participant `profile` (empty: the default) and DDS-Security when
  /// `security` is set. Exit codes: 0 done, 2 bad arguments or files.
  int run(int domain, bool json, const std::string& profile,
          const std::optional<dds_io::Security>& security) const;

  // inspect
  std::string field_file, store_file, mission;
  std::optional<double> duration_s;
  double required_gsd_m = inspection::CoverageConfig{}.required_gsd_m;
  int min_observations = inspection::MergeConfig{}.min_observations;
  // score
  std::string truth_file, reports_file, score_field_file, score_mission;
  double tolerance_m = 0.10;
  bool score_json = false;
};

/// Adds both subcommands to `cli`, their options bound to `c`; `add_common` adds the domain and
/// --json options every subcommand of the station has.
template <class AddCommon>
void add_inspect_commands(CLI::App& cli, InspectCommands& c, AddCommon add_common) {
  c.inspect = cli.add_subcommand(
      "inspect", "turn the camera frames of the fleet into anomaly reports in the station database, until "
                 "--duration or SIGINT/SIGTERM");
  add_common(c.inspect);
  c.inspect->add_option("--field", c.field_file, "field JSON file the frames are taken over")
      ->required()
      ->check(CLI::ExistingFile);
  c.inspect->add_option("--store", c.store_file, "station database (SQLite), created when missing")->required();
  c.inspect->add_option("--mission", c.mission, "mission id the reports belong to (recorded when new)")->required();
  c.inspect->add_option("--duration", c.duration_s, "seconds to listen (default: until interrupted)")
      ->check(sunfleet::cli::positive());
  c.inspect
      ->add_option("--required-gsd", c.required_gsd_m,
                   "coarsest ground resolution at which a panel counts as seen, m/px")
      ->capture_default_str()
      ->check(sunfleet::cli::positive());
  c.inspect
      ->add_option("--min-observations", c.min_observations, "frames that must see an anomaly before it is reported")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));

  c.score = cli.add_subcommand(
      "score", "precision, recall and F1 per class and the localisation error of a mission's reports against "
               "the ground truth");
  c.score->add_flag("--json", c.score_json, "one JSON object instead of a table");
  c.score->add_option("--truth", c.truth_file, "ground-truth JSON file")->required()->check(CLI::ExistingFile);
  c.score
      ->add_option("--reports", c.reports_file,
                   "station database (SQLite), or a CSV export of reports (sunfleet report columns)")
      ->required()
      ->check(CLI::ExistingFile);
  c.score->add_option("--field", c.score_field_file, "field JSON file (default: field.json beside the truth file)")
      ->check(CLI::ExistingFile);
  c.score->add_option("--mission", c.score_mission,
                      "mission whose reports to score (default: the only mission of the database or CSV)");
  c.score
      ->add_option("--tolerance", c.tolerance_m,
                   "how far beyond an anomaly's rectangle a report of its class on its panel still matches it, m")
      ->capture_default_str()
      ->check(sunfleet::cli::non_negative());
}

}  // namespace sunfleet::station_app
