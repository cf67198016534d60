#include "sunfleet/report_store/report_store.hpp"

#include <fstream>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "sunfleet/sqlite/schema.hpp"
#include "sunfleet/sqlite/sqlite.hpp"
#include "sunfleet/log/log.hpp"
#include "sunfleet/report_store/schema.hpp"

namespace sunfleet::report_store {
namespace {

using sqlite::Connection;
using sqlite::Query;

constexpr std::string_view kWhat = "a sunfleet report store";
constexpr std::array<std::string_view, 5> kStateNames{"planned", "running", "paused", "completed", "aborted"};

std::int64_t to_ms(WallTime t) { return t.time_since_epoch().count(); }
WallTime from_ms(std::int64_t ms) { return WallTime(std::chrono::milliseconds(ms)); }

std::optional<std::int64_t> to_ms(const std::optional<WallTime>& t) {
  return t ? std::optional(to_ms(*t)) : std::nullopt;
}
std::optional<WallTime> optional_time(const Query& q, int column) {
  return q.is_null(column) ? std::nullopt : std::optional(from_ms(q.integer(column)));
}
std::optional<double> optional_real(const Query& q, int column) {
  return q.is_null(column) ? std::nullopt : std::optional(q.real(column));
}

/// Throws std::invalid_argument "<what>: <problem>" unless `ok`.
void require(bool ok, std::string_view what, std::string_view problem) {
  if (!ok) throw std::invalid_argument(fmt::format("{}: {}", what, problem));
}

void require_unit(double value, std::string_view what, std::string_view name) {
  require(value >= 0.0 && value <= 1.0, what, fmt::format("{} {} is outside [0, 1]", name, value));
}

void require_panel(PanelId panel, std::string_view what) {
  require(panel.row >= 1 && panel.index >= 1, what,
          fmt::format("panel row {} and index {} must both be ≥ 1", panel.row, panel.index));
}

/// Binds a footprint to the four columns from `first` on, NULL when it is empty.
void bind_footprint(Query& q, int first, const Eigen::AlignedBox2d& box) {
  const bool known = !box.isEmpty();
  q.bind(first, known ? std::optional(box.min().x()) : std::nullopt)
      .bind(first + 1, known ? std::optional(box.min().y()) : std::nullopt)
      .bind(first + 2, known ? std::optional(box.max().x()) : std::nullopt)
      .bind(first + 3, known ? std::optional(box.max().y()) : std::nullopt);
}

/// The footprint in the four columns from `first` on; unknown (empty) unless all four are set.
Eigen::AlignedBox2d read_footprint(const Query& q, int first) {
  for (int k = 0; k < 4; ++k) {
    if (q.is_null(first + k)) return {};
  }
  return {Eigen::Vector2d(q.real(first), q.real(first + 1)), Eigen::Vector2d(q.real(first + 2), q.real(first + 3))};
}

void require_footprint(const Eigen::AlignedBox2d& box, std::string_view what) {
  require(box.isEmpty() || (box.min().allFinite() && box.max().allFinite()), what, "footprint is not finite");
}

void require_finite(const Eigen::Vector3d& p, std::string_view what) {
  require(p.allFinite(), what, fmt::format("position ({}, {}, {}) m is not finite", p.x(), p.y(), p.z()));
}

void require_delta_t(const std::optional<double>& delta_t_c, std::string_view what) {
  require(!delta_t_c || (std::isfinite(*delta_t_c) && *delta_t_c >= 0.0), what,
          fmt::format("ΔT {} °C must be finite and ≥ 0", delta_t_c.value_or(0.0)));
}

void check(const Report& r) {
  const std::string what = fmt::format("report '{}'", r.id);
  require(!r.id.empty(), what, fmt::format("empty report id (mission '{}')", r.mission_id));
  require(!r.mission_id.empty(), what, "empty mission id");
  require_panel(r.panel, what);
  require_finite(r.position, what);
  require(r.panel_uv.allFinite(), what, "panel position is not finite");
  require_unit(r.confidence, what, "confidence");
  require(r.observations >= 1, what, fmt::format("observation count {} must be ≥ 1", r.observations));
  require(std::isfinite(r.first_seen_s) && std::isfinite(r.last_seen_s) && r.first_seen_s <= r.last_seen_s, what,
          fmt::format("first seen {} s and last seen {} s must be finite and in order", r.first_seen_s, r.last_seen_s));
  require(!r.first_vehicle.empty(), what, "empty first vehicle id");
  require(r.extent_m >= 0.0 && std::isfinite(r.extent_m), what, fmt::format("extent {} m must be ≥ 0", r.extent_m));
  require_footprint(r.footprint, what);
  if (const auto& t = r.thumbnail) {
    // Every JPEG starts with the SOI marker and a marker segment.
    require(t->jpeg.size() >= 3 && t->jpeg[0] == 0xFF && t->jpeg[1] == 0xD8 && t->jpeg[2] == 0xFF, what,
            fmt::format("thumbnail of {} bytes is not a JPEG", t->jpeg.size()));
    require(t->width_px > 0 && t->height_px > 0, what,
            fmt::format("thumbnail size {}×{} px must be positive", t->width_px, t->height_px));
    require_unit(t->confidence, what, "thumbnail confidence");
    if (const auto& b = t->box) {
      require(b->x >= 0 && b->y >= 0 && b->width > 0 && b->height > 0 && b->x + b->width <= t->width_px &&
                  b->y + b->height <= t->height_px,
              what,
              fmt::format("thumbnail box {}×{} px at ({}, {}) must lie inside the {}×{} px thumbnail", b->width,
                          b->height, b->x, b->y, t->width_px, t->height_px));
    }
    if (const auto& th = t->thermal) {
      // Every PNG starts with its 8-byte signature.
      constexpr std::array<std::uint8_t, 8> kPng{0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
      require(th->png.size() > kPng.size() && std::equal(kPng.begin(), kPng.end(), th->png.begin()), what,
              fmt::format("thermal thumbnail of {} bytes is not a PNG", th->png.size()));
      require(std::isfinite(th->min_c) && std::isfinite(th->max_c) && th->min_c < th->max_c, what,
              fmt::format("thermal thumbnail scale [{}, {}] °C must be finite with min < max", th->min_c, th->max_c));
    }
  }
  require_delta_t(r.delta_t_c, what);
}

void check(const Observation& o) {
  const std::string what =
      fmt::format("observation of report '{}' by '{}' in frame {}", o.report_id, o.vehicle_id, o.frame_seq);
  require(!o.report_id.empty() && !o.vehicle_id.empty(), what, "empty report or vehicle id");
  require(std::isfinite(o.stamp_s), what, "capture time is not finite");
  require_finite(o.position, what);
  require_unit(o.confidence, what, "confidence");
}

void check(const PendingSighting& s) {
  const std::string what =
      fmt::format("pending sighting of report '{}' by '{}' in frame {}", s.report_id, s.vehicle_id, s.frame_seq);
  require(!s.report_id.empty() && !s.mission_id.empty() && !s.vehicle_id.empty(), what,
          "empty report, mission or vehicle id");
  require_panel(s.panel, what);
  require(std::isfinite(s.stamp_s), what, "capture time is not finite");
  require_finite(s.position, what);
  require(s.panel_uv.allFinite(), what, "panel position is not finite");
  require(s.extent_m >= 0.0 && std::isfinite(s.extent_m), what, fmt::format("extent {} m must be ≥ 0", s.extent_m));
  require_footprint(s.footprint, what);
  require_unit(s.confidence, what, "confidence");
  require_delta_t(s.delta_t_c, what);
}

void check(const PanelSighting& s, std::string_view mission_id) {
  const std::string what = fmt::format("sighting of panel {} in mission '{}'", field::to_string(s.panel), mission_id);
  require(!mission_id.empty(), what, "empty mission id");
  require_panel(s.panel, what);
  require(std::isfinite(s.stamp_s), what, "capture time is not finite");
  require(std::isfinite(s.gsd_m_per_px) && s.gsd_m_per_px > 0.0, what,
          fmt::format("ground resolution {} m/px must be positive", s.gsd_m_per_px));
}

void check(const PanelSeen& p) {
  const std::string what = fmt::format("panel {} seen", field::to_string(p.panel));
  require_panel(p.panel, what);
  require(std::isfinite(p.first_seen_s), what, "first capture time is not finite");
  require(std::isfinite(p.best_gsd_m_per_px) && p.best_gsd_m_per_px > 0.0, what,
          fmt::format("ground resolution {} m/px must be positive", p.best_gsd_m_per_px));
  require(p.times_seen >= 1, what, fmt::format("times seen {} must be ≥ 1", p.times_seen));
}

/// `row` as read from `file`, if it passes the checks its writes passed: a value no store write
/// lets in (an infinite position, a confidence of 7) means the file was damaged or written by
/// something else, and a resumed mission must not act on it.
template <class Row>
Row stored(Row row, const std::filesystem::path& file) {
  try {
    check(row);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(fmt::format("{}: the stored {}; the database is damaged or was written by another program",
                                         file.string(), e.what()));
  }
  return row;
}

/// A file damaged on disk (a torn write, bytes overwritten) must not be read as if it were whole:
/// SQLite's quick check reads every page and checks its structure, in time linear in the file.
void check_integrity(Connection& c) {
  auto q = c.query("PRAGMA quick_check(10)", "check the database's integrity");
  std::string problems;
  while (q.step()) {
    const std::string row = q.text(0);
    if (row == "ok") return;
    problems += (problems.empty() ? "" : "; ") + row;
  }
  throw std::runtime_error(fmt::format("{}: the database is damaged (SQLite quick_check: {})", c.path().string(),
                                       problems.empty() ? "no answer" : problems));
}

/// A database holding fewer commits than the count beside it lost its last commits with its
/// write-ahead log. Without the count (a copy of the file alone) there is nothing to compare.
void check_commit_count(Connection& c) {
  std::ifstream in(commit_count_file(c.path()));
  std::int64_t counted = 0;
  if (!(in >> counted)) return;
  auto q = c.query("SELECT commits FROM commit_count WHERE id = 1", "read the count of write transactions");
  const std::int64_t stored = q.step() ? q.integer(0) : 0;
  if (stored < counted) {
    throw std::runtime_error(fmt::format(
        "{}: the database holds {} commits, {} counts {}: its write-ahead log {}-wal was lost or cut short, "
        "and the last {} commits (reports, sightings, panels seen) with it",
        c.path().string(), stored, commit_count_file(c.path()).string(), counted, c.path().string(), counted - stored));
  }
}

std::string select_missions(std::string_view rest) {
  return fmt::format("SELECT mission_id, name, field_name, started_ms, ended_ms, state FROM missions {}", rest);
}

Mission read_mission(const Query& q, const std::filesystem::path& file) {
  const auto state = parse_mission_state(q.text(5));
  if (!state)
    throw std::runtime_error(
        fmt::format("{}: mission '{}' has unknown state '{}'", file.string(), q.text(0), q.text(5)));
  return Mission{.id = q.text(0),
                 .name = q.text(1),
                 .field_name = q.text(2),
                 .started = optional_time(q, 3),
                 .ended = optional_time(q, 4),
                 .state = *state};
}

std::string select_reports(std::string_view where) {
  return fmt::format(
      "SELECT report_id, mission_id, class, panel_row, panel_index, x_m, y_m, z_m, u_m, v_m, confidence, observations, "
      "first_seen_s, last_seen_s, first_vehicle, thumbnail, thumbnail_width_px, thumbnail_height_px, "
      "thumbnail_confidence, extent_m, delta_t_c, thumbnail_box_x, thumbnail_box_y, thumbnail_box_width, "
      "thumbnail_box_height, thermal_thumbnail, thermal_min_c, thermal_max_c, footprint_u_min, footprint_v_min, "
      "footprint_u_max, footprint_v_max FROM reports WHERE {}",
      where);
}

AnomalyClass parse_class(const std::string& name, const std::filesystem::path& file) {
  const auto c = field::parse_anomaly_class(name);
  if (!c) throw std::runtime_error(fmt::format("{}: unknown anomaly class '{}' in table reports", file.string(), name));
  return *c;
}

Report read_report(const Query& q, const std::filesystem::path& file) {
  Report r;
  r.id = q.text(0);
  r.mission_id = q.text(1);
  r.anomaly_class = parse_class(q.text(2), file);
  r.panel = {static_cast<int>(q.integer(3)), static_cast<int>(q.integer(4))};
  r.position = {q.real(5), q.real(6), q.real(7)};
  r.panel_uv = {q.real(8), q.real(9)};
  r.confidence = q.real(10);
  r.observations = static_cast<int>(q.integer(11));
  r.first_seen_s = q.real(12);
  r.last_seen_s = q.real(13);
  r.first_vehicle = q.text(14);
  if (!q.is_null(15)) {
    r.thumbnail = Thumbnail{.jpeg = q.blob(15),
                            .width_px = static_cast<int>(q.integer(16)),
                            .height_px = static_cast<int>(q.integer(17)),
                            .confidence = q.real(18)};
    if (!q.is_null(21))
      r.thumbnail->box = PixelBox{.x = static_cast<int>(q.integer(21)),
                                  .y = static_cast<int>(q.integer(22)),
                                  .width = static_cast<int>(q.integer(23)),
                                  .height = static_cast<int>(q.integer(24))};
    if (!q.is_null(25)) r.thumbnail->thermal = ThermalCrop{.png = q.blob(25), .min_c = q.real(26), .max_c = q.real(27)};
  }
  r.extent_m = q.real(19);
  r.delta_t_c = optional_real(q, 20);
  r.footprint = read_footprint(q, 28);
  return stored(std::move(r), file);
}

std::string describe(const Report& r) {
  return fmt::format("mission '{}', class {}, panel {}", r.mission_id, field::to_string(r.anomaly_class),
                     field::to_string(r.panel));
}

// Positions merge as observation-weighted means; the thumbnail, with its box and thermal crop, goes
// only to a strictly more confident one (a NULL new confidence compares as not greater). ΔT is the
// larger one, a NULL being none (SQL's max() of a NULL is NULL). SET expressions all see
// the stored row's old values, so order does not matter. The WHERE keeps a report id from
// moving to another mission, class or panel: such an upsert changes no row.
constexpr std::string_view kUpsertInsert = R"sql(
INSERT INTO reports (report_id, mission_id, class, panel_row, panel_index, x_m, y_m, z_m, u_m, v_m,
                     confidence, observations, first_seen_s, last_seen_s, first_vehicle,
                     thumbnail, thumbnail_width_px, thumbnail_height_px, thumbnail_confidence, extent_m,
                     delta_t_c, thumbnail_box_x, thumbnail_box_y, thumbnail_box_width, thumbnail_box_height,
                     thermal_thumbnail, thermal_min_c, thermal_max_c,
                     footprint_u_min, footprint_v_min, footprint_u_max, footprint_v_max)
VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20,
        ?21, ?22, ?23, ?24, ?25, ?26, ?27, ?28, ?29, ?30, ?31, ?32)
ON CONFLICT (report_id) DO UPDATE SET
)sql";

/// Merged as means weighted by the observations on each side.
constexpr std::array<std::string_view, 5> kMeanColumns{"x_m", "y_m", "z_m", "u_m", "v_m"};
/// The thumbnail's columns: replaced together, and only by a surer thumbnail.
constexpr std::array<std::string_view, 11> kThumbnailColumns{
    "thumbnail",           "thumbnail_width_px", "thumbnail_height_px", "thumbnail_box_x",
    "thumbnail_box_y",     "thumbnail_box_width", "thumbnail_box_height", "thermal_thumbnail",
    "thermal_min_c",       "thermal_max_c",       "thumbnail_confidence"};

const std::string& upsert_report_sql() {
  static const std::string sql = [] {
    std::string set;
    for (const std::string_view c : kMeanColumns)
      set += fmt::format("  {0} = ({0} * observations + excluded.{0} * excluded.observations) / (observations + "
                         "excluded.observations),\n",
                         c);
    set += R"sql(  confidence = max(confidence, excluded.confidence),
  observations = observations + excluded.observations,
  first_vehicle = iif(excluded.first_seen_s < first_seen_s, excluded.first_vehicle, first_vehicle),
  first_seen_s = min(first_seen_s, excluded.first_seen_s),
  last_seen_s = max(last_seen_s, excluded.last_seen_s),
  extent_m = max(extent_m, excluded.extent_m),
  delta_t_c = max(coalesce(delta_t_c, excluded.delta_t_c), coalesce(excluded.delta_t_c, delta_t_c)))sql";
    // The footprints' union, a NULL (unknown) side taking the other's.
    for (const auto& [column, merge] : std::array<std::pair<std::string_view, std::string_view>, 4>{
             {{"footprint_u_min", "min"}, {"footprint_v_min", "min"}, {"footprint_u_max", "max"}, {"footprint_v_max", "max"}}})
      set += fmt::format(",\n  {0} = {1}(coalesce({0}, excluded.{0}), coalesce(excluded.{0}, {0}))", column, merge);
    for (const std::string_view c : kThumbnailColumns)
      set += fmt::format(",\n  {0} = iif(excluded.thumbnail_confidence > coalesce(thumbnail_confidence, -1), excluded.{0}, {0})",
                         c);
    return std::string(kUpsertInsert) + set + R"sql(
WHERE mission_id = excluded.mission_id AND class = excluded.class
  AND panel_row = excluded.panel_row AND panel_index = excluded.panel_index
)sql";
  }();
  return sql;
}

}  // namespace

std::string_view to_string(MissionState state) { return kStateNames.at(static_cast<std::size_t>(state)); }

std::optional<MissionState> parse_mission_state(std::string_view name) {
  for (std::size_t i = 0; i < kStateNames.size(); ++i)
    if (kStateNames[i] == name) return static_cast<MissionState>(i);
  return std::nullopt;
}

// --- Transaction ------------------------------------------------------------------------

Transaction::Transaction(sqlite::Connection& connection, bool nested) : connection_(&connection), nested_(nested) {
  connection.exec(nested ? "SAVEPOINT sunfleet_write" : "BEGIN IMMEDIATE", "start a write transaction");
}

Transaction::Transaction(Transaction&& other) noexcept
    : connection_(std::exchange(other.connection_, nullptr)), nested_(other.nested_) {}

Transaction::~Transaction() {
  // sqlite rolls a transaction back by itself on some errors (a full disk, an I/O error);
  // then there is nothing left to undo.
  if (!connection_ || !connection_->in_transaction()) return;
  try {
    connection_->exec(nested_ ? "ROLLBACK TO sunfleet_write; RELEASE sunfleet_write" : "ROLLBACK",
                      "roll back a write transaction");
  } catch (const std::exception& e) {
    log::get("report_store")->error("{}", e.what());
  }
}

std::filesystem::path commit_count_file(const std::filesystem::path& store) { return store.string() + ".commits"; }

void Transaction::commit() {
  if (!connection_) throw std::logic_error("report store transaction committed twice");
  if (nested_) {
    connection_->exec("RELEASE sunfleet_write", "commit a write transaction");
    connection_ = nullptr;
    return;
  }
  std::int64_t commits = 0;
  {
    // Stepped to its end and reset before COMMIT, which a statement still running would block.
    auto count = connection_->query("UPDATE commit_count SET commits = commits + 1 RETURNING commits",
                                    "count a write transaction");
    if (count.step()) commits = count.integer(0);
    while (count.step()) {
    }
  }
  connection_->exec("COMMIT", "commit a write transaction");
  const std::filesystem::path file = commit_count_file(connection_->path());
  connection_ = nullptr;
  // Written whole under another name, then renamed over the old one: a crash leaves one of the two.
  const std::filesystem::path part = file.string() + ".part";
  std::ofstream(part, std::ios::trunc) << commits << '\n';
  std::error_code error;
  std::filesystem::rename(part, file, error);
  if (error) {
    log::get("report_store")
        ->error("{}: commit {} is stored but could not be counted beside the file: {}", file.string(), commits,
                error.message());
  }
}

// --- ReportStore ------------------------------------------------------------------------

ReportStore::ReportStore(const std::filesystem::path& file, OpenMode mode)
    : connection_(std::make_unique<Connection>(file, mode == OpenMode::read_only, "the report store")) {
  Connection& c = *connection_;
  check_integrity(c);
  schema_version_ = sqlite::stored_version(c, kWhat);
  sqlite::refuse_newer(schema_version_, kSchemaVersion, file);
  if (mode == OpenMode::read_only) {
    if (schema_version_ < kSchemaVersion)
      throw std::runtime_error(fmt::format("{}: schema version {} needs migrating to {}; open it read-write once",
                                           file.string(), schema_version_, kSchemaVersion));
    check_commit_count(c);
    return;
  }
  sqlite::use_wal(c);
  if (schema_version_ != kSchemaVersion) {
    const int from = sqlite::migrate(c, migrations(), kWhat);
    if (from > 0)
      log::get("report_store")
          ->info("{}: migrated the schema from version {} to {}", file.string(), from, kSchemaVersion);
    schema_version_ = kSchemaVersion;
  }
  check_commit_count(c);
}

ReportStore::ReportStore(ReportStore&&) noexcept = default;
ReportStore& ReportStore::operator=(ReportStore&&) noexcept = default;
ReportStore::~ReportStore() = default;

const std::filesystem::path& ReportStore::path() const { return connection_->path(); }

int ReportStore::schema_version() const { return schema_version_; }

Transaction ReportStore::transaction() { return Transaction(*connection_, false); }

Transaction ReportStore::atomic() { return Transaction(*connection_, true); }

void ReportStore::record_mission(const Mission& m) {
  require(!m.id.empty(), fmt::format("mission '{}'", m.name), "empty mission id");
  connection_
      ->query(R"sql(
INSERT INTO missions (mission_id, name, field_name, started_ms, ended_ms, state) VALUES (?1, ?2, ?3, ?4, ?5, ?6)
ON CONFLICT (mission_id) DO UPDATE SET name = excluded.name, field_name = excluded.field_name,
  started_ms = excluded.started_ms, ended_ms = excluded.ended_ms, state = excluded.state
)sql",
              fmt::format("record mission '{}'", m.id))
      .bind(1, m.id)
      .bind(2, m.name)
      .bind(3, m.field_name)
      .bind(4, to_ms(m.started))
      .bind(5, to_ms(m.ended))
      .bind(6, to_string(m.state))
      .run();
}

std::optional<Mission> ReportStore::mission(std::string_view mission_id) const {
  auto q = connection_->query(select_missions("WHERE mission_id = ?1"), fmt::format("read mission '{}'", mission_id));
  q.bind(1, mission_id);
  if (!q.step()) return std::nullopt;
  return read_mission(q, path());
}

std::vector<Mission> ReportStore::missions() const {
  auto q = connection_->query(select_missions("ORDER BY started_ms IS NULL, started_ms, mission_id"), "list missions");
  std::vector<Mission> out;
  while (q.step()) out.push_back(read_mission(q, path()));
  return out;
}

void ReportStore::record_vehicle(std::string_view vehicle_id, WallTime seen) {
  require(!vehicle_id.empty(), "vehicle", "empty vehicle id");
  connection_
      ->query(R"sql(
INSERT INTO vehicles (vehicle_id, first_seen_ms, last_seen_ms) VALUES (?1, ?2, ?2)
ON CONFLICT (vehicle_id) DO UPDATE SET first_seen_ms = min(first_seen_ms, excluded.first_seen_ms),
  last_seen_ms = max(last_seen_ms, excluded.last_seen_ms)
)sql",
              fmt::format("record vehicle '{}'", vehicle_id))
      .bind(1, vehicle_id)
      .bind(2, to_ms(seen))
      .run();
}

std::vector<Vehicle> ReportStore::vehicles() const {
  auto q = connection_->query("SELECT vehicle_id, first_seen_ms, last_seen_ms FROM vehicles ORDER BY vehicle_id",
                              "list vehicles");
  std::vector<Vehicle> out;
  while (q.step()) out.push_back({q.text(0), from_ms(q.integer(1)), from_ms(q.integer(2))});
  return out;
}

void ReportStore::upsert_report(const Report& r) {
  check(r);
  const std::span<const std::uint8_t> no_jpeg;
  const auto& t = r.thumbnail;
  auto q = connection_->query(upsert_report_sql(), fmt::format("upsert report '{}' of mission '{}'", r.id, r.mission_id));
  q.bind(1, r.id)
      .bind(2, r.mission_id)
      .bind(3, field::to_string(r.anomaly_class))
      .bind(4, r.panel.row)
      .bind(5, r.panel.index)
      .bind(6, r.position.x())
      .bind(7, r.position.y())
      .bind(8, r.position.z())
      .bind(9, r.panel_uv.x())
      .bind(10, r.panel_uv.y())
      .bind(11, r.confidence)
      .bind(12, r.observations)
      .bind(13, r.first_seen_s)
      .bind(14, r.last_seen_s)
      .bind(15, r.first_vehicle);
  if (t) {
    q.bind(16, std::span<const std::uint8_t>(t->jpeg))
        .bind(17, t->width_px)
        .bind(18, t->height_px)
        .bind(19, t->confidence);
  } else {
    q.bind_null(16).bind_null(17).bind_null(18).bind_null(19);
  }
  q.bind(20, r.extent_m).bind(21, r.delta_t_c);
  const std::optional<PixelBox> box = t ? t->box : std::nullopt;
  q.bind(22, box ? std::optional(box->x) : std::nullopt)
      .bind(23, box ? std::optional(box->y) : std::nullopt)
      .bind(24, box ? std::optional(box->width) : std::nullopt)
      .bind(25, box ? std::optional(box->height) : std::nullopt);
  if (t && t->thermal) {
    q.bind(26, std::span<const std::uint8_t>(t->thermal->png)).bind(27, t->thermal->min_c).bind(28, t->thermal->max_c);
  } else {
    q.bind_null(26).bind_null(27).bind_null(28);
  }
  bind_footprint(q, 29, r.footprint);
  q.run();
  if (connection_->changes() == 0) {
    const auto stored = report(r.id);
    throw std::invalid_argument(fmt::format("report '{}' is stored for {}; the update is for {}", r.id,
                                            stored ? describe(*stored) : "another report", describe(r)));
  }
}

std::optional<Report> ReportStore::report(std::string_view report_id) const {
  auto q = connection_->query(select_reports("report_id = ?1"), fmt::format("read report '{}'", report_id));
  q.bind(1, report_id);
  if (!q.step()) return std::nullopt;
  return read_report(q, path());
}

std::vector<Report> ReportStore::reports(std::string_view mission_id, const ReportFilter& filter) const {
  auto q = connection_->query(
      select_reports("mission_id = ?1 AND (?2 IS NULL OR class = ?2) AND (?3 IS NULL OR panel_row = ?3) "
                     "ORDER BY panel_row, panel_index, report_id"),
      fmt::format("read the reports of mission '{}'", mission_id));
  q.bind(1, mission_id);
  if (filter.anomaly_class)
    q.bind(2, field::to_string(*filter.anomaly_class));
  else
    q.bind_null(2);
  q.bind(3, filter.row);
  std::vector<Report> out;
  while (q.step()) out.push_back(read_report(q, path()));
  return out;
}

ClassCounts ReportStore::counts_by_class(std::string_view mission_id) const {
  ClassCounts counts;
  for (AnomalyClass c : kAnomalyClasses) counts[c] = 0;
  auto q = connection_->query("SELECT class, count(*) FROM reports WHERE mission_id = ?1 GROUP BY class",
                              fmt::format("count the reports of mission '{}'", mission_id));
  q.bind(1, mission_id);
  while (q.step()) counts[parse_class(q.text(0), path())] = static_cast<int>(q.integer(1));
  return counts;
}

void ReportStore::add_observations(std::span<const Observation> observations) {
  for (const auto& o : observations) check(o);
  auto write = atomic();
  for (const auto& o : observations) {
    connection_
        ->query(R"sql(
INSERT INTO observations (report_id, vehicle_id, frame_seq, stamp_s, x_m, y_m, z_m, confidence)
VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)
)sql",
                fmt::format("add the observation of report '{}' by '{}' in frame {}", o.report_id, o.vehicle_id,
                            o.frame_seq))
        .bind(1, o.report_id)
        .bind(2, o.vehicle_id)
        .bind(3, static_cast<std::int64_t>(o.frame_seq))
        .bind(4, o.stamp_s)
        .bind(5, o.position.x())
        .bind(6, o.position.y())
        .bind(7, o.position.z())
        .bind(8, o.confidence)
        .run();
  }
  write.commit();
}

std::vector<Observation> ReportStore::observations(std::string_view report_id) const {
  auto q = connection_->query(
      "SELECT report_id, vehicle_id, frame_seq, stamp_s, x_m, y_m, z_m, confidence FROM observations "
      "WHERE report_id = ?1 ORDER BY stamp_s, vehicle_id, frame_seq",
      fmt::format("read the observations of report '{}'", report_id));
  q.bind(1, report_id);
  std::vector<Observation> out;
  while (q.step())
    out.push_back(stored(Observation{.report_id = q.text(0),
                                     .vehicle_id = q.text(1),
                                     .frame_seq = static_cast<std::uint64_t>(q.integer(2)),
                                     .stamp_s = q.real(3),
                                     .position = {q.real(4), q.real(5), q.real(6)},
                                     .confidence = q.real(7)},
                         path()));
  return out;
}

void ReportStore::add_pending_sightings(std::span<const PendingSighting> sightings) {
  for (const auto& s : sightings) check(s);
  auto write = atomic();
  for (const auto& s : sightings) {
    auto q = connection_->query(R"sql(
INSERT INTO pending_sightings (report_id, mission_id, class, panel_row, panel_index, vehicle_id, frame_seq,
                               stamp_s, x_m, y_m, z_m, u_m, v_m, extent_m, confidence, delta_t_c,
                               footprint_u_min, footprint_v_min, footprint_u_max, footprint_v_max)
VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20)
)sql",
                fmt::format("add the pending sighting of report '{}' by '{}' in frame {}", s.report_id, s.vehicle_id,
                            s.frame_seq));
    q.bind(1, s.report_id)
        .bind(2, s.mission_id)
        .bind(3, field::to_string(s.anomaly_class))
        .bind(4, s.panel.row)
        .bind(5, s.panel.index)
        .bind(6, s.vehicle_id)
        .bind(7, static_cast<std::int64_t>(s.frame_seq))
        .bind(8, s.stamp_s)
        .bind(9, s.position.x())
        .bind(10, s.position.y())
        .bind(11, s.position.z())
        .bind(12, s.panel_uv.x())
        .bind(13, s.panel_uv.y())
        .bind(14, s.extent_m)
        .bind(15, s.confidence)
        .bind(16, s.delta_t_c);
    bind_footprint(q, 17, s.footprint);
    q.run();
  }
  write.commit();
}

void ReportStore::remove_pending_sightings(std::span<const std::string> report_ids) {
  auto write = atomic();
  for (const auto& id : report_ids) {
    connection_
        ->query("DELETE FROM pending_sightings WHERE report_id = ?1",
                fmt::format("remove the pending sightings of report '{}'", id))
        .bind(1, id)
        .run();
  }
  write.commit();
}

std::vector<PendingSighting> ReportStore::pending_sightings(std::string_view mission_id) const {
  auto q = connection_->query(R"sql(
SELECT report_id, class, panel_row, panel_index, vehicle_id, frame_seq, stamp_s, x_m, y_m, z_m, u_m, v_m,
       extent_m, confidence, delta_t_c, footprint_u_min, footprint_v_min, footprint_u_max, footprint_v_max
FROM pending_sightings WHERE mission_id = ?1 ORDER BY report_id, stamp_s, vehicle_id, frame_seq
)sql",
                              fmt::format("read the pending sightings of mission '{}'", mission_id));
  q.bind(1, mission_id);
  std::vector<PendingSighting> out;
  while (q.step())
    out.push_back(stored(PendingSighting{.report_id = q.text(0),
                                         .mission_id = std::string(mission_id),
                                         .anomaly_class = parse_class(q.text(1), path()),
                                         .panel = {static_cast<int>(q.integer(2)), static_cast<int>(q.integer(3))},
                                         .vehicle_id = q.text(4),
                                         .frame_seq = static_cast<std::uint64_t>(q.integer(5)),
                                         .stamp_s = q.real(6),
                                         .position = {q.real(7), q.real(8), q.real(9)},
                                         .panel_uv = {q.real(10), q.real(11)},
                                         .extent_m = q.real(12),
                                         .footprint = read_footprint(q, 15),
                                         .confidence = q.real(13),
                                         .delta_t_c = optional_real(q, 14)},
                         path()));
  return out;
}

void ReportStore::mark_panels_seen(std::string_view mission_id, std::span<const PanelSighting> sightings) {
  for (const auto& s : sightings) check(s, mission_id);
  auto write = atomic();
  for (const auto& s : sightings) {
    connection_
        ->query(R"sql(
INSERT INTO panels_seen (mission_id, panel_row, panel_index, first_seen_s, best_gsd_m_per_px, times_seen)
VALUES (?1, ?2, ?3, ?4, ?5, 1)
ON CONFLICT (mission_id, panel_row, panel_index) DO UPDATE SET
  first_seen_s = min(first_seen_s, excluded.first_seen_s),
  best_gsd_m_per_px = min(best_gsd_m_per_px, excluded.best_gsd_m_per_px),
  times_seen = times_seen + 1
)sql",
                fmt::format("mark panel {} seen in mission '{}'", field::to_string(s.panel), mission_id))
        .bind(1, mission_id)
        .bind(2, s.panel.row)
        .bind(3, s.panel.index)
        .bind(4, s.stamp_s)
        .bind(5, s.gsd_m_per_px)
        .run();
  }
  write.commit();
}

std::vector<PanelSeen> ReportStore::panels_seen(std::string_view mission_id) const {
  auto q = connection_->query(
      "SELECT panel_row, panel_index, first_seen_s, best_gsd_m_per_px, times_seen FROM panels_seen "
      "WHERE mission_id = ?1 ORDER BY panel_row, panel_index",
      fmt::format("read the panels seen in mission '{}'", mission_id));
  q.bind(1, mission_id);
  std::vector<PanelSeen> out;
  while (q.step())
    out.push_back(stored(PanelSeen{.panel = {static_cast<int>(q.integer(0)), static_cast<int>(q.integer(1))},
                                   .first_seen_s = q.real(2),
                                   .best_gsd_m_per_px = q.real(3),
                                   .times_seen = static_cast<int>(q.integer(4))},
                         path()));
  return out;
}

void ReportStore::save_plan(const VehiclePlan& p) {
  const std::string what =
      fmt::format("plan version {} of vehicle '{}' in mission '{}'", p.version, p.vehicle_id, p.mission_id);
  require(!p.mission_id.empty() && !p.vehicle_id.empty(), what, "empty mission or vehicle id");
  require(p.version >= 1, what, "version must be ≥ 1");
  connection_
      ->query("INSERT INTO plans (mission_id, vehicle_id, version, plan_json) VALUES (?1, ?2, ?3, ?4)", "save " + what)
      .bind(1, p.mission_id)
      .bind(2, p.vehicle_id)
      .bind(3, p.version)
      .bind(4, p.plan.dump())
      .run();
}

std::vector<VehiclePlan> ReportStore::latest_plans(std::string_view mission_id) const {
  auto q = connection_->query(R"sql(
SELECT vehicle_id, version, plan_json FROM plans AS p
WHERE mission_id = ?1 AND version = (SELECT max(version) FROM plans
                                     WHERE mission_id = p.mission_id AND vehicle_id = p.vehicle_id)
ORDER BY vehicle_id
)sql",
                              fmt::format("read the plans of mission '{}'", mission_id));
  q.bind(1, mission_id);
  std::vector<VehiclePlan> out;
  while (q.step()) {
    const std::string vehicle = q.text(0);
    auto plan = nlohmann::json::parse(q.text(2), nullptr, false);
    if (plan.is_discarded())
      throw std::runtime_error(fmt::format("{}: the plan of vehicle '{}' in mission '{}' is not JSON", path().string(),
                                           vehicle, mission_id));
    out.push_back({.mission_id = std::string(mission_id),
                   .vehicle_id = vehicle,
                   .version = static_cast<int>(q.integer(1)),
                   .plan = std::move(plan)});
  }
  return out;
}

}  // namespace sunfleet::report_store
