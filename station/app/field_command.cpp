#include "field_command.hpp"

#include <iostream>

#include "sunfleet/cli/cli.hpp"
#include "sunfleet/field/generate.hpp"
#include "sunfleet/field/io.hpp"
#include "sunfleet/field/truth.hpp"

namespace sunfleet::station_app {

void add_field_commands(CLI::App& cli, FieldCommands& f) {
  f.group = cli.add_subcommand("field", "make or check a solar field file");
  f.group->require_subcommand(1);
  f.generate = f.group->add_subcommand(
      "generate", "write DIR/field.json and DIR/truth.json: a field of that size with seeded anomalies of every class");
  f.generate->add_option("--rows", f.rows, "panel rows")->capture_default_str()->check(CLI::Range(1, 100000));
  f.generate->add_option("--panels", f.panels, "panels per row")->capture_default_str()->check(CLI::Range(1, 10000));
  f.generate->add_option("--anomalies", f.anomalies, "ground-truth anomalies")
      ->capture_default_str()
      ->check(sunfleet::cli::non_negative());
  f.generate->add_option("--seed", f.seed, "seed of the anomalies")->capture_default_str();
  f.generate->add_option("--family", f.family,
                         "anomalies of every shape, at edges, across panels and on top of each other, from the "
                         "development family (dev, for tuning) or the held-out one (eval); default: the classic set")
      ->check(CLI::IsMember({"dev", "eval"}));
  f.generate->add_option("--out", f.out_dir, "folder to write into")->required();
  f.validate = f.group->add_subcommand("validate", "check a field file (and its ground truth) and name every problem");
  f.validate->add_option("file", f.file, "field JSON")->required();
  f.validate->add_option("--truth", f.truth, "ground-truth JSON to check against the field");
}

int FieldCommands::run() const {
  if (generate->parsed()) {
    field::write_generated(out_dir, family.empty() ? field::generate(rows, panels, anomalies, seed)
                                                   : field::generate_varied(rows, panels, anomalies, seed,
                                                                            family == "dev" ? field::development_variety()
                                                                                            : field::evaluation_variety()));
    std::cout << "wrote " << out_dir << "/field.json and " << out_dir << "/truth.json (" << rows << " rows x "
              << panels << " panels, " << anomalies << " anomalies, seed " << seed << ")\n";
    return 0;
  }
  std::vector<std::string> problems = field::check_field_file(file);
  if (problems.empty() && !truth.empty()) problems = field::check_truth_file(truth, field::load_field(file));
  for (const auto& p : problems) std::cout << p << '\n';
  if (problems.empty()) std::cout << file << (truth.empty() ? "" : " and " + truth) << ": no problems\n";
  return problems.empty() ? 0 : 2;
}

}  // namespace sunfleet::station_app
