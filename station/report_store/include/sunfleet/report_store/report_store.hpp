#pragma once
// The station database: one SQLite file (WAL journal, foreign keys on) that holds what a
// mission found and what a restarted station needs to carry on.
//
// Time: missions and vehicles are station-wide records stamped with wall-clock time (UTC,
// milliseconds since the Unix epoch); what happens inside a mission (sightings, reports, panel
// coverage) carries the sim time of the samples, s, as every topic does.
//
// Threads and processes: a ReportStore is one SQLite connection and is not thread-safe; use
// each from one thread at a time. There is one writer (the station); readers (a GUI, an
// export, a second process) open their own ReportStore, read-only if they like, on the same
// file: in WAL mode they read the last committed state without blocking the writer or being
// blocked by it. A second writer waits up to 5 s for the first one's write transaction.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sunfleet/field/field.hpp"
#include "sunfleet/field/truth.hpp"

namespace sunfleet::sqlite {
class Connection;
}

namespace sunfleet::report_store {

using field::AnomalyClass;
using field::PanelId;

/// Every anomaly class, in the IDL's order.
inline constexpr std::array kAnomalyClasses{AnomalyClass::soiling, AnomalyClass::crack, AnomalyClass::bird,
                                            AnomalyClass::hot_spot, AnomalyClass::other};

/// Wall-clock time, UTC, ms resolution.
using WallTime = std::chrono::sys_time<std::chrono::milliseconds>;

enum class MissionState { planned, running, paused, completed, aborted };

/// "planned", "running", "paused", "completed", "aborted": the names stored in the file.
std::string_view to_string(MissionState state);
std::optional<MissionState> parse_mission_state(std::string_view name);

struct Mission {
  std::string id;
  std::string name;
  std::string field_name;
  std::optional<WallTime> started = std::nullopt;
  std::optional<WallTime> ended = std::nullopt;
  MissionState state = MissionState::planned;
};

struct Vehicle {
  std::string id;
  WallTime first_seen;
  WallTime last_seen;
};

/// A rectangle in a thumbnail's pixels: (x, y) its top-left corner, y down.
struct PixelBox {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
  bool operator==(const PixelBox&) const = default;
};

/// The thermal channel of the frame a thumbnail was cut from, over the same crop.
struct ThermalCrop {
  /// A complete PNG file, one grey level a pixel: lossless, so every level reads back as the
  /// temperature the camera measured.
  std::vector<std::uint8_t> png;
  double min_c = 0.0;  ///< temperature of grey level 0, °C
  double max_c = 0.0;  ///< temperature of grey level 255, °C
};

/// An image of the anomaly cut from a camera frame.
struct Thumbnail {
  std::vector<std::uint8_t> jpeg;  ///< a complete JPEG file: the visible crop
  int width_px = 0;
  int height_px = 0;
  double confidence = 0.0;  ///< of the sighting it was cut from, 0..1
  /// The detector's box inside the crop; unknown in schema 4 stores, whose hot spots' crops are
  /// of the thermal channel, without its scale.
  std::optional<PixelBox> box = std::nullopt;
  /// The same crop of the thermal channel; none when the frame had no thermal channel (and in
  /// schema 4 stores).
  std::optional<ThermalCrop> thermal = std::nullopt;
};

/// One anomaly on one panel, merged from its sightings.
struct Report {
  std::string id;
  std::string mission_id;
  AnomalyClass anomaly_class = AnomalyClass::other;
  PanelId panel;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< field frame, m
  Eigen::Vector2d panel_uv = Eigen::Vector2d::Zero();  ///< on the panel, m (field.hpp)
  double confidence = 0.0;                             ///< 0..1
  int observations = 1;                                ///< sightings merged into it
  double first_seen_s = 0.0;                           ///< sim time, s
  double last_seen_s = 0.0;                            ///< sim time, s
  std::string first_vehicle;                           ///< vehicle of the first sighting
  std::optional<Thumbnail> thumbnail = std::nullopt;   ///< the best one
  /// Longest side on the panel of its largest sighting, m; 0 when unknown (schema 3 stores).
  double extent_m = 0.0;
  /// The union of its sightings' bounding boxes on the panel, m; empty when unknown (stores
  /// before schema 6).
  Eigen::AlignedBox2d footprint{};
  /// Hot spots: the largest of its sightings' ΔT (detector::Detection::delta_t_c), °C; none for
  /// the other classes and in stores from before schema 5.
  std::optional<double> delta_t_c = std::nullopt;
};

/// One sighting of a report's anomaly in one camera frame.
struct Observation {
  std::string report_id;
  std::string vehicle_id;
  std::uint64_t frame_seq = 0;
  double stamp_s = 0.0;                                ///< capture sim time, s
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< field frame, m
  double confidence = 0.0;                             ///< 0..1
};

/// A sighting of an anomaly seen too few times to be reported yet: kept in the store so that a
/// restarted station goes on counting it.
struct PendingSighting {
  std::string report_id;  ///< of the unconfirmed report it belongs to
  std::string mission_id;
  AnomalyClass anomaly_class = AnomalyClass::other;
  PanelId panel;
  std::string vehicle_id;
  std::uint64_t frame_seq = 0;
  double stamp_s = 0.0;                                ///< capture sim time, s
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< field frame, m
  Eigen::Vector2d panel_uv = Eigen::Vector2d::Zero();  ///< on the panel, m
  double extent_m = 0.0;                               ///< longest side on the panel, m
  Eigen::AlignedBox2d footprint{};                     ///< bounding box on the panel, m; empty when unknown
  double confidence = 0.0;                             ///< 0..1
  std::optional<double> delta_t_c = std::nullopt;      ///< hot spots: its ΔT, °C
};

/// A camera frame covered a panel.
struct PanelSighting {
  PanelId panel;
  double stamp_s = 0.0;       ///< capture sim time, s
  double gsd_m_per_px = 0.0;  ///< ground resolution on the panel, m/px
};

/// A panel's coverage in a mission.
struct PanelSeen {
  PanelId panel;
  double first_seen_s = 0.0;       ///< sim time, s
  double best_gsd_m_per_px = 0.0;  ///< finest ground resolution reached, m/px
  int times_seen = 0;
};

/// What a vehicle was told to fly, for a restarted station to reload. Versions of one
/// vehicle's plan in a mission are kept; the highest is the current one.
struct VehiclePlan {
  std::string mission_id;
  std::string vehicle_id;
  int version = 1;  ///< ≥ 1
  nlohmann::json plan;
};

struct ReportFilter {
  std::optional<AnomalyClass> anomaly_class = std::nullopt;
  std::optional<int> row = std::nullopt;  ///< panel row number, 1-based
};

/// Reports per class; every class is present, zero when none.
using ClassCounts = std::map<AnomalyClass, int>;

enum class OpenMode { read_write, read_only };

class ReportStore;

/// A write transaction: what the store's writes do between its start and commit() lands in
/// the file at once or not at all. Destroyed without commit() (an exception on the way), it
/// rolls back. Writes outside a Transaction each commit on their own; inside one they cost
/// no commit each, which is what makes batches fast. One at a time per store.
///
/// Each commit is counted in the database and the count is then written to `<file>.commits`
/// beside it. A commit lives in the write-ahead log (`<file>-wal`) until SQLite copies it into
/// the file; a log deleted or cut short loses it silently, and only the larger count beside the
/// file tells (ReportStore refuses such a file on open).
class Transaction {
 public:
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  Transaction(Transaction&& other) noexcept;
  Transaction& operator=(Transaction&&) = delete;
  ~Transaction();

  /// Throws std::runtime_error (sqlite's message) when the commit fails, and the transaction
  /// rolls back when destroyed; std::logic_error when already committed.
  void commit();

 private:
  friend class ReportStore;
  /// `nested`: a savepoint inside whatever transaction is open, for the store's own
  /// multi-row writes; else BEGIN IMMEDIATE, taking the write lock up front.
  Transaction(sqlite::Connection& connection, bool nested);

  sqlite::Connection* connection_;
  bool nested_;
};

/// The file beside `store` that repeats its count of committed write transactions.
std::filesystem::path commit_count_file(const std::filesystem::path& store);

class ReportStore {
 public:
  /// Opens `file`, creating it and the schema when missing and migrating an older schema
  /// in one transaction. Throws std::runtime_error naming the file when it cannot be opened
  /// or created, is not an SQLite database or not a report store, has a schema newer than
  /// schema.hpp's kSchemaVersion, or (read-only) still needs a migration; fails SQLite's quick
  /// check; or holds fewer commits than commit_count_file() counts (its log was lost).
  explicit ReportStore(const std::filesystem::path& file, OpenMode mode = OpenMode::read_write);
  ReportStore(ReportStore&&) noexcept;
  ReportStore& operator=(ReportStore&&) noexcept;
  ~ReportStore();

  const std::filesystem::path& path() const;
  int schema_version() const;

  /// Starts a write transaction; see Transaction.
  Transaction transaction();

  // Every write below throws std::invalid_argument naming the record and the value for bad
  // input, and std::runtime_error naming the operation, the file and sqlite's message when
  // sqlite refuses (an unknown mission id, a duplicate, a full disk). A write that throws
  // has changed nothing.

  /// Inserts the mission or updates every field of the one with its id.
  void record_mission(const Mission& mission);
  std::optional<Mission> mission(std::string_view mission_id) const;
  /// By start time, unstarted ones last.
  std::vector<Mission> missions() const;

  /// A vehicle was heard of at `seen`: first seen is the earliest such time, last seen the
  /// latest.
  void record_vehicle(std::string_view vehicle_id, WallTime seen);
  /// By id.
  std::vector<Vehicle> vehicles() const;

  /// Inserts the report, or merges it into the stored one of its id as a summary of further
  /// sightings: observation counts add up; position, panel uv are the observation-weighted
  /// mean (each summary being the mean of its sightings); confidence is the higher one;
  /// first/last seen widen; the first vehicle is the one of the earlier first sighting; ΔT is
  /// the larger one; the thumbnail (its box and thermal crop with it) is replaced only by one of
  /// strictly higher confidence. Its mission must be
  /// recorded; a stored report of that id with another mission, class or panel is refused
  /// (std::invalid_argument).
  void upsert_report(const Report& report);
  std::optional<Report> report(std::string_view report_id) const;
  /// A mission's reports, by panel (row, index) then id.
  std::vector<Report> reports(std::string_view mission_id, const ReportFilter& filter = {}) const;
  ClassCounts counts_by_class(std::string_view mission_id) const;

  /// Stores sightings of stored reports, all or none; a sighting already stored (same report,
  /// vehicle and frame) is refused.
  void add_observations(std::span<const Observation> observations);
  /// By capture time.
  std::vector<Observation> observations(std::string_view report_id) const;

  /// Stores sightings of reports not yet confirmed, all or none; one already stored (same
  /// report, vehicle and frame) is refused. Their mission must be recorded.
  void add_pending_sightings(std::span<const PendingSighting> sightings);
  /// Drops the pending sightings of these reports (confirmed: their sightings are observations now).
  void remove_pending_sightings(std::span<const std::string> report_ids);
  /// A mission's pending sightings, by report id then capture time.
  std::vector<PendingSighting> pending_sightings(std::string_view mission_id) const;

  /// Counts frames covering panels of the mission, all or none.
  void mark_panels_seen(std::string_view mission_id, std::span<const PanelSighting> sightings);
  /// By panel.
  std::vector<PanelSeen> panels_seen(std::string_view mission_id) const;

  /// Stores a new version of a vehicle's plan; storing a version already stored is refused.
  void save_plan(const VehiclePlan& plan);
  /// The highest version of each vehicle's plan in the mission, by vehicle id.
  std::vector<VehiclePlan> latest_plans(std::string_view mission_id) const;

 private:
  /// A write of several statements as one (a savepoint, so it nests in a Transaction).
  Transaction atomic();

  std::unique_ptr<sqlite::Connection> connection_;
  int schema_version_ = 0;
};

}  // namespace sunfleet::report_store
