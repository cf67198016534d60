// Files the store must refuse with a message naming them, schemas from older and newer
// versions, and failed writes that leave what was stored before untouched.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "store_fixture.hpp"
#include "sunfleet/report_store/report_store.hpp"
#include "sunfleet/report_store/schema.hpp"

namespace sunfleet::report_store {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

/// Runs SQL on the file with the bare sqlite3 API, as another program would.
void raw_sql(const std::filesystem::path& file, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  char* error = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error);
  const std::string message = error ? error : "";
  sqlite3_free(error);
  sqlite3_close(db);
  ASSERT_EQ(rc, SQLITE_OK) << message;
}

std::string read_all_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST_F(StoreTest, GarbageFileIsNotADatabase) {
  std::mt19937 rng(7);
  std::ofstream out(db(), std::ios::binary);
  for (int i = 0; i < 8192; ++i) out.put(static_cast<char>(rng()));
  out.close();
  EXPECT_THAT([&] { ReportStore store(db()); },
              ThrowsMessage<std::runtime_error>(AllOf(HasSubstr(db().string()), HasSubstr("not a database"))));
}

TEST_F(StoreTest, AFileWithFourKilobytesOverwrittenMidFileIsRefusedAsDamaged) {
  {
    ReportStore store(db());
    store.record_mission(mission("m1"));
    // Enough rows for pages well past the header, so that the overwritten block is data.
    for (int i = 0; i < 400; ++i) {
      // Built by appending: GCC 12 at -O3 warns falsely (-Wrestrict) on a literal + to_string chain.
      std::string id = std::to_string(i);
      id.insert(0, 1, 'm');
      id.append(200, 'x');
      store.record_mission(mission(id));
    }
  }
  const auto size = std::filesystem::file_size(db());
  ASSERT_GT(size, 5u * 4096u);
  {
    std::fstream f(db(), std::ios::binary | std::ios::in | std::ios::out);
    f.seekp(static_cast<std::streamoff>(size / 2 / 4096 * 4096));
    std::mt19937 rng(11);
    for (int i = 0; i < 4096; ++i) f.put(static_cast<char>(rng()));
  }
  EXPECT_THROW(ReportStore(db(), OpenMode::read_only), std::runtime_error) << "read as if it were whole";
  EXPECT_THROW(ReportStore{db()}, std::runtime_error);
}

TEST_F(StoreTest, StoredValuesNoWriteLetsInAreReadAsDamageNamingTheFileAndTheRow) {
  {
    ReportStore store(db());
    store.record_mission(mission("m1"));
    store.upsert_report(report("m1-r1", "m1", AnomalyClass::crack, {.row = 1, .index = 2}));
    store.upsert_report(report("m1-r2", "m1", AnomalyClass::bird, {.row = 2, .index = 3}));
  }
  // SQLite reads 9e999 as +infinity: a value the store's own writes refuse.
  raw_sql(db(), "UPDATE reports SET x_m = 9e999 WHERE report_id = 'm1-r2'");
  const ReportStore store(db(), OpenMode::read_only);
  EXPECT_THAT([&] { (void)store.reports("m1"); },
              ThrowsMessage<std::runtime_error>(AllOf(HasSubstr(db().string()), HasSubstr("report 'm1-r2'"),
                                                      HasSubstr("not finite"), HasSubstr("damaged"))));
  ASSERT_TRUE(store.report("m1-r1"));
  EXPECT_THROW((void)store.report("m1-r2"), std::runtime_error);
}

TEST_F(StoreTest, ADatabaseWhoseWriteAheadLogWasLostSaysHowManyCommitsItLacks) {
  const std::filesystem::path copy = dir_ / "copy.db";
  {
    ReportStore store(db());
    store.record_mission(mission("m1"));
    for (int i = 1; i <= 3; ++i) {
      Transaction tx = store.transaction();
      store.upsert_report(report("m1-r" + std::to_string(i), "m1", AnomalyClass::crack, {.row = 1, .index = i}));
      tx.commit();
    }
    EXPECT_EQ(read_all_text(commit_count_file(db())), "3\n");
    // The commits are still in station.db-wal: the file alone, copied now, is what a lost log leaves.
    std::filesystem::copy_file(db(), copy);
    std::filesystem::copy_file(commit_count_file(db()), commit_count_file(copy));
  }
  EXPECT_EQ(ReportStore(db(), OpenMode::read_only).reports("m1").size(), 3u) << "the whole store opens";
  EXPECT_THAT([&] { ReportStore store(copy); },
              ThrowsMessage<std::runtime_error>(AllOf(HasSubstr(copy.string()), HasSubstr("holds 0 commits"),
                                                      HasSubstr("counts 3"), HasSubstr("was lost or cut short"))));
  std::filesystem::remove(commit_count_file(copy));
  EXPECT_NO_THROW(ReportStore{copy}) << "a copy without its count has nothing to be compared with";
}

TEST_F(StoreTest, SqliteFileOfAnotherProgramIsRefused) {
  raw_sql(db(), "CREATE TABLE songs (title TEXT)");
  EXPECT_THAT(
      [&] { ReportStore store(db()); },
      ThrowsMessage<std::runtime_error>(AllOf(HasSubstr(db().string()), HasSubstr("not a sunfleet report store"))));
}

TEST_F(StoreTest, NewerSchemaIsRefused) {
  { ReportStore store(db()); }
  raw_sql(db(), "INSERT INTO schema_version VALUES (99, 'from the future', 0)");
  EXPECT_THAT(
      [&] { ReportStore store(db()); },
      ThrowsMessage<std::runtime_error>(AllOf(HasSubstr(db().string()), HasSubstr("schema version 99 is newer"))));
  EXPECT_THAT([&] { ReportStore store(db(), OpenMode::read_only); },
              ThrowsMessage<std::runtime_error>(HasSubstr("schema version 99 is newer")));
}

TEST_F(StoreTest, OlderSchemaIsMigratedKeepingItsData) {
  // The file a version-1 sunfleet left: migration 1 only, with a mission in it.
  const Migration& first = migrations().front();
  ASSERT_EQ(first.version, 1);
  raw_sql(db(),
          std::string(first.sql) + "INSERT INTO schema_version VALUES (1, 'v1', 0);" +
              "INSERT INTO missions (mission_id, name, field_name, state) VALUES ('m0', 'old', 'demo', 'completed');");
  EXPECT_THAT([&] { ReportStore store(db(), OpenMode::read_only); },
              ThrowsMessage<std::runtime_error>(HasSubstr("schema version 1 needs migrating to " + std::to_string(kSchemaVersion))));

  ReportStore store(db());
  EXPECT_EQ(store.schema_version(), kSchemaVersion);
  ASSERT_TRUE(store.mission("m0"));
  EXPECT_EQ(store.mission("m0")->state, MissionState::completed);
  store.save_plan({"m0", "drone-1", 1, {{"rows", {1}}}});  // the table version 2 added
  EXPECT_EQ(store.latest_plans("m0").size(), 1u);
  EXPECT_EQ(ReportStore(db(), OpenMode::read_only).schema_version(), kSchemaVersion);
}

TEST_F(StoreTest, AVersion2FileGainsThePendingSightingsAndReportExtentsAndKeepsItsReportsAndPlans) {
  // The file a version-2 sunfleet left mid-mission: a report with its sighting and a plan.
  std::string sql;
  for (const Migration& m : migrations()) {
    if (m.version <= 2) sql += m.sql;
  }
  raw_sql(db(), sql + R"sql(
INSERT INTO schema_version VALUES (1, 'v1', 0), (2, 'v2', 0);
INSERT INTO missions (mission_id, name, field_name, state) VALUES ('m2', 'old', 'demo', 'running');
INSERT INTO reports (report_id, mission_id, class, panel_row, panel_index, x_m, y_m, z_m, u_m, v_m, confidence,
                     observations, first_seen_s, last_seen_s, first_vehicle)
  VALUES ('m2/R01-P01/CRACK/1', 'm2', 'CRACK', 1, 1, 1, 2, 3, 0.5, 1, 0.9, 1, 10, 10, 'uav1');
INSERT INTO observations VALUES ('m2/R01-P01/CRACK/1', 'uav1', 7, 10, 1, 2, 3, 0.9);
INSERT INTO plans VALUES ('m2', 'uav1', 1, '{"lines": [0]}');
)sql");
  EXPECT_THAT([&] { ReportStore store(db(), OpenMode::read_only); },
              ThrowsMessage<std::runtime_error>(HasSubstr("schema version 2 needs migrating to " + std::to_string(kSchemaVersion))));

  ReportStore store(db());
  EXPECT_EQ(store.schema_version(), kSchemaVersion);
  ASSERT_EQ(store.reports("m2").size(), 1u);
  EXPECT_EQ(store.reports("m2")[0].extent_m, 0.0) << "unknown before version 4";
  EXPECT_EQ(store.observations("m2/R01-P01/CRACK/1").size(), 1u);
  EXPECT_EQ(store.latest_plans("m2").size(), 1u);
  EXPECT_TRUE(store.pending_sightings("m2").empty());
  const PendingSighting pending{.report_id = "m2/R01-P02/BIRD/1",
                                .mission_id = "m2",
                                .anomaly_class = AnomalyClass::bird,
                                .panel = {1, 2},
                                .vehicle_id = "uav1",
                                .frame_seq = 8,
                                .stamp_s = 11.0,
                                .position = {2.0, 2.0, 3.0},
                                .panel_uv = {0.4, 1.2},
                                .extent_m = 0.1,
                                .confidence = 0.7};
  store.add_pending_sightings(std::span(&pending, 1));  // the table version 3 added
  const auto back = store.pending_sightings("m2");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].report_id, pending.report_id);
  EXPECT_EQ(back[0].anomaly_class, AnomalyClass::bird);
  EXPECT_EQ(back[0].panel, pending.panel);
  EXPECT_EQ(back[0].frame_seq, 8u);
  EXPECT_EQ(back[0].panel_uv, pending.panel_uv);
  EXPECT_EQ(back[0].position, pending.position);
  EXPECT_DOUBLE_EQ(back[0].extent_m, 0.1);
  EXPECT_THROW(store.add_pending_sightings(std::span(&pending, 1)), std::runtime_error) << "stored twice";
  const std::vector<std::string> settled{pending.report_id};
  store.remove_pending_sightings(settled);
  EXPECT_TRUE(store.pending_sightings("m2").empty());
  EXPECT_EQ(ReportStore(db(), OpenMode::read_only).schema_version(), kSchemaVersion);
}

TEST_F(StoreTest, AVersion4FileOpensWithItsHotSpotsUnmeasuredAndTakesDeltaTFromThenOn) {
  // The file a version-4 sunfleet left: a hot spot whose thumbnail is the thermal crop, without
  // its scale, its box or a ΔT, and a sighting not yet reported.
  std::string sql;
  for (const Migration& m : migrations()) {
    if (m.version <= 4) sql += m.sql;
  }
  raw_sql(db(), sql + R"sql(
INSERT INTO schema_version VALUES (1, 'v1', 0), (2, 'v2', 0), (3, 'v3', 0), (4, 'v4', 0);
INSERT INTO missions (mission_id, name, field_name, state) VALUES ('m4', 'old', 'demo', 'running');
INSERT INTO reports (report_id, mission_id, class, panel_row, panel_index, x_m, y_m, z_m, u_m, v_m, confidence,
                     observations, first_seen_s, last_seen_s, first_vehicle, thumbnail, thumbnail_width_px,
                     thumbnail_height_px, thumbnail_confidence, extent_m)
  VALUES ('m4/R01-P01/HOT_SPOT/1', 'm4', 'HOT_SPOT', 1, 1, 1, 2, 3, 0.5, 1, 0.9, 3, 10, 12, 'uav1',
          X'FFD8FFE000FFD9', 64, 64, 0.9, 0.2);
INSERT INTO pending_sightings VALUES ('m4/R01-P02/HOT_SPOT/1', 'm4', 'HOT_SPOT', 1, 2, 'uav1', 9, 11, 2, 2, 3,
                                      0.4, 1.2, 0.1, 0.7);
)sql");
  EXPECT_THAT([&] { ReportStore store(db(), OpenMode::read_only); },
              ThrowsMessage<std::runtime_error>(HasSubstr("schema version 4 needs migrating to " + std::to_string(kSchemaVersion))));

  ReportStore store(db());
  EXPECT_EQ(store.schema_version(), kSchemaVersion);
  const auto old = store.reports("m4");
  ASSERT_EQ(old.size(), 1u);
  EXPECT_FALSE(old[0].delta_t_c) << "not measured before version 5";
  ASSERT_TRUE(old[0].thumbnail);
  EXPECT_EQ(old[0].thumbnail->jpeg.size(), 7u);
  EXPECT_FALSE(old[0].thumbnail->box);
  EXPECT_FALSE(old[0].thumbnail->thermal);
  EXPECT_EQ(old[0].extent_m, 0.2);
  ASSERT_EQ(store.pending_sightings("m4").size(), 1u);
  EXPECT_FALSE(store.pending_sightings("m4")[0].delta_t_c);

  auto update = old[0];
  update.observations = 1;
  update.delta_t_c = 14.5;
  update.thumbnail.reset();
  store.upsert_report(update);
  EXPECT_EQ(store.report(update.id)->delta_t_c, 14.5);
  EXPECT_EQ(store.report(update.id)->observations, 4);
  const PendingSighting pending{.report_id = "m4/R01-P03/HOT_SPOT/1",
                                .mission_id = "m4",
                                .anomaly_class = AnomalyClass::hot_spot,
                                .panel = {1, 3},
                                .vehicle_id = "uav1",
                                .frame_seq = 10,
                                .stamp_s = 12.0,
                                .position = {3.0, 2.0, 3.0},
                                .panel_uv = {0.4, 1.2},
                                .extent_m = 0.1,
                                .confidence = 0.7,
                                .delta_t_c = 8.75};
  store.add_pending_sightings(std::span(&pending, 1));
  const auto back = store.pending_sightings("m4");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].report_id, pending.report_id);
  EXPECT_EQ(back[1].delta_t_c, 8.75);
  EXPECT_EQ(ReportStore(db(), OpenMode::read_only).schema_version(), kSchemaVersion);
}

TEST_F(StoreTest, AVersion5FileOpensWithFootprintsUnknownAndKeepsTheUnionOfThoseUpsertedFromThenOn) {
  std::string sql;
  for (const Migration& m : migrations()) {
    if (m.version <= 5) sql += m.sql;
  }
  raw_sql(db(), sql + R"sql(
INSERT INTO schema_version VALUES (1, 'v1', 0), (2, 'v2', 0), (3, 'v3', 0), (4, 'v4', 0), (5, 'v5', 0);
INSERT INTO missions (mission_id, name, field_name, state) VALUES ('m5', 'old', 'demo', 'running');
INSERT INTO reports (report_id, mission_id, class, panel_row, panel_index, x_m, y_m, z_m, u_m, v_m, confidence,
                     observations, first_seen_s, last_seen_s, first_vehicle, extent_m)
  VALUES ('m5/R01-P01/SOILING/1', 'm5', 'SOILING', 1, 1, 1, 2, 3, 0.5, 1, 0.9, 3, 10, 12, 'uav1', 0.3);
INSERT INTO pending_sightings (report_id, mission_id, class, panel_row, panel_index, vehicle_id, frame_seq, stamp_s,
                               x_m, y_m, z_m, u_m, v_m, extent_m, confidence)
  VALUES ('m5/R01-P02/SOILING/1', 'm5', 'SOILING', 1, 2, 'uav1', 9, 11, 2, 2, 3, 0.4, 1.2, 0.1, 0.7);
)sql");
  ReportStore store(db());
  EXPECT_EQ(store.schema_version(), kSchemaVersion);
  const auto old = store.reports("m5");
  ASSERT_EQ(old.size(), 1u);
  EXPECT_TRUE(old[0].footprint.isEmpty()) << "not kept before version 6";
  ASSERT_EQ(store.pending_sightings("m5").size(), 1u);
  EXPECT_TRUE(store.pending_sightings("m5")[0].footprint.isEmpty());

  auto update = old[0];
  update.observations = 1;
  update.footprint = Eigen::AlignedBox2d(Eigen::Vector2d(0.4, 0.8), Eigen::Vector2d(0.6, 1.1));
  store.upsert_report(update);
  EXPECT_TRUE(store.report(update.id)->footprint.isApprox(update.footprint)) << "an unknown one takes the known";
  update.footprint = Eigen::AlignedBox2d(Eigen::Vector2d(0.5, 0.7), Eigen::Vector2d(0.55, 1.0));
  store.upsert_report(update);
  const Eigen::AlignedBox2d both(Eigen::Vector2d(0.4, 0.7), Eigen::Vector2d(0.6, 1.1));
  EXPECT_TRUE(store.report(update.id)->footprint.isApprox(both)) << "the union";
  update.footprint = {};
  store.upsert_report(update);
  EXPECT_TRUE(store.report(update.id)->footprint.isApprox(both)) << "an unknown one changes nothing";

  PendingSighting pending = store.pending_sightings("m5")[0];
  pending.frame_seq = 10;
  pending.footprint = Eigen::AlignedBox2d(Eigen::Vector2d(0.35, 1.15), Eigen::Vector2d(0.45, 1.25));
  store.add_pending_sightings(std::span(&pending, 1));
  const auto back = store.pending_sightings("m5");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_TRUE(back[1].footprint.isApprox(pending.footprint));
  pending.frame_seq = 11;
  pending.footprint.min().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT([&] { store.add_pending_sightings(std::span(&pending, 1)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("footprint is not finite")));
}

TEST_F(StoreTest, APendingSightingWithAnUnknownMissionOrABadValueIsRefused) {
  ReportStore store(db());
  PendingSighting s{.report_id = "nowhere/R01-P01/CRACK/1",
                    .mission_id = "nowhere",
                    .anomaly_class = AnomalyClass::crack,
                    .panel = {1, 1},
                    .vehicle_id = "uav1",
                    .frame_seq = 1,
                    .stamp_s = 1.0,
                    .position = {0.0, 0.0, 0.0},
                    .panel_uv = {0.5, 1.0},
                    .extent_m = 0.3,
                    .confidence = 0.5};
  EXPECT_THAT([&] { store.add_pending_sightings(std::span(&s, 1)); },
              ThrowsMessage<std::runtime_error>(HasSubstr("pending sighting of report 'nowhere/R01-P01/CRACK/1'")));
  store.record_mission({.id = "nowhere", .name = "n", .field_name = "f"});
  s.extent_m = -1.0;
  EXPECT_THAT([&] { store.add_pending_sightings(std::span(&s, 1)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("extent -1 m")));
  EXPECT_TRUE(store.pending_sightings("nowhere").empty());
}

TEST_F(StoreTest, UnwritableFolderIsNamed) {
  // Root ignores permission bits, so for root the unwritable folder is /proc.
  std::filesystem::path folder = dir_ / "locked";
  if (::geteuid() == 0) {
    folder = "/proc";
  } else {
    std::filesystem::create_directory(folder);
    std::filesystem::permissions(folder, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  }
  const auto file = folder / "station.db";
  EXPECT_THAT([&] { ReportStore store(file); },
              ThrowsMessage<std::runtime_error>(AllOf(HasSubstr(file.string()), HasSubstr("unable to open"))));
  std::filesystem::permissions(dir_, std::filesystem::perms::owner_all);
}

TEST_F(StoreTest, MissingFileOpenedReadOnlyIsNamed) {
  EXPECT_THAT([&] { ReportStore store(db(), OpenMode::read_only); },
              ThrowsMessage<std::runtime_error>(HasSubstr(db().string())));
  EXPECT_FALSE(std::filesystem::exists(db()));
}

TEST_F(StoreTest, FailedTransactionLeavesEarlierDataIntact) {
  ReportStore store(db());
  store.record_mission(mission("m1"));
  const auto kept = report("kept", "m1", AnomalyClass::crack, {1, 1});
  store.upsert_report(kept);
  try {
    auto batch = store.transaction();
    store.upsert_report(report("new", "m1", AnomalyClass::crack, {1, 2}));
    store.upsert_report(report("orphan", "no-such-mission", AnomalyClass::crack, {1, 3}));
    batch.commit();
    ADD_FAILURE() << "a report of an unknown mission was stored";
  } catch (const std::runtime_error& e) {
    // Names the operation, the file and sqlite's reason.
    EXPECT_THAT(e.what(), HasSubstr("upsert report 'orphan' of mission 'no-such-mission'"));
    EXPECT_THAT(e.what(), HasSubstr(db().string()));
    EXPECT_THAT(e.what(), HasSubstr("FOREIGN KEY constraint failed"));
  }
  ASSERT_EQ(store.reports("m1").size(), 1u);
  expect_same(store.reports("m1")[0], kept);
  // The store takes writes again after the rollback, and the file agrees after a reopen.
  store.upsert_report(report("later", "m1", AnomalyClass::bird, {1, 4}));
  EXPECT_EQ(ReportStore(db(), OpenMode::read_only).reports("m1").size(), 2u);
}

TEST_F(StoreTest, BadValuesAreNamed) {
  ReportStore store(db());
  store.record_mission(mission("m1"));
  auto nan_position = report("r-nan", "m1", AnomalyClass::crack, {1, 1});
  nan_position.position.x() = std::numeric_limits<double>::quiet_NaN();
  auto overconfident = report("r-conf", "m1", AnomalyClass::crack, {1, 1});
  overconfident.confidence = 1.5;
  auto not_jpeg = report("r-png", "m1", AnomalyClass::crack, {1, 1});
  not_jpeg.thumbnail = Thumbnail{{0x89, 'P', 'N', 'G'}, 10, 10, 0.5};
  EXPECT_THAT([&] { store.upsert_report(nan_position); },
              ThrowsMessage<std::invalid_argument>(AllOf(HasSubstr("report 'r-nan'"), HasSubstr("not finite"))));
  EXPECT_THAT([&] { store.upsert_report(overconfident); },
              ThrowsMessage<std::invalid_argument>(AllOf(HasSubstr("report 'r-conf'"), HasSubstr("confidence 1.5"))));
  EXPECT_THAT([&] { store.upsert_report(not_jpeg); },
              ThrowsMessage<std::invalid_argument>(AllOf(HasSubstr("report 'r-png'"), HasSubstr("not a JPEG"))));
  const std::vector<PanelSighting> bad_gsd{{{1, 1}, 1.0, 0.03}, {{1, 2}, 1.0, -0.01}};
  EXPECT_THAT([&] { store.mark_panels_seen("m1", bad_gsd); },
              ThrowsMessage<std::invalid_argument>(AllOf(HasSubstr("panel R01-P02"), HasSubstr("-0.01 m/px"))));
  EXPECT_TRUE(store.reports("m1").empty());
  EXPECT_TRUE(store.panels_seen("m1").empty());
}

}  // namespace
}  // namespace sunfleet::report_store
