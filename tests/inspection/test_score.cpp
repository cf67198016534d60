// The scorer against hand-made reports of a generated truth.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sunfleet/field/generate.hpp"
#include "sunfleet/inspection/score.hpp"
#include "sunfleet/report_store/export.hpp"

namespace {

namespace sf = sunfleet::field;
namespace rs = sunfleet::report_store;
using sunfleet::inspection::score;

rs::Report report_of(const sf::Field& field, const sf::Anomaly& a, Eigen::Vector2d offset, const std::string& id) {
  const Eigen::Vector2d uv = a.position + offset;
  rs::Report r;
  r.id = id;
  r.mission_id = "m1";
  r.anomaly_class = a.anomaly_class;
  r.panel = a.panel;
  r.position = sf::panel(field, a.panel).point(uv);
  r.panel_uv = uv;
  return r;
}

TEST(Score, PerfectReportsScoreOneWithTheirLocalisationErrors) {
  const sf::GeneratedField g = sf::generate(3, 8, 10, 5);
  std::vector<rs::Report> reports;
  for (std::size_t i = 0; i < g.truth.anomalies.size(); ++i) {
    reports.push_back(report_of(g.field, g.truth.anomalies[i], {0.01 * static_cast<double>(i), 0.0}, std::to_string(i)));
  }
  const auto s = score(g.field, g.truth, reports);
  EXPECT_EQ(s.overall.true_positives, 10);
  EXPECT_DOUBLE_EQ(s.overall.precision(), 1.0);
  EXPECT_DOUBLE_EQ(s.overall.recall(), 1.0);
  EXPECT_DOUBLE_EQ(s.overall.f1(), 1.0);
  EXPECT_EQ(s.by_class.size(), 4u) << "every class but OTHER";
  ASSERT_EQ(s.errors_m.size(), 10u);
  EXPECT_NEAR(s.median_error_m(), 0.045, 1e-9);  // mean of 0.04 and 0.05
  EXPECT_NEAR(s.p95_error_m(), 0.09, 1e-9);      // nearest rank: the 10th of 10
}

TEST(Score, DuplicatesWrongClassesAndMissesCount) {
  const sf::GeneratedField g = sf::generate(3, 8, 10, 5);
  const auto& a = g.truth.anomalies;
  std::vector<rs::Report> reports{report_of(g.field, a[0], {0.0, 0.0}, "r0"),
                                  report_of(g.field, a[0], {0.02, 0.0}, "r0-again"),
                                  report_of(g.field, a[1], {0.0, 0.0}, "r1")};
  reports.back().anomaly_class = a[1].anomaly_class == sf::AnomalyClass::crack ? sf::AnomalyClass::bird
                                                                                : sf::AnomalyClass::crack;
  const auto s = score(g.field, g.truth, reports);
  EXPECT_EQ(s.overall.true_positives, 1);
  EXPECT_EQ(s.overall.false_positives, 2) << "the second report of a[0] and a[1] in the wrong class";
  EXPECT_EQ(s.overall.false_negatives, 9);
  EXPECT_DOUBLE_EQ(s.errors_m.at(0), 0.0) << "the closer of the two reports is the match";
  EXPECT_NEAR(s.overall.precision(), 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.overall.recall(), 0.1, 1e-12);

  ASSERT_EQ(s.missed.size(), 9u);
  EXPECT_EQ(s.missed.front(), 1u) << "a[1], reported in the wrong class, is missed; a[0] is not";
  ASSERT_EQ(s.false_reports.size(), 2u);
  EXPECT_EQ(s.false_reports[0].report, 1u);
  EXPECT_EQ(s.false_reports[0].nearest, 0u) << "the duplicate lies beside the anomaly it repeats";
  EXPECT_NEAR(s.false_reports[0].nearest_m, 0.02, 1e-9);
  EXPECT_EQ(s.false_reports[1].report, 2u);
  EXPECT_EQ(s.false_reports[1].nearest, 1u) << "the wrong class lies on the anomaly it misnames";
  EXPECT_NEAR(s.false_reports[1].nearest_m, 0.0, 1e-9);
}

TEST(Score, AReportOnAPanelWithoutAnomaliesNamesNoNearestOne) {
  const sf::GeneratedField g = sf::generate(3, 8, 4, 5);
  const auto touched = [&](sf::PanelId panel) {
    return std::any_of(g.truth.anomalies.begin(), g.truth.anomalies.end(), [&](const sf::Anomaly& a) {
      const auto parts = sf::panels_touched(g.field, a);
      return std::any_of(parts.begin(), parts.end(), [&](const sf::AnomalyOnPanel& p) { return p.panel == panel; });
    });
  };
  sf::PanelId empty{1, 1};
  while (touched(empty)) ++empty.index;
  rs::Report r = report_of(g.field, g.truth.anomalies[0], {0.0, 0.0}, "nowhere");
  r.panel = empty;
  const auto s = score(g.field, g.truth, std::vector<rs::Report>{r});
  ASSERT_EQ(s.false_reports.size(), 1u);
  EXPECT_FALSE(s.false_reports[0].nearest.has_value()) << sf::to_string(empty);
  EXPECT_EQ(s.missed.size(), 4u);
}

TEST(Score, AReportBeyondTheToleranceOfTheAnomalyIsAFalsePositive) {
  const sf::GeneratedField g = sf::generate(2, 4, 4, 9);
  const sf::Anomaly& a = g.truth.anomalies[0];
  const double just_out = 0.5 * a.size.x() + 0.1 + 0.01;
  const std::vector<rs::Report> reports{report_of(g.field, a, {just_out, 0.0}, "r")};
  const auto s = score(g.field, g.truth, reports, {.tolerance_m = 0.1});
  EXPECT_EQ(s.overall.true_positives, 0);
  EXPECT_TRUE(std::isnan(s.median_error_m()));
  const auto wider = score(g.field, g.truth, reports, {.tolerance_m = 0.2});
  EXPECT_EQ(wider.overall.true_positives, 1);
}

TEST(Score, ReportsReadBackFromTheCsvExportScoreAsTheReportsThemselves) {
  const sf::GeneratedField g = sf::generate(3, 8, 10, 5);
  std::vector<rs::Report> reports;
  for (std::size_t i = 0; i < g.truth.anomalies.size(); ++i) {
    reports.push_back(report_of(g.field, g.truth.anomalies[i], {0.003, -0.01}, "id, \"quoted\" " + std::to_string(i)));
  }
  const auto back = sunfleet::inspection::reports_from_csv(rs::to_csv(reports, g.field.wgs84_origin), "reports.csv");
  ASSERT_EQ(back.size(), reports.size());
  EXPECT_EQ(back[3].id, reports[3].id);
  EXPECT_EQ(back[3].panel, reports[3].panel);
  EXPECT_EQ(back[3].position, reports[3].position) << "shortest round-trip numbers";
  EXPECT_EQ(score(g.field, g.truth, back).errors_m, score(g.field, g.truth, reports).errors_m);
}

TEST(Score, ABrokenCsvIsNamedWithItsLineAndColumn) {
  const auto problem = [](const std::string& text) {
    try {
      sunfleet::inspection::reports_from_csv(text, "r.csv");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string header = "report_id,mission_id,class,panel_id,x_m,y_m,z_m,u_m,v_m,confidence,observations\r\n";
  EXPECT_NE(problem("a,b\r\n").find("r.csv: no column 'report_id'"), std::string::npos);
  EXPECT_NE(problem(header + "r1,m1,CRAK,R01-P01,1,2,3,0.5,1,0.9,2\r\n").find("r.csv line 2 class: unknown anomaly class 'CRAK'"),
            std::string::npos);
  EXPECT_NE(problem(header + "r1,m1,CRACK,R1-P1,1,2,3,0.5,1,0.9,2\r\n").find("line 2 panel_id"), std::string::npos);
  EXPECT_NE(problem(header + "r1,m1,CRACK,R01-P01,1,x,3,0.5,1,0.9,2\r\n").find("line 2 y_m: 'x' is not a number"),
            std::string::npos);
  EXPECT_NE(problem(header + "r1,m1,CRACK\r\n").find("line 2: 3 fields"), std::string::npos);
}

}  // namespace
