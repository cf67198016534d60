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

TEST_F(StoreTest, GarbageFileIsNotADatabase) {
  std::mt19937 rng(7);
  std::ofstream out(db(), std::ios::binary);
  for (int i = 0; i < 8192; ++i) out.put(static_cast<char>(rng()));
  out.close();
  EXPECT_THAT([&] { ReportStore store(db()); },
              ThrowsMessage<std::runtime_error>(AllOf(HasSubstr(db().string()), HasSubstr("not a database"))));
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
              ThrowsMessage<std::runtime_error>(HasSubstr("schema version 1 needs migrating to 2")));

  ReportStore store(db());
  EXPECT_EQ(store.schema_version(), kSchemaVersion);
  ASSERT_TRUE(store.mission("m0"));
  EXPECT_EQ(store.mission("m0")->state, MissionState::completed);
  store.save_plan({"m0", "drone-1", 1, {{"rows", {1}}}});  // the table version 2 added
  EXPECT_EQ(store.latest_plans("m0").size(), 1u);
  EXPECT_EQ(ReportStore(db(), OpenMode::read_only).schema_version(), kSchemaVersion);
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
