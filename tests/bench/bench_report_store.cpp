// Report store inserts: the store's batched writes (one Transaction per batch of upserts)
// against a plain SQLite loop that commits every insert, in the same run, on the same schema,
// file system and pragmas (WAL, synchronous NORMAL, foreign keys), with the same rows. The
// argument is the thumbnail size, bytes: 0 shows what a commit costs, 2048 (a 64×48 JPEG) the
// rows the station really writes, where moving the bytes and WAL checkpoints weigh in too.
// Prints both rates and their ratio for each size at the end.
//
// Thermal crops: the rows the station writes since schema 5 (a 2048 B visible JPEG, the detector's
// box and a lossless thermal PNG of the same crop) against the same rows without box and thermal
// crop (what it wrote before, the baseline), batched; and the summary page of a 200-finding mission
// with them (each thermal crop decoded and coloured, both crops inline) against the page without.
// Prints both ratios.

#include <benchmark/benchmark.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sunfleet/field/generate.hpp"
#include "sunfleet/report_store/export.hpp"
#include "sunfleet/report_store/report_store.hpp"

namespace {

namespace rs = sunfleet::report_store;

constexpr int kBatch = 1000;

/// A store file with the benchmark's mission in a fresh folder, removed with it.
class TempStore {
 public:
  TempStore() {
    std::string pattern = (std::filesystem::temp_directory_path() / "sunfleet_bench_report_store_XXXXXX").string();
    if (!::mkdtemp(pattern.data())) throw std::runtime_error("cannot create a folder like " + pattern);
    dir_ = pattern;
    rs::ReportStore store(file());
    store.record_mission({.id = "bench", .name = "bench", .field_name = "bench"});
  }
  TempStore(const TempStore&) = delete;
  TempStore& operator=(const TempStore&) = delete;
  ~TempStore() { std::filesystem::remove_all(dir_); }
  std::filesystem::path file() const { return dir_ / "station.db"; }

 private:
  std::filesystem::path dir_;
};

/// `size` bytes that pass for a JPEG; none for size 0.
std::optional<std::vector<std::uint8_t>> thumbnail_jpeg(std::int64_t size) {
  if (size == 0) return std::nullopt;
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size), 0x5A);
  bytes[0] = 0xFF;
  bytes[1] = 0xD8;
  bytes[2] = 0xFF;
  return bytes;
}

/// Report i of a 5000-row field of 50 panels a row.
rs::Report bench_report(std::int64_t i, const std::optional<std::vector<std::uint8_t>>& jpeg) {
  const int panel = static_cast<int>(i % 50) + 1;
  const int row = static_cast<int>(i / 50 % 5000) + 1;
  std::string id = "r";  // not "r" + to_string(i): GCC 12 gives a false -Wrestrict warning
  id += std::to_string(i);
  return {.id = std::move(id),
          .mission_id = "bench",
          .anomaly_class = rs::kAnomalyClasses[static_cast<std::size_t>(i) % rs::kAnomalyClasses.size()],
          .panel = {row, panel},
          .position = {1.02 * panel, 5.0 * row, 1.0},
          .panel_uv = {0.5, 1.0},
          .confidence = 0.9,
          .observations = 3,
          .first_seen_s = 0.1 * static_cast<double>(i),
          .last_seen_s = 0.1 * static_cast<double>(i) + 0.4,
          .first_vehicle = "drone-1",
          .thumbnail = jpeg ? std::optional(rs::Thumbnail{*jpeg, 64, 48, 0.9}) : std::nullopt};
}

/// One report of `make(i)` per benchmark iteration, committed kBatch at a time.
template <class Make>
void insert_batched(benchmark::State& state, rs::ReportStore& store, const Make& make) {
  std::int64_t i = 0;
  std::optional<rs::Transaction> batch(store.transaction());
  for (auto _ : state) {
    store.upsert_report(make(i++));
    if (i % kBatch == 0) {
      batch->commit();
      batch.reset();
      batch.emplace(store.transaction());
    }
  }
  batch->commit();
  state.SetItemsProcessed(state.iterations());
}

void BM_StoreBatched(benchmark::State& state) {
  const TempStore temp;
  rs::ReportStore store(temp.file());
  const auto jpeg = thumbnail_jpeg(state.range(0));
  insert_batched(state, store, [&](std::int64_t i) { return bench_report(i, jpeg); });
}
BENCHMARK(BM_StoreBatched)->Arg(0)->Arg(2048)->UseRealTime();

/// The store's API with no Transaction: each upsert its own commit.
void BM_StoreAutocommit(benchmark::State& state) {
  const TempStore temp;
  rs::ReportStore store(temp.file());
  const auto jpeg = thumbnail_jpeg(state.range(0));
  std::int64_t i = 0;
  for (auto _ : state) store.upsert_report(bench_report(i++, jpeg));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_StoreAutocommit)->Arg(0)->Arg(2048)->UseRealTime();

void check(int rc, sqlite3* db) {
  if (rc != SQLITE_OK && rc != SQLITE_DONE) throw std::runtime_error(sqlite3_errmsg(db));
}

/// The baseline: one prepared INSERT, stepped once per report, sqlite committing each.
void BM_RawSqliteAutocommit(benchmark::State& state) {
  const TempStore temp;
  sqlite3* db = nullptr;
  check(sqlite3_open(temp.file().c_str(), &db), db);
  check(sqlite3_exec(db, "PRAGMA journal_mode = WAL; PRAGMA synchronous = NORMAL; PRAGMA foreign_keys = ON", nullptr,
                     nullptr, nullptr),
        db);
  sqlite3_stmt* insert = nullptr;
  check(sqlite3_prepare_v2(db,
                           "INSERT INTO reports (report_id, mission_id, class, panel_row, panel_index, x_m, y_m, z_m, "
                           "u_m, v_m, confidence, observations, first_seen_s, last_seen_s, first_vehicle, thumbnail, "
                           "thumbnail_width_px, thumbnail_height_px, thumbnail_confidence) "
                           "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                           -1, &insert, nullptr),
        db);
  const auto jpeg = thumbnail_jpeg(state.range(0));
  std::int64_t i = 0;
  for (auto _ : state) {
    const rs::Report r = bench_report(i++, jpeg);
    const std::string cls(sunfleet::field::to_string(r.anomaly_class));
    sqlite3_bind_text(insert, 1, r.id.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(insert, 2, r.mission_id.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(insert, 3, cls.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_int(insert, 4, r.panel.row);
    sqlite3_bind_int(insert, 5, r.panel.index);
    sqlite3_bind_double(insert, 6, r.position.x());
    sqlite3_bind_double(insert, 7, r.position.y());
    sqlite3_bind_double(insert, 8, r.position.z());
    sqlite3_bind_double(insert, 9, r.panel_uv.x());
    sqlite3_bind_double(insert, 10, r.panel_uv.y());
    sqlite3_bind_double(insert, 11, r.confidence);
    sqlite3_bind_int(insert, 12, r.observations);
    sqlite3_bind_double(insert, 13, r.first_seen_s);
    sqlite3_bind_double(insert, 14, r.last_seen_s);
    sqlite3_bind_text(insert, 15, r.first_vehicle.c_str(), -1, SQLITE_TRANSIENT);
    if (const auto& t = r.thumbnail) {
      sqlite3_bind_blob(insert, 16, t->jpeg.data(), static_cast<int>(t->jpeg.size()), SQLITE_TRANSIENT);
      sqlite3_bind_int(insert, 17, t->width_px);
      sqlite3_bind_int(insert, 18, t->height_px);
      sqlite3_bind_double(insert, 19, t->confidence);
    } else {
      for (int column = 16; column <= 19; ++column) sqlite3_bind_null(insert, column);
    }
    check(sqlite3_step(insert), db);
    sqlite3_reset(insert);
  }
  sqlite3_finalize(insert);
  sqlite3_close(db);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RawSqliteAutocommit)->Arg(0)->Arg(2048)->UseRealTime();

/// A thermal crop as the station cuts one: 96 px square of a panel at 45 °C on a 0 to 100 °C
/// scale with the renderer's 0.3 °C of noise and a hot cell 15 °C above it, as a fast-deflate PNG
/// (inspection::thumbnail's).
rs::ThermalCrop thermal_crop() {
  cv::Mat crop(96, 96, CV_8UC1);
  cv::randn(crop, 45.0 * 2.55, 0.3 * 2.55);
  cv::circle(crop, {48, 48}, 12, cv::Scalar(60.0 * 2.55), cv::FILLED);
  cv::GaussianBlur(crop, crop, cv::Size(3, 3), 0.8);
  rs::ThermalCrop t{.png = {}, .min_c = 0.0, .max_c = 100.0};
  cv::imencode(".png", crop, t.png, {cv::IMWRITE_PNG_COMPRESSION, 1});
  return t;
}

/// bench_report with a 96 px thumbnail `jpeg`, and with `thermal` (when not null) its box and
/// thermal crop too.
rs::Report thermal_report(std::int64_t i, const std::vector<std::uint8_t>& jpeg, const rs::ThermalCrop* thermal) {
  rs::Report r = bench_report(i, jpeg);
  r.thumbnail->width_px = r.thumbnail->height_px = 96;
  if (thermal) {
    r.thumbnail->box = rs::PixelBox{.x = 24, .y = 24, .width = 48, .height = 48};
    r.thumbnail->thermal = *thermal;
    if (r.anomaly_class == rs::AnomalyClass::hot_spot) r.delta_t_c = 15.0;
  }
  return r;
}

void BM_StoreThermalCrops(benchmark::State& state) {
  const TempStore temp;
  rs::ReportStore store(temp.file());
  const auto jpeg = *thumbnail_jpeg(2048);
  const rs::ThermalCrop crop = thermal_crop();
  const rs::ThermalCrop* thermal = state.range(0) ? &crop : nullptr;
  insert_batched(state, store, [&](std::int64_t i) { return thermal_report(i, jpeg, thermal); });
  if (thermal) state.counters["thermal_png_bytes"] = static_cast<double>(thermal->png.size());
}
BENCHMARK(BM_StoreThermalCrops)->Arg(0)->Arg(1)->UseRealTime();

/// summary.html of a mission with one finding on each of a 10 × 20 field's panels.
void BM_SummaryExport(benchmark::State& state) {
  constexpr int kRows = 10, kPanels = 20;
  const TempStore temp;
  rs::ReportStore store(temp.file());
  const auto field = sunfleet::field::generate(kRows, kPanels, 0, 1).field;
  // A real JPEG: the page does not decode it, but its size is what the page carries.
  cv::Mat visible(96, 96, CV_8UC3);
  cv::randu(visible, 0, 256);
  std::vector<std::uint8_t> jpeg;
  cv::imencode(".jpg", visible, jpeg, {cv::IMWRITE_JPEG_QUALITY, 85});
  const rs::ThermalCrop crop = thermal_crop();
  const rs::ThermalCrop* thermal = state.range(0) ? &crop : nullptr;
  {
    rs::Transaction tx = store.transaction();
    for (int i = 0; i < kRows * kPanels; ++i) {
      rs::Report r = thermal_report(i, jpeg, thermal);
      r.panel = {i / kPanels + 1, i % kPanels + 1};
      store.upsert_report(r);
    }
    tx.commit();
  }
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string html = rs::to_html(rs::summarize(store, "bench"), field);
    bytes = html.size();
    benchmark::DoNotOptimize(html.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["page_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_SummaryExport)->Arg(0)->Arg(1)->UseRealTime()->Unit(benchmark::kMillisecond);

/// The console output, remembering each benchmark's rate by function and thumbnail size.
class RateReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& run : runs) {
      if (const auto it = run.counters.find("items_per_second"); it != run.counters.end())
        rates[{run.run_name.function_name, run.run_name.args}] = it->second.value;
    }
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::pair<std::string, std::string>, double> rates;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RateReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  for (const std::string size : {"0", "2048"}) {
    const auto batched = reporter.rates.find({"BM_StoreBatched", size});
    const auto raw = reporter.rates.find({"BM_RawSqliteAutocommit", size});
    if (batched == reporter.rates.end() || raw == reporter.rates.end()) continue;
    std::cout << "report store, " << size << " B thumbnails: " << batched->second << " reports/s batched (" << kBatch
              << " per transaction), " << raw->second << " reports/s plain SQLite autocommit loop: ratio "
              << batched->second / raw->second << "\n";
  }
  const auto ratio = [&](const std::string& name, const char* what, const char* unit) {
    const auto before = reporter.rates.find({name, "0"});
    const auto after = reporter.rates.find({name, "1"});
    if (before == reporter.rates.end() || after == reporter.rates.end()) return;
    std::cout << what << ": " << after->second << " " << unit << " with thermal crops, " << before->second << " "
              << unit << " without (the baseline): ratio " << after->second / before->second << "\n";
  };
  ratio("BM_StoreThermalCrops", "report inserts, batched", "reports/s");
  ratio("BM_SummaryExport", "summary.html of 200 findings", "pages/s");
  return 0;
}
