#include "sunfleet/report_store/schema.hpp"

#include <array>

namespace sunfleet::report_store {
namespace {

// Panels are (row, index) integers so reports filter and sort by row without parsing ids.
// Times: *_ms wall clock (ms since the Unix epoch, UTC), *_s sim time (s).
constexpr std::string_view kReports = R"sql(
CREATE TABLE schema_version (
  version     INTEGER PRIMARY KEY,
  description TEXT NOT NULL,
  applied_ms  INTEGER NOT NULL
);
CREATE TABLE missions (
  mission_id TEXT PRIMARY KEY NOT NULL,
  name       TEXT NOT NULL,
  field_name TEXT NOT NULL,
  started_ms INTEGER,
  ended_ms   INTEGER,
  state      TEXT NOT NULL CHECK (state IN ('planned', 'running', 'paused', 'completed', 'aborted'))
);
CREATE TABLE vehicles (
  vehicle_id    TEXT PRIMARY KEY NOT NULL,
  first_seen_ms INTEGER NOT NULL,
  last_seen_ms  INTEGER NOT NULL
);
CREATE TABLE reports (
  report_id     TEXT PRIMARY KEY NOT NULL,
  mission_id    TEXT NOT NULL REFERENCES missions (mission_id),
  class         TEXT NOT NULL CHECK (class IN ('SOILING', 'CRACK', 'BIRD', 'HOT_SPOT', 'OTHER')),
  panel_row     INTEGER NOT NULL,
  panel_index   INTEGER NOT NULL,
  x_m           REAL NOT NULL,
  y_m           REAL NOT NULL,
  z_m           REAL NOT NULL,
  u_m           REAL NOT NULL,
  v_m           REAL NOT NULL,
  confidence    REAL NOT NULL CHECK (confidence BETWEEN 0 AND 1),
  observations  INTEGER NOT NULL CHECK (observations >= 1),
  first_seen_s  REAL NOT NULL,
  last_seen_s   REAL NOT NULL,
  first_vehicle TEXT NOT NULL,
  thumbnail            BLOB,
  thumbnail_width_px   INTEGER,
  thumbnail_height_px  INTEGER,
  thumbnail_confidence REAL,
  CHECK ((thumbnail IS NULL) = (thumbnail_confidence IS NULL))
);
CREATE INDEX reports_by_mission ON reports (mission_id, panel_row, panel_index);
CREATE TABLE observations (
  report_id  TEXT NOT NULL REFERENCES reports (report_id),
  vehicle_id TEXT NOT NULL,
  frame_seq  INTEGER NOT NULL,
  stamp_s    REAL NOT NULL,
  x_m        REAL NOT NULL,
  y_m        REAL NOT NULL,
  z_m        REAL NOT NULL,
  confidence REAL NOT NULL CHECK (confidence BETWEEN 0 AND 1),
  PRIMARY KEY (report_id, vehicle_id, frame_seq)
) WITHOUT ROWID;
CREATE TABLE panels_seen (
  mission_id        TEXT NOT NULL REFERENCES missions (mission_id),
  panel_row         INTEGER NOT NULL,
  panel_index       INTEGER NOT NULL,
  first_seen_s      REAL NOT NULL,
  best_gsd_m_per_px REAL NOT NULL,
  times_seen        INTEGER NOT NULL,
  PRIMARY KEY (mission_id, panel_row, panel_index)
) WITHOUT ROWID;
)sql";

constexpr std::string_view kPlans = R"sql(
CREATE TABLE plans (
  mission_id TEXT NOT NULL REFERENCES missions (mission_id),
  vehicle_id TEXT NOT NULL,
  version    INTEGER NOT NULL CHECK (version >= 1),
  plan_json  TEXT NOT NULL CHECK (json_valid(plan_json)),
  PRIMARY KEY (mission_id, vehicle_id, version)
) WITHOUT ROWID;
)sql";

// Sightings of anomalies seen too few times to be reported yet, with the unconfirmed report each
// belongs to, so that a station restarted mid-mission still counts them: their panels count as
// seen, and nothing flies over them again.
constexpr std::string_view kPendingSightings = R"sql(
CREATE TABLE pending_sightings (
  report_id   TEXT NOT NULL,
  mission_id  TEXT NOT NULL REFERENCES missions (mission_id),
  class       TEXT NOT NULL CHECK (class IN ('SOILING', 'CRACK', 'BIRD', 'HOT_SPOT', 'OTHER')),
  panel_row   INTEGER NOT NULL,
  panel_index INTEGER NOT NULL,
  vehicle_id  TEXT NOT NULL,
  frame_seq   INTEGER NOT NULL,
  stamp_s     REAL NOT NULL,
  x_m         REAL NOT NULL,
  y_m         REAL NOT NULL,
  z_m         REAL NOT NULL,
  u_m         REAL NOT NULL,
  v_m         REAL NOT NULL,
  extent_m    REAL NOT NULL CHECK (extent_m >= 0),
  confidence  REAL NOT NULL CHECK (confidence BETWEEN 0 AND 1),
  PRIMARY KEY (report_id, vehicle_id, frame_seq)
) WITHOUT ROWID;
CREATE INDEX pending_sightings_by_mission ON pending_sightings (mission_id);
)sql";

// A report's extent on its panel, so that a restarted station merges a sighting of a large anomaly
// into its stored report with the same gate a live one uses; and the count of write transactions,
// which the file beside the database (<file>.commits) repeats, so that a database whose
// write-ahead log was lost or cut short says so instead of being read without its last commits.
constexpr std::string_view kReportExtent = R"sql(
ALTER TABLE reports ADD COLUMN extent_m REAL NOT NULL DEFAULT 0 CHECK (extent_m >= 0);
CREATE TABLE commit_count (
  id      INTEGER PRIMARY KEY CHECK (id = 1),
  commits INTEGER NOT NULL CHECK (commits >= 0)
);
INSERT INTO commit_count VALUES (1, 0);
)sql";

// A hot spot's ΔT against its panel's median, so that its severity follows IEC TS 62446-3; the
// detector's box inside the thumbnail, and the thumbnail's thermal crop (lossless grey levels) with
// the scale of its frame, so that the summary shows the visible and the thermal evidence side by
// side. Rows from before stay as they were: no ΔT, box or thermal crop.
constexpr std::string_view kThermal = R"sql(
ALTER TABLE reports ADD COLUMN delta_t_c REAL CHECK (delta_t_c IS NULL OR delta_t_c >= 0);
ALTER TABLE reports ADD COLUMN thumbnail_box_x INTEGER;
ALTER TABLE reports ADD COLUMN thumbnail_box_y INTEGER;
ALTER TABLE reports ADD COLUMN thumbnail_box_width INTEGER;
ALTER TABLE reports ADD COLUMN thumbnail_box_height INTEGER;
ALTER TABLE reports ADD COLUMN thermal_thumbnail BLOB;
ALTER TABLE reports ADD COLUMN thermal_min_c REAL;
ALTER TABLE reports ADD COLUMN thermal_max_c REAL;
ALTER TABLE pending_sightings ADD COLUMN delta_t_c REAL CHECK (delta_t_c IS NULL OR delta_t_c >= 0);
)sql";

// Each report's and pending sighting's bounding box on its panel, so that a restarted station
// takes a piece of a sand drift into the drift's report as a live one does. NULL: unknown (rows
// from before).
constexpr std::string_view kFootprint = R"sql(
ALTER TABLE reports ADD COLUMN footprint_u_min REAL;
ALTER TABLE reports ADD COLUMN footprint_v_min REAL;
ALTER TABLE reports ADD COLUMN footprint_u_max REAL;
ALTER TABLE reports ADD COLUMN footprint_v_max REAL;
ALTER TABLE pending_sightings ADD COLUMN footprint_u_min REAL;
ALTER TABLE pending_sightings ADD COLUMN footprint_v_min REAL;
ALTER TABLE pending_sightings ADD COLUMN footprint_u_max REAL;
ALTER TABLE pending_sightings ADD COLUMN footprint_v_max REAL;
)sql";

constexpr std::array kMigrations{
    Migration{1, "missions, vehicles, reports, observations, panels seen", kReports},
    Migration{2, "mission plans per vehicle, for a station restart", kPlans},
    Migration{3, "sightings of anomalies not yet reported, for a station restart", kPendingSightings},
    Migration{4, "the extent of each report on its panel; the count of write transactions", kReportExtent},
    Migration{5, "hot spots' ΔT; the detector's box and the thermal crop of each thumbnail", kThermal},
    Migration{6, "the bounding box of each report and pending sighting on its panel", kFootprint},
};
static_assert(kMigrations.back().version == kSchemaVersion);

}  // namespace

std::span<const Migration> migrations() { return kMigrations; }

}  // namespace sunfleet::report_store
