// The report store on a real SQLite file: what goes in comes out, merges add up, a reopened
// file (a restarted station) holds everything, and a reader sees committed data in WAL mode
// while the writer is busy.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <limits>
#include <stdexcept>
#include <vector>

#include "store_fixture.hpp"
#include "sunfleet/report_store/report_store.hpp"
#include "sunfleet/report_store/schema.hpp"

namespace sunfleet::report_store {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;

WallTime at_ms(std::int64_t ms) { return WallTime(std::chrono::milliseconds(ms)); }

/// Everything a mission leaves in the store, for the reopen test.
void populate(ReportStore& store) {
  store.record_mission(mission("m1"));
  store.record_vehicle("drone-1", at_ms(1000));
  store.record_vehicle("drone-2", at_ms(2000));
  auto r = report("r1", "m1", AnomalyClass::crack, {2, 3});
  r.thumbnail = Thumbnail{fake_jpeg(1), 64, 48, 0.7};
  store.upsert_report(r);
  store.upsert_report(report("r2", "m1", AnomalyClass::hot_spot, {1, 1}));
  const std::vector<Observation> sightings{{.report_id = "r1",
                                            .vehicle_id = "drone-1",
                                            .frame_seq = 40,
                                            .stamp_s = 12.5,
                                            .position = {4.5, 10, 0.9},
                                            .confidence = 0.7},
                                           {.report_id = "r2",
                                            .vehicle_id = "drone-2",
                                            .frame_seq = 7,
                                            .stamp_s = 13.0,
                                            .position = {1.5, 5, 0.9},
                                            .confidence = 0.7}};
  store.add_observations(sightings);
  const std::vector<PanelSighting> seen{{{1, 1}, 11.0, 0.03}, {{2, 3}, 12.0, 0.028}};
  store.mark_panels_seen("m1", seen);
  store.save_plan(
      {.mission_id = "m1", .vehicle_id = "drone-1", .version = 1, .plan = {{"waypoints", {{0, 0, 5}, {10, 0, 5}}}}});
}

TEST_F(StoreTest, CreatesTheSchemaInWalMode) {
  const ReportStore store(db());
  EXPECT_EQ(store.schema_version(), kSchemaVersion);
  EXPECT_EQ(store.path(), db());
  // The -wal file is how SQLite's WAL mode shows on disk while a connection is open.
  EXPECT_TRUE(std::filesystem::exists(db().string() + "-wal"));
}

TEST_F(StoreTest, MissionsRoundTripAndUpdate) {
  ReportStore store(db());
  auto m = mission("m1", MissionState::planned);
  m.started = std::nullopt;
  store.record_mission(m);
  store.record_mission(mission("m0"));
  EXPECT_EQ(store.mission("m1")->state, MissionState::planned);
  EXPECT_FALSE(store.mission("m1")->started);

  m.state = MissionState::completed;
  m.started = at_ms(1'700'000'000'000);
  m.ended = at_ms(1'700'000'600'500);
  store.record_mission(m);
  const auto got = store.mission("m1");
  ASSERT_TRUE(got);
  EXPECT_EQ(got->name, "sweep m1");
  EXPECT_EQ(got->field_name, "demo");
  EXPECT_EQ(got->started, m.started);
  EXPECT_EQ(got->ended, m.ended);
  EXPECT_EQ(got->state, MissionState::completed);
  EXPECT_FALSE(store.mission("nope"));

  const auto all = store.missions();
  ASSERT_EQ(all.size(), 2u);  // by start time: m1 started earlier than m0
  EXPECT_EQ(all[0].id, "m1");
  EXPECT_EQ(all[1].id, "m0");
}

TEST_F(StoreTest, VehiclesKeepTheirFirstAndLastSighting) {
  ReportStore store(db());
  store.record_vehicle("drone-2", at_ms(5000));
  store.record_vehicle("drone-1", at_ms(10'000));
  store.record_vehicle("drone-1", at_ms(4000));  // a late-arriving older sample
  store.record_vehicle("drone-1", at_ms(12'000));
  const auto v = store.vehicles();
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].id, "drone-1");
  EXPECT_EQ(v[0].first_seen, at_ms(4000));
  EXPECT_EQ(v[0].last_seen, at_ms(12'000));
  EXPECT_EQ(v[1].id, "drone-2");
  EXPECT_EQ(v[1].first_seen, v[1].last_seen);
}

TEST_F(StoreTest, ReportRoundTrip) {
  ReportStore store(db());
  store.record_mission(mission("m1"));
  auto r = report("R03-P17#1", "m1", AnomalyClass::bird, {3, 17});
  r.position = {25.123456789, 15.000000001, 1.2345};
  r.panel_uv = {0.987654321, 1.5};
  r.thumbnail = Thumbnail{fake_jpeg(3, 5000), 96, 72, 0.91};
  store.upsert_report(r);
  const auto got = store.report(r.id);
  ASSERT_TRUE(got);
  expect_same(*got, r);
  EXPECT_FALSE(store.report("other"));
}

TEST_F(StoreTest, AHotSpotsDeltaTAndAThumbnailsBoxAndThermalCropRoundTrip) {
  ReportStore store(db());
  store.record_mission(mission("m1"));
  auto r = report("m1/R02-P03/HOT_SPOT/1", "m1", AnomalyClass::hot_spot, {2, 3});
  r.delta_t_c = 17.25;
  r.thumbnail = Thumbnail{.jpeg = fake_jpeg(4, 900),
                          .width_px = 96,
                          .height_px = 80,
                          .confidence = 0.93,
                          .box = PixelBox{.x = 24, .y = 20, .width = 48, .height = 40},
                          .thermal = ThermalCrop{.png = fake_png(5, 700), .min_c = -10.0, .max_c = 90.0}};
  store.upsert_report(r);
  expect_same(*store.report(r.id), r);
  expect_same(ReportStore(db(), OpenMode::read_only).reports("m1").at(0), r);

  // Later sightings: ΔT keeps the largest, none keeps what is stored; a more confident thumbnail
  // brings its own box and thermal crop, or none.
  auto later = r;
  later.delta_t_c = 12.0;
  later.thumbnail = std::nullopt;
  store.upsert_report(later);
  EXPECT_EQ(store.report(r.id)->delta_t_c, 17.25);
  later.delta_t_c = std::nullopt;
  store.upsert_report(later);
  EXPECT_EQ(store.report(r.id)->delta_t_c, 17.25);
  later.delta_t_c = 31.5;
  later.thumbnail = Thumbnail{fake_jpeg(6), 64, 64, 0.97};
  store.upsert_report(later);
  const Report got = *store.report(r.id);
  EXPECT_EQ(got.delta_t_c, 31.5);
  ASSERT_TRUE(got.thumbnail);
  EXPECT_EQ(got.thumbnail->jpeg, fake_jpeg(6));
  EXPECT_FALSE(got.thumbnail->box);
  EXPECT_FALSE(got.thumbnail->thermal);

  auto first = report("m1/R01-P01/HOT_SPOT/1", "m1", AnomalyClass::hot_spot, {1, 1});
  store.upsert_report(first);
  EXPECT_FALSE(store.report(first.id)->delta_t_c) << "not measured";
  first.delta_t_c = 4.0;
  store.upsert_report(first);
  EXPECT_EQ(store.report(first.id)->delta_t_c, 4.0) << "a measurement after none";
}

TEST_F(StoreTest, ABadDeltaTBoxOrThermalCropIsRefusedNamingTheReport) {
  ReportStore store(db());
  store.record_mission(mission("m1"));
  const auto refused = [&](const Report& r, const std::string& what) {
    EXPECT_THAT([&] { store.upsert_report(r); },
                ::testing::ThrowsMessage<std::invalid_argument>(
                    ::testing::AllOf(::testing::HasSubstr("report 'h1'"), ::testing::HasSubstr(what))));
  };
  auto r = report("h1", "m1", AnomalyClass::hot_spot, {1, 1});
  r.delta_t_c = -2.0;
  refused(r, "ΔT -2 °C must be finite and ≥ 0");
  r.delta_t_c = std::numeric_limits<double>::quiet_NaN();
  refused(r, "must be finite and ≥ 0");
  r.delta_t_c = 5.0;
  r.thumbnail = Thumbnail{fake_jpeg(1), 64, 48, 0.7};
  r.thumbnail->box = PixelBox{.x = 40, .y = 10, .width = 30, .height = 10};
  refused(r, "thumbnail box 30×10 px at (40, 10) must lie inside the 64×48 px thumbnail");
  r.thumbnail->box.reset();
  r.thumbnail->thermal = ThermalCrop{.png = fake_jpeg(2), .min_c = 0.0, .max_c = 100.0};
  refused(r, "thermal thumbnail of 300 bytes is not a PNG");
  r.thumbnail->thermal = ThermalCrop{.png = fake_png(2), .min_c = 50.0, .max_c = 50.0};
  refused(r, "thermal thumbnail scale [50, 50] °C must be finite with min < max");
  EXPECT_FALSE(store.report("h1")) << "nothing stored";
}

TEST_F(StoreTest, UpsertMergesSightings) {
  ReportStore store(db());
  store.record_mission(mission("m1"));
  auto a = report("r1", "m1", AnomalyClass::soiling, {1, 2});
  a.observations = 2;
  a.position = {1.0, 2.0, 0.5};
  a.panel_uv = {0.2, 0.4};
  a.confidence = 0.6;
  a.first_seen_s = 10.0;
  a.last_seen_s = 12.0;
  a.first_vehicle = "drone-1";
  a.thumbnail = Thumbnail{fake_jpeg(1), 64, 48, 0.6};
  store.upsert_report(a);

  auto b = a;
  b.observations = 3;
  b.position = {2.0, 4.0, 1.0};
  b.panel_uv = {0.7, 0.9};
  b.confidence = 0.8;
  b.first_seen_s = 8.0;
  b.last_seen_s = 20.0;
  b.first_vehicle = "drone-2";
  b.thumbnail = Thumbnail{fake_jpeg(2), 32, 24, 0.5};  // less confident: not kept
  store.upsert_report(b);

  auto got = *store.report("r1");
  EXPECT_EQ(got.observations, 5);
  // Means of 2 sightings at a and 3 at b, by hand.
  EXPECT_NEAR(got.position.x(), (2 * 1.0 + 3 * 2.0) / 5, 1e-12);
  EXPECT_NEAR(got.position.y(), (2 * 2.0 + 3 * 4.0) / 5, 1e-12);
  EXPECT_NEAR(got.position.z(), (2 * 0.5 + 3 * 1.0) / 5, 1e-12);
  EXPECT_NEAR(got.panel_uv.x(), (2 * 0.2 + 3 * 0.7) / 5, 1e-12);
  EXPECT_NEAR(got.panel_uv.y(), (2 * 0.4 + 3 * 0.9) / 5, 1e-12);
  EXPECT_EQ(got.confidence, 0.8);
  EXPECT_EQ(got.first_seen_s, 8.0);
  EXPECT_EQ(got.last_seen_s, 20.0);
  EXPECT_EQ(got.first_vehicle, "drone-2");
  ASSERT_TRUE(got.thumbnail);
  EXPECT_EQ(got.thumbnail->jpeg, fake_jpeg(1));
  EXPECT_EQ(got.thumbnail->confidence, 0.6);

  auto c = a;
  c.observations = 1;
  c.confidence = 0.3;
  c.first_seen_s = c.last_seen_s = 15.0;
  c.first_vehicle = "drone-3";
  c.thumbnail = Thumbnail{fake_jpeg(3), 80, 60, 0.9};  // more confident: replaces
  store.upsert_report(c);
  c.thumbnail = std::nullopt;  // no thumbnail: the stored one stays
  store.upsert_report(c);

  got = *store.report("r1");
  EXPECT_EQ(got.observations, 7);
  EXPECT_EQ(got.confidence, 0.8);
  EXPECT_EQ(got.first_vehicle, "drone-2");
  EXPECT_EQ(got.first_seen_s, 8.0);
  EXPECT_EQ(got.last_seen_s, 20.0);
  ASSERT_TRUE(got.thumbnail);
  EXPECT_EQ(got.thumbnail->jpeg, fake_jpeg(3));
  EXPECT_EQ(got.thumbnail->width_px, 80);
  EXPECT_EQ(got.thumbnail->height_px, 60);
  EXPECT_EQ(got.thumbnail->confidence, 0.9);
}

TEST_F(StoreTest, UpsertRefusesToMoveAReport) {
  ReportStore store(db());
  store.record_mission(mission("m1"));
  store.record_mission(mission("m2"));
  const auto a = report("r1", "m1", AnomalyClass::crack, {1, 2});
  store.upsert_report(a);
  auto other_class = a;
  other_class.anomaly_class = AnomalyClass::bird;
  auto other_panel = a;
  other_panel.panel = {1, 3};
  auto other_mission = a;
  other_mission.mission_id = "m2";
  for (const auto& bad : {other_class, other_panel, other_mission}) {
    try {
      store.upsert_report(bad);
      ADD_FAILURE() << "upsert of a moved report accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr("report 'r1' is stored for mission 'm1', class CRACK, panel R01-P02"));
    }
  }
  expect_same(*store.report("r1"), a);
}

TEST_F(StoreTest, CountsPerClassAndFilters) {
  ReportStore store(db());
  store.record_mission(mission("m1"));
  store.record_mission(mission("m2"));
  // m1: row 1 has 2 cracks and a soiling; row 2 has a crack and 2 hot spots. m2 has a bird.
  const std::vector<Report> m1{
      report("a", "m1", AnomalyClass::crack, {1, 4}),    report("b", "m1", AnomalyClass::crack, {1, 1}),
      report("c", "m1", AnomalyClass::soiling, {1, 2}),  report("d", "m1", AnomalyClass::crack, {2, 1}),
      report("e", "m1", AnomalyClass::hot_spot, {2, 3}), report("f", "m1", AnomalyClass::hot_spot, {2, 2})};
  for (const auto& r : m1) store.upsert_report(r);
  store.upsert_report(report("g", "m2", AnomalyClass::bird, {1, 1}));

  const ClassCounts expected{{AnomalyClass::soiling, 1},
                             {AnomalyClass::crack, 3},
                             {AnomalyClass::bird, 0},
                             {AnomalyClass::hot_spot, 2},
                             {AnomalyClass::other, 0}};
  EXPECT_EQ(store.counts_by_class("m1"), expected);
  EXPECT_EQ(store.counts_by_class("m2").at(AnomalyClass::bird), 1);
  EXPECT_EQ(store.counts_by_class("none").size(), kAnomalyClasses.size());

  auto ids = [](const std::vector<Report>& reports) {
    std::vector<std::string> out;
    for (const auto& r : reports) out.push_back(r.id);
    return out;
  };
  // By panel: R01-P01 b, R01-P02 c, R01-P04 a, R02-P01 d, R02-P02 f, R02-P03 e.
  EXPECT_EQ(ids(store.reports("m1")), (std::vector<std::string>{"b", "c", "a", "d", "f", "e"}));
  EXPECT_EQ(ids(store.reports("m1", {.anomaly_class = AnomalyClass::crack})),
            (std::vector<std::string>{"b", "a", "d"}));
  EXPECT_EQ(ids(store.reports("m1", {.row = 2})), (std::vector<std::string>{"d", "f", "e"}));
  EXPECT_EQ(ids(store.reports("m1", {.anomaly_class = AnomalyClass::crack, .row = 2})),
            (std::vector<std::string>{"d"}));
  EXPECT_TRUE(store.reports("m1", {.anomaly_class = AnomalyClass::bird}).empty());
  EXPECT_EQ(ids(store.reports("m2")), (std::vector<std::string>{"g"}));
}

TEST_F(StoreTest, ObservationsAreKeptAllOrNone) {
  ReportStore store(db());
  store.record_mission(mission("m1"));
  store.upsert_report(report("r1", "m1", AnomalyClass::crack, {1, 1}));
  const std::vector<Observation> first{{.report_id = "r1",
                                        .vehicle_id = "drone-2",
                                        .frame_seq = 9,
                                        .stamp_s = 14.0,
                                        .position = {1, 2, 3},
                                        .confidence = 0.5},
                                       {.report_id = "r1",
                                        .vehicle_id = "drone-1",
                                        .frame_seq = 3,
                                        .stamp_s = 12.0,
                                        .position = {1.1, 2, 3},
                                        .confidence = 0.9}};
  store.add_observations(first);

  // The second sighting names no stored report: the whole batch is refused, the first one
  // (new) included.
  const std::vector<Observation> bad{{.report_id = "r1",
                                      .vehicle_id = "drone-1",
                                      .frame_seq = 4,
                                      .stamp_s = 12.1,
                                      .position = {1, 2, 3},
                                      .confidence = 0.6},
                                     {.report_id = "ghost",
                                      .vehicle_id = "drone-1",
                                      .frame_seq = 4,
                                      .stamp_s = 12.1,
                                      .position = {1, 2, 3},
                                      .confidence = 0.6}};
  EXPECT_THROW(store.add_observations(bad), std::runtime_error);
  // The same sighting twice is refused.
  EXPECT_THROW(store.add_observations(std::span(first).first(1)), std::runtime_error);

  const auto got = store.observations("r1");
  ASSERT_EQ(got.size(), 2u);  // by time
  EXPECT_EQ(got[0].vehicle_id, "drone-1");
  EXPECT_EQ(got[0].frame_seq, 3u);
  EXPECT_EQ(got[0].stamp_s, 12.0);
  EXPECT_EQ(got[0].position, Eigen::Vector3d(1.1, 2, 3));
  EXPECT_EQ(got[0].confidence, 0.9);
  EXPECT_EQ(got[1].vehicle_id, "drone-2");
  EXPECT_EQ(got[1].frame_seq, 9u);
}

TEST_F(StoreTest, PanelsSeenKeepFirstTimeBestResolutionAndCount) {
  ReportStore store(db());
  store.record_mission(mission("m1"));
  const std::vector<PanelSighting> frames{
      {{1, 2}, 20.0, 0.031}, {{1, 1}, 21.0, 0.03}, {{1, 2}, 18.0, 0.034}, {{1, 2}, 25.0, 0.027}};
  store.mark_panels_seen("m1", frames);
  const auto seen = store.panels_seen("m1");
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].panel, (PanelId{1, 1}));
  EXPECT_EQ(seen[0].times_seen, 1);
  EXPECT_EQ(seen[1].panel, (PanelId{1, 2}));
  EXPECT_EQ(seen[1].first_seen_s, 18.0);
  EXPECT_EQ(seen[1].best_gsd_m_per_px, 0.027);
  EXPECT_EQ(seen[1].times_seen, 3);
  EXPECT_TRUE(store.panels_seen("m2").empty());
}

TEST_F(StoreTest, PlansKeepVersionsAndReturnTheLatest) {
  ReportStore store(db());
  store.record_mission(mission("m1"));
  const nlohmann::json plan1 = {{"plan_id", 1}, {"rows", {1, 2}}};
  const nlohmann::json plan2 = {{"plan_id", 2}, {"rows", {1, 2, 5}}, {"note", "took over drone-3's rows"}};
  store.save_plan({"m1", "drone-1", 1, plan1});
  store.save_plan({"m1", "drone-2", 1, plan1});
  store.save_plan({"m1", "drone-1", 2, plan2});
  EXPECT_THROW(store.save_plan({"m1", "drone-1", 2, plan1}), std::runtime_error);
  EXPECT_THROW(store.save_plan({"m1", "drone-1", 0, plan1}), std::invalid_argument);

  const auto plans = store.latest_plans("m1");
  ASSERT_EQ(plans.size(), 2u);
  EXPECT_EQ(plans[0].vehicle_id, "drone-1");
  EXPECT_EQ(plans[0].version, 2);
  EXPECT_EQ(plans[0].plan, plan2);
  EXPECT_EQ(plans[1].vehicle_id, "drone-2");
  EXPECT_EQ(plans[1].version, 1);
  EXPECT_EQ(plans[1].plan, plan1);
}

TEST_F(StoreTest, ReopenedFileHoldsEverything) {
  std::vector<Report> before;
  {
    ReportStore store(db());
    populate(store);
    before = store.reports("m1");
  }
  const ReportStore store(db());
  EXPECT_EQ(store.mission("m1")->name, "sweep m1");
  EXPECT_EQ(store.vehicles().size(), 2u);
  const auto after = store.reports("m1");
  ASSERT_EQ(after.size(), before.size());
  for (std::size_t i = 0; i < after.size(); ++i) expect_same(after[i], before[i]);
  EXPECT_EQ(store.report("r1")->thumbnail->jpeg, fake_jpeg(1));
  EXPECT_EQ(store.observations("r1").size(), 1u);
  EXPECT_EQ(store.observations("r2").size(), 1u);
  EXPECT_EQ(store.panels_seen("m1").size(), 2u);
  ASSERT_EQ(store.latest_plans("m1").size(), 1u);
  EXPECT_EQ(store.latest_plans("m1")[0].plan["waypoints"][1][0], 10);
}

TEST_F(StoreTest, ReaderSeesCommittedDataWhileTheWriterIsBusy) {
  ReportStore writer(db());
  populate(writer);
  const ReportStore reader(db(), OpenMode::read_only);
  ASSERT_EQ(reader.reports("m1").size(), 2u);

  auto batch = writer.transaction();
  writer.upsert_report(report("r3", "m1", AnomalyClass::other, {3, 3}));
  // The writer holds the write lock; the reader is neither blocked nor shown uncommitted rows.
  EXPECT_EQ(reader.reports("m1").size(), 2u);
  EXPECT_FALSE(reader.report("r3"));
  batch.commit();
  EXPECT_EQ(reader.reports("m1").size(), 3u);
  EXPECT_TRUE(reader.report("r3"));
  EXPECT_THAT([&] { ReportStore(db(), OpenMode::read_only).record_vehicle("x", at_ms(0)); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("readonly")));
}

TEST_F(StoreTest, TransactionCommitsABatchOrNothing) {
  ReportStore store(db());
  store.record_mission(mission("m1"));
  {
    auto batch = store.transaction();
    for (int i = 1; i <= 100; ++i)
      store.upsert_report(report(std::to_string(i) + "k", "m1", AnomalyClass::crack, {1, i}));
    batch.commit();
    EXPECT_THROW(batch.commit(), std::logic_error);
  }
  {
    auto abandoned = store.transaction();
    store.upsert_report(report("lost", "m1", AnomalyClass::crack, {2, 1}));
    const std::vector<PanelSighting> seen{{{2, 1}, 1.0, 0.03}};
    store.mark_panels_seen("m1", seen);
  }  // destroyed without commit
  EXPECT_EQ(store.reports("m1").size(), 100u);
  EXPECT_FALSE(store.report("lost"));
  EXPECT_TRUE(store.panels_seen("m1").empty());
}

}  // namespace
}  // namespace sunfleet::report_store
