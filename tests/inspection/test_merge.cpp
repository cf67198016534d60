// Merging sightings into reports, and taking them up again from a real store after a restart.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <set>

#include "sunfleet/field/generate.hpp"
#include "sunfleet/inspection/merge.hpp"
#include "sunfleet/report_store/report_store.hpp"
#include "sunfleet/test_files.hpp"

namespace {

namespace sf = sunfleet::field;
namespace rs = sunfleet::report_store;
using sunfleet::inspection::Changes;
using sunfleet::inspection::Frames;
using sunfleet::inspection::ReportMerger;
using sunfleet::inspection::Sighting;

/// A sighting of class `c` over `box` (m, on panel `id`) in frame `seq` of `vehicle`.
Sighting over(const sf::Field& field, sf::AnomalyClass c, sf::PanelId id, const Eigen::AlignedBox2d& box,
              const std::string& vehicle, std::uint64_t seq, double confidence) {
  return {.vehicle_id = vehicle,
          .frame_seq = seq,
          .stamp_s = 10.0 + static_cast<double>(seq),
          .anomaly_class = c,
          .panel = id,
          .uv = box.center(),
          .position = sf::panel(field, id).point(box.center()),
          .extent_m = box.sizes().maxCoeff(),
          .footprint = box,
          .confidence = confidence};
}

/// A sighting of `a` in frame `seq` of `vehicle`, off the truth by `offset` (m) on the panel.
Sighting seen(const sf::Field& field, const sf::Anomaly& a, const std::string& vehicle, std::uint64_t seq,
              Eigen::Vector2d offset, double confidence = 0.6) {
  const Eigen::Vector2d uv = a.position + offset;
  return over(field, a.anomaly_class, a.panel, Eigen::AlignedBox2d(uv - 0.5 * a.size, uv + 0.5 * a.size), vehicle, seq,
              confidence);
}

std::filesystem::path fresh_store(const std::string& name) {
  const auto dir = std::filesystem::path(SUNFLEET_ARTIFACT_DIR) / "inspection";
  std::filesystem::create_directories(dir);
  const auto file = dir / (name + ".db");
  sunfleet::test::remove_database(file);
  return file;
}

/// What Inspector::flush() writes of the changes.
void write(rs::ReportStore& store, const Changes& c) {
  auto tx = store.transaction();
  for (const auto& s : c.summaries) store.upsert_report(s);
  store.add_observations(c.observations);
  store.add_pending_sightings(c.unconfirmed);
  store.remove_pending_sightings(c.settled);
  tx.commit();
}

/// A fresh store `name` holding what a merger of mission m1 confirmed of the sightings `live` gave it.
std::filesystem::path stored_by(const std::string& name, const sf::Field& field,
                                const std::function<void(ReportMerger&)>& live) {
  const auto file = fresh_store(name);
  rs::ReportStore store(file);
  store.record_mission({.id = "m1", .name = "m1", .field_name = field.name});
  ReportMerger merger("m1");
  live(merger);
  write(store, merger.take_changes());
  return file;
}

TEST(Merge, SightingsFromManyFramesAndDronesBecomeOneReportPerAnomaly) {
  const sf::GeneratedField g = sf::generate(3, 8, 10, 7);
  ReportMerger merger("m1");
  // Three frames of each of two drones, each sighting a few millimetres to 2 cm off.
  const std::vector<Eigen::Vector2d> offsets{{0.01, -0.004}, {-0.012, 0.008}, {0.004, 0.015},
                                             {-0.006, -0.01}, {0.015, 0.002}, {-0.003, -0.018}};
  for (std::size_t k = 0; k < offsets.size(); ++k) {
    const std::string vehicle = k % 2 == 0 ? "uav1" : "uav2";
    for (const sf::Anomaly& a : g.truth.anomalies) {
      merger.add(seen(g.field, a, vehicle, 100 + k, offsets[k], 0.5 + 0.05 * static_cast<double>(k)));
    }
  }
  const auto reports = merger.reports();
  ASSERT_EQ(reports.size(), g.truth.anomalies.size());
  std::set<std::string> ids;
  for (const rs::Report& r : reports) {
    ids.insert(r.id);
    EXPECT_EQ(r.observations, 6);
    EXPECT_NEAR(r.confidence, 0.625, 1e-12) << "the mean of six sightings at 0.5..0.75";
    EXPECT_EQ(r.first_vehicle, "uav1");
    EXPECT_DOUBLE_EQ(r.first_seen_s, 110.0);
    EXPECT_DOUBLE_EQ(r.last_seen_s, 115.0);
    const auto truth = std::find_if(g.truth.anomalies.begin(), g.truth.anomalies.end(), [&](const sf::Anomaly& a) {
      return a.panel == r.panel && a.anomaly_class == r.anomaly_class;
    });
    ASSERT_NE(truth, g.truth.anomalies.end());
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& o : offsets) mean += o / static_cast<double>(offsets.size());
    EXPECT_LT((r.panel_uv - truth->position - mean).norm(), 1e-9);
  }
  EXPECT_EQ(ids.size(), reports.size());
  const Changes c = merger.take_changes();
  EXPECT_EQ(c.summaries.size(), reports.size());
  EXPECT_EQ(c.observations.size(), reports.size() * offsets.size());
  EXPECT_TRUE(merger.take_changes().empty());
}

TEST(Merge, ConfidenceIsTheMeanOfTheSightings) {
  // The detector's confidences are calibrated per sighting; frames of one anomaly are not
  // independent, so the report keeps their mean rather than compounding them towards 1.
  const sf::GeneratedField g = sf::generate(1, 4, 1, 3);
  ReportMerger merger("m1", {.min_observations = 1});
  double sum = 0.0;
  for (std::uint64_t seq = 1; seq <= 5; ++seq) {
    const double c = 0.5 + 0.1 * static_cast<double>(seq % 3);
    sum += c;
    merger.add(seen(g.field, g.truth.anomalies[0], "uav1", seq, Eigen::Vector2d::Zero(), c));
    EXPECT_NEAR(merger.reports().at(0).confidence, sum / static_cast<double>(seq), 1e-12);
  }
}

TEST(Merge, OneStraySightingIsNotAReportAndFarApartAnomaliesStaySeparate) {
  const sf::GeneratedField g = sf::generate(1, 2, 0, 1);
  const sf::Anomaly left{.id = "a", .anomaly_class = sf::AnomalyClass::bird, .panel = {1, 1},
                         .position = {0.2, 0.5}, .size = {0.1, 0.1}, .severity = 0.3,
                         .shape = sf::Shape::unspecified, .angle = 0.0, .rise_c = 0.0, .look = {}};
  sf::Anomaly right = left;
  right.position = {0.8, 1.5};
  ReportMerger merger("m1", {.min_observations = 2});
  merger.add(seen(g.field, left, "uav1", 1, Eigen::Vector2d::Zero()));
  EXPECT_TRUE(merger.reports().empty()) << "seen once: not confirmed";
  const Changes once = merger.take_changes();
  EXPECT_TRUE(once.summaries.empty());
  EXPECT_EQ(once.unconfirmed.size(), 1u) << "kept, not reported";
  merger.add(seen(g.field, right, "uav1", 1, Eigen::Vector2d::Zero()));
  merger.add(seen(g.field, left, "uav1", 2, {0.02, 0.0}));
  merger.add(seen(g.field, right, "uav1", 2, {0.0, -0.02}));
  const auto reports = merger.reports();
  ASSERT_EQ(reports.size(), 2u);
  EXPECT_EQ(reports[0].id, "m1/R01-P01/BIRD/1");
  EXPECT_EQ(reports[1].id, "m1/R01-P01/BIRD/2");
  // Confirmation hands out every sighting, the first one too.
  EXPECT_EQ(merger.take_changes().observations.size(), 4u);
}

/// An anomaly as the frames of a pass see it: in every `every`-th frame, `offset` (m) off.
struct Seen {
  sf::Anomaly anomaly;
  double confidence = 0.6;
  std::uint64_t every = 1;
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();
};

/// How many reports a merger confirms of two anomalies over `frames` frames of one batch.
std::size_t reported_together(const sf::Field& field, const Seen& a, const Seen& b, std::uint64_t frames) {
  ReportMerger merger("m1");
  for (std::uint64_t seq = 1; seq <= frames; ++seq) {
    for (const Seen* x : {&a, &b}) {
      if (seq % x->every == 0) merger.add(seen(field, x->anomaly, "uav1", seq, x->offset, x->confidence));
    }
  }
  return merger.take_changes().reports.size();
}

/// An anomaly at (0.9, 0.1) on R01-P02 of a 1 × 2 field, `size` m square, of class `c`.
sf::Anomaly at_edge(sf::AnomalyClass c, double size) {
  return {.id = "a", .anomaly_class = c, .panel = {1, 2}, .position = {0.9, 0.1}, .size = {size, size},
          .severity = 0.3, .shape = sf::Shape::unspecified, .angle = 0.0, .rise_c = 0.0, .look = {}};
}

TEST(Merge, AClassSeenInAFewFramesWhereAnotherIsSeenInManyIsNotReported) {
  // A bird dropping at a panel's edge that looks like a crack in two of eight frames.
  const sf::GeneratedField g = sf::generate(1, 2, 0, 1);
  const sf::Anomaly bird = at_edge(sf::AnomalyClass::bird, 0.12), crack = at_edge(sf::AnomalyClass::crack, 0.12);
  ReportMerger merger("m1");
  for (std::uint64_t seq = 1; seq <= 8; ++seq) merger.add(seen(g.field, seq % 4 == 1 ? crack : bird, "uav1", seq, {0.004, 0.0}));
  merger.saw_frame("uav1", 9);
  const auto changes = merger.take_changes();
  ASSERT_EQ(changes.reports.size(), 1u) << "2 crack sightings against 6 of a bird: the crack is not confirmed";
  EXPECT_EQ(changes.reports[0].anomaly_class, sf::AnomalyClass::bird);
  // Seen as a crack as often again, it stays one finding: a bird, confirmed first.
  for (std::uint64_t seq = 10; seq <= 13; ++seq) merger.add(seen(g.field, crack, "uav1", seq, Eigen::Vector2d::Zero()));
  EXPECT_TRUE(merger.take_changes().reports.empty());
  ASSERT_EQ(merger.reports().size(), 1u);
  // Seen as a crack in 12 frames against the bird's 6, the crack is a second finding there.
  for (std::uint64_t seq = 14; seq <= 19; ++seq) merger.add(seen(g.field, crack, "uav1", seq, Eigen::Vector2d::Zero()));
  ASSERT_EQ(merger.take_changes().reports.size(), 1u);
  EXPECT_EQ(merger.reports().size(), 2u);
}

TEST(Merge, OfTwoReadingsOfOneThingInterleavedInABatchTheLikelierIsReported) {
  // A small shattered patch that the detector calls a crack in five frames and a dropping in five,
  // more surely a crack: 5 × 0.9 against 5 × 0.7.
  const sf::GeneratedField g = sf::generate(1, 2, 0, 1);
  const sf::Anomaly crack = at_edge(sf::AnomalyClass::crack, 0.1), bird = at_edge(sf::AnomalyClass::bird, 0.1);
  ReportMerger merger("m1");
  for (std::uint64_t seq = 1; seq <= 10; ++seq) {
    merger.add(seq % 2 == 0 ? seen(g.field, crack, "uav1", seq, {0.01, 0.0}, 0.9) : seen(g.field, bird, "uav1", seq, {-0.01, 0.02}, 0.7));
  }
  const Changes in_view = merger.take_changes();
  EXPECT_TRUE(in_view.reports.empty()) << "neither is reported while the camera is over it";
  EXPECT_EQ(in_view.unconfirmed.size(), 10u) << "both readings' sightings are kept meanwhile";
  merger.saw_frame("uav1", 11);
  const auto changes = merger.take_changes();
  ASSERT_EQ(changes.reports.size(), 1u) << "decided once a frame saw neither";
  EXPECT_EQ(changes.reports[0].anomaly_class, sf::AnomalyClass::crack);
  EXPECT_EQ(changes.settled.size(), 1u) << "the crack's kept sightings are reported; the bird's stay kept";
  ASSERT_EQ(merger.reports().size(), 1u);

  // Equally sure, the outcome does not depend on which reading came first.
  for (const bool bird_first : {true, false}) {
    ReportMerger tie("m1");
    for (std::uint64_t seq = 1; seq <= 6; ++seq) {
      const bool as_bird = (seq % 2 == 1) == bird_first;
      tie.add(seen(g.field, as_bird ? bird : crack, "uav1", seq, Eigen::Vector2d::Zero(), 0.8));
    }
    tie.take_changes(Frames::ended);
    ASSERT_EQ(tie.reports().size(), 1u) << bird_first;
    EXPECT_EQ(tie.reports()[0].anomaly_class, sf::AnomalyClass::crack) << "CRACK is named before BIRD";
  }
}

TEST(Merge, TwoReadingsOfOneThingAreDecidedWhenThePlaceIsOutOfViewNotOnThePassesFirstFrames) {
  // A dropping read as a crack in the first frames of a pass and as a dropping in most of the
  // others, in batches of three frames, the crack readings a little surer.
  const sf::GeneratedField g = sf::generate(1, 2, 0, 1);
  const sf::Anomaly crack = at_edge(sf::AnomalyClass::crack, 0.08), bird = at_edge(sf::AnomalyClass::bird, 0.08);
  const std::string readings = "CCBCBBBBB";
  const auto pass = [&](ReportMerger& merger, std::size_t frames) {
    for (std::uint64_t seq = 1; seq <= frames; ++seq) {
      const bool as_crack = readings[seq - 1] == 'C';
      merger.add(seen(g.field, as_crack ? crack : bird, "uav1", seq, {0.005, 0.0}, as_crack ? 0.8 : 0.7));
      if (seq % 3 == 0) {
        EXPECT_TRUE(merger.take_changes().reports.empty()) << "frame " << seq << ": still in view";
      }
    }
  };
  ReportMerger merger("m1");
  pass(merger, readings.size());
  merger.add(seen(g.field, at_edge(sf::AnomalyClass::bird, 0.08), "uav2", 4, {0.3, 0.3}));
  EXPECT_TRUE(merger.take_changes().reports.empty()) << "another drone's frames say nothing of uav1's view";
  merger.saw_frame("uav1", 10);
  const auto changes = merger.take_changes();
  ASSERT_EQ(changes.reports.size(), 1u) << "a frame of uav1 with neither reading: it has moved on";
  EXPECT_EQ(changes.reports[0].anomaly_class, sf::AnomalyClass::bird) << "6 x 0.7 against 3 x 0.8";
  EXPECT_TRUE(merger.take_changes().reports.empty());

  // Frames that end with the place in view: the last flush decides on what they saw.
  ReportMerger cut_short("m1");
  pass(cut_short, 6);
  const auto last = cut_short.take_changes(Frames::ended);
  ASSERT_EQ(last.reports.size(), 1u);
  EXPECT_EQ(last.reports[0].anomaly_class, sf::AnomalyClass::crack) << "3 x 0.8 against 3 x 0.7";
}

TEST(Merge, ADroppingOnSandAndAHotSpotUnderACrackAreTwoFindingsEachThoughOneIsSeenFarMoreOften) {
  const sf::GeneratedField g = sf::generate(1, 2, 0, 1);
  // Sand 0.4 m across, seen in 12 frames; a 0.1 m dropping on it, 0.05 m from its middle, in 4.
  EXPECT_EQ(reported_together(g.field, {.anomaly = at_edge(sf::AnomalyClass::soiling, 0.4), .confidence = 0.95},
                              {.anomaly = at_edge(sf::AnomalyClass::bird, 0.1), .confidence = 0.7, .every = 3,
                               .offset = {0.05, 0.0}},
                              12),
            2u)
      << "sand is no other reading of a dropping";
  // The thermal camera sees a hot spot in every frame, the crack over it in three.
  EXPECT_EQ(reported_together(g.field, {.anomaly = at_edge(sf::AnomalyClass::hot_spot, 0.15), .confidence = 0.99},
                              {.anomaly = at_edge(sf::AnomalyClass::crack, 0.15), .confidence = 0.8, .every = 4}, 12),
            2u);
}

TEST(Merge, AHotCellBesideAHotSubstringIsASecondHotSpotButSandBesideALargerDriftIsAPieceOfIt) {
  // On R01-P02: a substring 1.93 m long at u 0.81 and a cell 0.3 m long at u 0.42, 0.39 m apart,
  // each seen in four frames; the substring's gate alone (0.10 + 0.25 × 1.93 m) would take the
  // cell in.
  const sf::GeneratedField g = sf::generate(1, 2, 0, 1);
  sf::Anomaly substring = at_edge(sf::AnomalyClass::hot_spot, 0.31);
  substring.position = {0.81, 1.0};
  substring.size = {0.31, 1.93};
  sf::Anomaly cell = substring;
  cell.position = {0.42, 1.0};
  cell.size = {0.15, 0.3};
  const auto both = [&] {
    return reported_together(g.field, {.anomaly = substring, .confidence = 0.99},
                             {.anomaly = cell, .confidence = 0.99, .offset = {0.01, 0.0}}, 4);
  };
  EXPECT_EQ(both(), 2u);
  // The same two places as sand: the smaller is a piece of the drift the detector cut off.
  substring.anomaly_class = sf::AnomalyClass::soiling;
  cell.anomaly_class = sf::AnomalyClass::soiling;
  EXPECT_EQ(both(), 1u);
}

TEST(Merge, ASecondRegionOfOneAnomalyInTheSameFrameIsNotASecondObservation) {
  const sf::GeneratedField g = sf::generate(1, 4, 4, 2);
  ReportMerger merger("m1");
  const sf::Anomaly& a = g.truth.anomalies[0];
  merger.add(seen(g.field, a, "uav1", 4, Eigen::Vector2d::Zero()));
  merger.add(seen(g.field, a, "uav1", 5, Eigen::Vector2d::Zero()));
  const auto second = merger.add(seen(g.field, a, "uav1", 5, {0.01, 0.0}));
  EXPECT_TRUE(second.repeated);
  merger.add(seen(g.field, a, "uav1", 6, Eigen::Vector2d::Zero()));
  ASSERT_EQ(merger.reports().size(), 1u);
  EXPECT_EQ(merger.reports()[0].observations, 3);
}

TEST(Merge, TheBestSightingGetsTheThumbnailAndOnlyABetterOneReplacesIt) {
  const sf::GeneratedField g = sf::generate(1, 4, 4, 2);
  ReportMerger merger("m1");
  const sf::Anomaly& a = g.truth.anomalies[0];
  EXPECT_TRUE(merger.add(seen(g.field, a, "uav1", 1, Eigen::Vector2d::Zero(), 0.5)).best);
  EXPECT_TRUE(merger.add(seen(g.field, a, "uav1", 2, Eigen::Vector2d::Zero(), 0.7)).best);
  EXPECT_FALSE(merger.add(seen(g.field, a, "uav1", 3, Eigen::Vector2d::Zero(), 0.6)).best);
}

TEST(Merge, ARestartedStationTakesUpTheStoredReportsWithoutDuplicatingAny) {
  const sf::GeneratedField g = sf::generate(3, 8, 10, 11);
  const auto file = fresh_store("merge_restart");
  const std::vector<sf::Anomaly>& truth = g.truth.anomalies;
  const std::size_t half = truth.size() / 2;
  {
    rs::ReportStore store(file);
    store.record_mission({.id = "m1", .name = "m1", .field_name = g.field.name});
    ReportMerger merger("m1");
    for (std::uint64_t seq = 1; seq <= 3; ++seq) {
      for (std::size_t i = 0; i < half; ++i) merger.add(seen(g.field, truth[i], "uav1", seq, {0.005 * seq, 0.0}));
    }
    write(store, merger.take_changes());
  }
  rs::ReportStore store(file);
  const auto before = store.reports("m1");
  ASSERT_EQ(before.size(), half);
  ReportMerger merger("m1");
  for (const auto& r : before) merger.restore(r, store.observations(r.id));
  // After the restart: the same frames again (a replay), new frames of every anomaly, and a new
  // anomaly of the same class next to a known one.
  for (std::uint64_t seq = 3; seq <= 5; ++seq) {
    for (const sf::Anomaly& a : truth) merger.add(seen(g.field, a, "uav1", seq, {0.0, 0.005}));
  }
  sf::Anomaly neighbour = truth[0];
  neighbour.position.y() += neighbour.position.y() > 1.0 ? -0.6 : 0.6;
  for (std::uint64_t seq = 6; seq <= 8; ++seq) merger.add(seen(g.field, neighbour, "uav1", seq, Eigen::Vector2d::Zero()));
  write(store, merger.take_changes());

  const auto after = store.reports("m1");
  EXPECT_EQ(after.size(), truth.size() + 1);
  std::set<std::string> ids;
  for (const auto& r : after) ids.insert(r.id);
  EXPECT_EQ(ids.size(), after.size());
  for (const auto& r : before) {
    const auto now = store.report(r.id);
    ASSERT_TRUE(now) << r.id;
    EXPECT_EQ(now->observations, 5) << r.id << ": frames 1..5, frame 3 once";
    EXPECT_EQ(store.observations(r.id).size(), 5u);
  }
  const auto found = std::find_if(after.begin(), after.end(), [&](const rs::Report& r) {
    return r.panel == neighbour.panel && (r.panel_uv - neighbour.position).norm() < 0.01;
  });
  ASSERT_NE(found, after.end()) << "the new neighbour is a report of its own";
  EXPECT_FALSE(std::any_of(before.begin(), before.end(), [&](const rs::Report& r) { return r.id == found->id; }));
}

TEST(Merge, ARestartedStationGatesALargeAnomalysNextSightingAsALiveOneDoes) {
  const sf::GeneratedField g = sf::generate(1, 4, 4, 2);
  sf::Anomaly a = g.truth.anomalies[0];
  a.size = {0.6, 0.2};  // gate 0.10 m + 0.25 × 0.6 m = 0.25 m
  a.position = {0.5, 1.0};
  const auto file = stored_by("merge_restart_extent", g.field, [&](ReportMerger& live) {
    for (std::uint64_t seq = 1; seq <= 3; ++seq) live.add(seen(g.field, a, "uav1", seq, Eigen::Vector2d::Zero()));
  });
  rs::ReportStore store(file);
  const auto before = store.reports("m1");
  ASSERT_EQ(before.size(), 1u);
  EXPECT_DOUBLE_EQ(before[0].extent_m, 0.6);
  ReportMerger merger("m1");
  merger.restore(before[0], store.observations(before[0].id));
  // 11 cm off: beyond the bare tolerance, within the extent's share of the gate.
  const auto m = merger.add(seen(g.field, a, "uav2", 1, {0.11, 0.0}));
  EXPECT_EQ(m.report_id, before[0].id) << "the same anomaly, not a second report";
}

TEST(Merge, APieceOfASandStreakOrOfACrackedPatchJoinsTheWholesReportLiveAndAfterARestart) {
  // A streak 1 m long; a 0.2 m piece of it, cut off where a dropping lies on it, 0.4 m from its
  // middle: beyond the gate (0.10 m + 0.25 × 1 m), inside the streak's footprint.
  const sf::GeneratedField g = sf::generate(1, 4, 0, 2);
  sf::Anomaly streak{.id = "s", .anomaly_class = sf::AnomalyClass::soiling, .panel = {1, 2}, .position = {0.5, 1.0},
                     .size = {0.2, 1.0}, .severity = 0.5, .shape = sf::Shape::streak, .angle = 0.0, .rise_c = 0.0,
                     .look = {}};
  sf::Anomaly piece = streak;
  piece.position = {0.5, 1.4};
  piece.size = {0.2, 0.2};
  sf::Anomaly beside = piece;
  beside.position = {0.75, 1.4};
  const auto file = stored_by("merge_restart_footprint", g.field, [&](ReportMerger& live) {
    for (std::uint64_t seq = 1; seq <= 3; ++seq) live.add(seen(g.field, streak, "uav1", seq, Eigen::Vector2d::Zero()));
    EXPECT_EQ(live.add(seen(g.field, piece, "uav1", 4, Eigen::Vector2d::Zero())).report_id, "m1/R01-P02/SOILING/1");
    EXPECT_NE(live.add(seen(g.field, beside, "uav1", 4, Eigen::Vector2d::Zero())).report_id, "m1/R01-P02/SOILING/1")
        << "sand beside the streak's footprint is more sand";
  });
  rs::ReportStore store(file);
  const auto before = store.reports("m1");
  ASSERT_EQ(before.size(), 1u);
  const Eigen::AlignedBox2d footprint(Eigen::Vector2d(0.4, 0.5), Eigen::Vector2d(0.6, 1.5));
  EXPECT_TRUE(before[0].footprint.isApprox(footprint));
  ReportMerger merger("m1");
  merger.restore(before[0], store.observations(before[0].id));
  EXPECT_EQ(merger.add(seen(g.field, piece, "uav2", 1, Eigen::Vector2d::Zero())).report_id, before[0].id);

  // Cracked glass breaks up as sand does; a dropping beside a nest stays a dropping of its own.
  for (const sf::AnomalyClass c : {sf::AnomalyClass::crack, sf::AnomalyClass::bird}) {
    streak.anomaly_class = piece.anomaly_class = c;
    ReportMerger live("m2");
    for (std::uint64_t seq = 1; seq <= 3; ++seq) live.add(seen(g.field, streak, "uav1", seq, Eigen::Vector2d::Zero()));
    const std::string whole = live.reports().at(0).id;
    EXPECT_EQ(live.add(seen(g.field, piece, "uav1", 4, Eigen::Vector2d::Zero())).report_id == whole,
              c == sf::AnomalyClass::crack)
        << sf::to_string(c);
  }
}

TEST(Merge, PiecesOfOneDriftOrCrackSeenBeforeTheWholeAreOneReportOnceLaterFramesSeeItWhole) {
  const sf::GeneratedField g = sf::generate(1, 4, 0, 2);
  // Class c seen over u0-u1, v0-v1 (m) on R01-P02 in frame `seq`.
  const auto found = [&](sf::AnomalyClass c, double u0, double v0, double u1, double v1, std::uint64_t seq) {
    return over(g.field, c, {1, 2}, Eigen::AlignedBox2d(Eigen::Vector2d(u0, v0), Eigen::Vector2d(u1, v1)), "uav1", seq,
                0.9);
  };
  // Sand seen along a drift across v 1.70-1.95.
  const auto sand = [&](double u0, double u1, std::uint64_t seq) {
    return found(sf::AnomalyClass::soiling, u0, 1.70, u1, 1.95, seq);
  };
  ReportMerger merger("m1");
  // A dropping on the drift cuts it in two in the first frames: two reports, too few sightings.
  for (std::uint64_t seq = 1; seq <= 2; ++seq) {
    EXPECT_EQ(merger.add(sand(0.05, 0.35, seq)).report_id, "m1/R01-P02/SOILING/1");
    EXPECT_EQ(merger.add(sand(0.45, 0.75, seq)).report_id, "m1/R01-P02/SOILING/2");
  }
  EXPECT_EQ(merger.take_changes().unconfirmed.size(), 4u);
  // Then frames see it whole, each joining the piece nearer to it.
  EXPECT_EQ(merger.add(sand(0.10, 0.80, 3)).report_id, "m1/R01-P02/SOILING/2");
  EXPECT_EQ(merger.add(sand(0.00, 0.70, 4)).report_id, "m1/R01-P02/SOILING/1");
  const Changes changes = merger.take_changes();
  ASSERT_EQ(changes.reports.size(), 1u) << "each footprint holds the other's centre: one drift";
  const rs::Report& drift = changes.reports[0];
  EXPECT_EQ(drift.id, "m1/R01-P02/SOILING/1");
  EXPECT_EQ(drift.observations, 4) << "frames 1 and 2 saw both pieces and count once";
  EXPECT_TRUE(drift.footprint.isApprox(Eigen::AlignedBox2d(Eigen::Vector2d(0.0, 1.70), Eigen::Vector2d(0.80, 1.95))));
  EXPECT_EQ(changes.observations.size(), 4u);
  EXPECT_TRUE(std::ranges::all_of(changes.observations, [&](const rs::Observation& o) { return o.report_id == drift.id; }));
  EXPECT_EQ(changes.settled, (std::vector<std::string>{"m1/R01-P02/SOILING/2", "m1/R01-P02/SOILING/1"}))
      << "the sightings kept of both are reported now, under the drift's id";
  EXPECT_EQ(merger.add(sand(0.60, 0.75, 5)).report_id, drift.id);
  EXPECT_EQ(merger.add(sand(0.05, 0.15, 5)).report_id, drift.id);
  EXPECT_EQ(merger.reports().size(), 1u);

  // The same through a restart after frame 2: the pieces' kept sightings are taken up, joined,
  // and reported under the drift's id, none left behind in the store.
  const auto file = fresh_store("merge_pieces_restart");
  {
    rs::ReportStore store(file);
    store.record_mission({.id = "m1", .name = "m1", .field_name = g.field.name});
    ReportMerger live("m1");
    for (std::uint64_t seq = 1; seq <= 2; ++seq) {
      live.add(sand(0.05, 0.35, seq));
      live.add(sand(0.45, 0.75, seq));
    }
    write(store, live.take_changes());
  }
  rs::ReportStore store(file);
  ReportMerger restarted("m1");
  restarted.restore_pending(store.pending_sightings("m1"));
  restarted.add(sand(0.10, 0.80, 3));
  restarted.add(sand(0.00, 0.70, 4));
  write(store, restarted.take_changes());
  EXPECT_TRUE(store.pending_sightings("m1").empty());
  const auto stored = store.reports("m1");
  ASSERT_EQ(stored.size(), 1u);
  EXPECT_EQ(stored[0].id, drift.id);
  EXPECT_EQ(stored[0].observations, 4);
  EXPECT_EQ(store.observations(drift.id).size(), 4u);

  // Two blobs whose outlines touch are two: each waits while the camera is over them, then both
  // are reported.
  ReportMerger two("m2");
  for (std::uint64_t seq = 1; seq <= 3; ++seq) {
    two.add(sand(0.05, 0.40, seq));
    two.add(sand(0.35, 0.70, seq));
  }
  EXPECT_TRUE(two.take_changes().reports.empty()) << "their outlines meet and uav1 still sees them";
  two.saw_frame("uav1", 4);
  EXPECT_EQ(two.take_changes().reports.size(), 2u);

  // A panel-wide shattered patch whose first frame saw only its lower half, and a piece of it
  // beyond that half; the frames after see the whole patch, and the piece on its own again.
  const auto crack = [&](double u0, double v0, double u1, double v1, std::uint64_t seq) {
    return found(sf::AnomalyClass::crack, u0, v0, u1, v1, seq);
  };
  ReportMerger patch("m3");
  EXPECT_EQ(patch.add(crack(0.05, 0.05, 0.95, 1.20, 1)).report_id, "m3/R01-P02/CRACK/1");
  EXPECT_EQ(patch.add(crack(0.30, 1.50, 0.70, 1.90, 1)).report_id, "m3/R01-P02/CRACK/2");
  for (std::uint64_t seq = 2; seq <= 3; ++seq) {
    EXPECT_EQ(patch.add(crack(0.05, 0.05, 0.95, 1.95, seq)).report_id, "m3/R01-P02/CRACK/1");
    EXPECT_EQ(patch.add(crack(0.30, 1.50, 0.70, 1.90, seq)).report_id, "m3/R01-P02/CRACK/2");
  }
  const Changes shattered = patch.take_changes();
  ASSERT_EQ(shattered.reports.size(), 1u) << "the piece's outline lies in the patch's";
  EXPECT_EQ(shattered.reports[0].observations, 3);
}

TEST(Merge, SightingsTooFewToReportAreHandedOutAndARestartedStationGoesOnCountingThem) {
  const sf::GeneratedField g = sf::generate(2, 6, 4, 3);
  const auto file = fresh_store("merge_pending");
  const sf::Anomaly& a = g.truth.anomalies[0];
  const sf::Anomaly& b = g.truth.anomalies[1];
  {
    rs::ReportStore store(file);
    store.record_mission({.id = "m1", .name = "m1", .field_name = g.field.name});
    ReportMerger merger("m1");
    for (std::uint64_t seq = 1; seq <= 3; ++seq) merger.add(seen(g.field, a, "uav1", seq, Eigen::Vector2d::Zero()));
    for (std::uint64_t seq = 2; seq <= 3; ++seq) merger.add(seen(g.field, b, "uav1", seq, Eigen::Vector2d::Zero()));
    const Changes c = merger.take_changes();
    ASSERT_EQ(c.summaries.size(), 1u) << "only a is seen often enough";
    ASSERT_EQ(c.unconfirmed.size(), 2u) << "b's two sightings are kept";
    EXPECT_TRUE(c.settled.empty());
    EXPECT_TRUE(merger.take_changes().empty()) << "handed out once";
    write(store, c);
  }
  rs::ReportStore store(file);
  ReportMerger merger("m1");
  for (const auto& r : store.reports("m1")) merger.restore(r, store.observations(r.id));
  const auto pending = store.pending_sightings("m1");
  ASSERT_EQ(pending.size(), 2u);
  merger.restore_pending(pending);
  EXPECT_EQ(merger.confirmed(), 1u);
  EXPECT_TRUE(merger.take_changes().empty()) << "restored sightings are not handed out again";

  // Frame 3 again (a replay) counts nothing; frame 4 is b's third.
  EXPECT_TRUE(merger.add(seen(g.field, b, "uav1", 3, Eigen::Vector2d::Zero())).repeated);
  const auto m = merger.add(seen(g.field, b, "uav1", 4, Eigen::Vector2d::Zero(), 0.5));
  EXPECT_EQ(m.report_id, pending[0].report_id) << "b keeps its id";
  EXPECT_TRUE(m.best) << "its thumbnail was not kept, so the next sighting cuts one";
  const Changes c = merger.take_changes();
  ASSERT_EQ(c.summaries.size(), 1u);
  EXPECT_EQ(c.summaries[0].id, pending[0].report_id);
  EXPECT_EQ(c.summaries[0].observations, 3) << "frames 2, 3 and 4";
  EXPECT_EQ(c.observations.size(), 3u);
  EXPECT_TRUE(c.unconfirmed.empty());
  ASSERT_EQ(c.settled.size(), 1u);
  EXPECT_EQ(c.settled[0], pending[0].report_id);

  ReportMerger other("m2");
  EXPECT_THROW(other.restore_pending(pending), std::invalid_argument);
}

TEST(Merge, AHotSpotsDeltaTIsTheLargestItsSightingsMeasuredThroughARestartAndTheStore) {
  sf::GeneratedField g = sf::generate(2, 6, 0, 3);
  g.truth.anomalies = {{.id = "h", .anomaly_class = sf::AnomalyClass::hot_spot, .panel = {1, 2},
                        .position = {0.5, 1.0}, .size = {0.155, 0.16}, .severity = 0.5, .shape = sf::Shape::cell,
                        .angle = 0.0, .rise_c = 12.0, .look = {}}};
  const sf::Anomaly& h = g.truth.anomalies[0];
  const auto hot = [&](std::uint64_t seq, double delta_t_c) {
    Sighting s = seen(g.field, h, "uav1", seq, Eigen::Vector2d::Zero());
    s.delta_t_c = delta_t_c;
    return s;
  };
  const auto file = fresh_store("merge_delta_t");
  {
    rs::ReportStore store(file);
    store.record_mission({.id = "m1", .name = "m1", .field_name = g.field.name});
    ReportMerger merger("m1");
    merger.add(hot(1, 11.5));
    merger.add(hot(2, 12.25));
    const Changes c = merger.take_changes();
    ASSERT_EQ(c.unconfirmed.size(), 2u) << "seen twice: not reported yet";
    EXPECT_EQ(c.unconfirmed[1].delta_t_c, 12.25);
    write(store, c);
  }
  rs::ReportStore store(file);
  ReportMerger merger("m1");
  merger.restore_pending(store.pending_sightings("m1"));
  merger.add(hot(3, 10.75));  // seen from further off, blurred: measures less
  Changes c = merger.take_changes();
  ASSERT_EQ(c.summaries.size(), 1u);
  EXPECT_EQ(c.summaries[0].delta_t_c, 12.25) << "the largest, one of them taken up after the restart";
  write(store, c);
  merger.add(hot(4, 21.0));
  c = merger.take_changes();
  ASSERT_EQ(c.summaries.size(), 1u);
  EXPECT_EQ(c.summaries[0].delta_t_c, 21.0);
  write(store, c);
  const auto stored = store.reports("m1");
  ASSERT_EQ(stored.size(), 1u);
  EXPECT_EQ(stored[0].delta_t_c, 21.0);
  EXPECT_EQ(stored[0].observations, 4);

  ReportMerger restarted("m1");
  restarted.restore(stored[0], store.observations(stored[0].id));
  ASSERT_EQ(restarted.reports().size(), 1u);
  EXPECT_EQ(restarted.reports()[0].delta_t_c, 21.0);
}

}  // namespace
