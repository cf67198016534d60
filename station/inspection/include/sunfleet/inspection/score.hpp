#pragma once
// How well a mission's reports find the ground truth: precision, recall and F1 per class and
// overall, and how far the reports are from the anomalies they found. Pure.
//
// A report matches a truth anomaly of its class on its panel when its position on the panel lies
// within the anomaly's rectangle grown by tolerance_m on every side. Matching is one to one,
// closest pairs first (distance from the report to the anomaly's centre): a second report of one
// anomaly is a false positive, as an operator sent to it twice would count it. An anomaly that
// crosses panels (field::panels_touched) is matched by a report on any of them, within its piece
// there; one report on each of its panels is the same finding on each, not a false positive,
// and the error is measured to the middle of the piece the report is on.

#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sunfleet/field/field.hpp"
#include "sunfleet/field/truth.hpp"
#include "sunfleet/report_store/report_store.hpp"

namespace sunfleet::inspection {

struct ScoreConfig {
  double tolerance_m = 0.10;  ///< beyond the anomaly's rectangle, m
};

struct ClassScore {
  int true_positives = 0;
  int false_positives = 0;  ///< reports that match no anomaly
  int false_negatives = 0;  ///< anomalies no report matches
  /// 1 when there is nothing to be wrong about (no report; no anomaly), as scikit-learn's
  /// zero_division=1.
  double precision() const;
  double recall() const;
  double f1() const;
};

struct Score {
  std::map<field::AnomalyClass, ClassScore> by_class;  ///< every class of a truth anomaly or a report
  ClassScore overall;                                  ///< summed over the classes
  /// Distance from each matched report to its anomaly's centre, m, ascending.
  std::vector<double> errors_m;
  /// What an engineer looks at next: the anomalies no report matched (indices of the truth's
  /// anomalies, ascending) and the reports that matched none, each with the anomaly nearest to
  /// it on its panel (a wrong class, a duplicate, or nothing there).
  std::vector<std::size_t> missed;
  struct FalseReport {
    std::size_t report = 0;                ///< index of the reports
    std::optional<std::size_t> nearest;    ///< index of the truth's anomalies; none on its panel
    double nearest_m = 0.0;                ///< from the report to that anomaly's centre, in the panel's coordinates, m
  };
  std::vector<FalseReport> false_reports;  ///< ascending by report
  double median_error_m() const;  ///< NaN without a match
  double p95_error_m() const;     ///< nearest rank; NaN without a match
};

/// Scores `reports` against `truth` on `field` (the panels' geometry). Throws
/// std::invalid_argument for a negative tolerance.
Score score(const field::Field& field, const field::Truth& truth, std::span<const report_store::Report> reports,
            const ScoreConfig& config = {});

/// Reports read back from report_store::to_csv's export (RFC 4180), the columns the scorer needs:
/// report_id, mission_id, class, panel_id, x_m, y_m, z_m, u_m, v_m, confidence, observations.
/// Throws std::invalid_argument naming `source`, the line and the column of what is wrong.
std::vector<report_store::Report> reports_from_csv(std::string_view text, const std::string& source);

}  // namespace sunfleet::inspection
