#pragma once
// `sunfleet-tune study`: the controller study written out as Markdown tables, CSV and PNG
// plots. The computations live in sunfleet::tune (study.hpp); this is the report.

#include <string>
#include <vector>

#include "sunfleet/flight/gains.hpp"
#include "sunfleet/tune/study.hpp"

namespace sunfleet::tune_cli {

/// A shipped gains file of `type` (gains_<type>.json) or `file` when it is not empty.
flight::ControllerConfig gains_for(flight::ControllerType type, const std::string& file);

struct StudyOptions {
  tune::MonteCarloConfig monte_carlo;
  std::string ntsmc, smc, pid;  ///< gains files; empty = shipped
  /// More controllers for the comparison and the Monte-Carlo, as "label=gains.json".
  std::vector<std::string> extra;
};

/// Writes every table and plot of the study to `out_dir`; returns the exit code.
int run_study(const flight::Params& nominal, const std::string& out_dir, const StudyOptions& o);

}  // namespace sunfleet::tune_cli
