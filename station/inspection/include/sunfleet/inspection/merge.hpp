#pragma once
// Sightings of anomalies, from many frames and drones, merged into one report per anomaly. Pure:
// sightings in, reports and what changed out; the caller stores and publishes the changes.
//
// A sighting joins the nearest report of its mission, panel and class whose position is within
// tolerance_m + extent_fraction × (the larger extent of the two): the geolocation error plus a
// share of the anomaly's size, since a large patch's centroid moves more with segmentation than a
// bird dropping's. For hot spots the smaller extent of the two is taken: the detector sees a hot
// region whole, so a hot cell beside a hot substring is a second hot spot, not a piece of it.
// Sand and cracked glass are cut into pieces where something lies on them or the glass ends, and a
// piece of a long streak or of a panel-wide shattered patch has its centre far from the whole's: a
// SOILING or CRACK sighting also joins a report when the smaller of the two has its centre in the
// larger's footprint (the union of its sightings' bounding boxes on the panel). Droppings and
// nests keep to the gate: a dropping next to a nest is two findings. Otherwise a sighting starts a
// new report.
// A piece seen before the whole starts a report of its own, and so do two pieces cut from one
// frame (a drift split by the dropping on it); later frames that see the whole grow the
// footprints. So two SOILING or CRACK reports of a panel are one thing when each footprint holds
// the other's centre, and two CRACK reports also when one footprint lies wholly in the other (a
// piece of a panel-wide shattered patch). A piece whose centre only lies in a larger footprint is
// not enough: an axis-aligned box over a turned streak or a star crack covers sand or a shattered
// patch beside it, and a turned streak's box even covers a drift whole. The one with more evidence
// (the confirmed one, if one is) takes the other's sightings in; the other's id is not given again.
// So that pieces are not confirmed apart first, a SOILING or CRACK report whose footprint meets
// another's of its class waits until their place is out of view, as a contest does (below).
//
// A report is confirmed, and only then handed out to be stored and published, once
// min_observations frames have seen it (a stray detection in one or two frames is not a finding)
// and it is the likeliest reading of what lies at its place. Cracks and droppings are both white
// marks on the glass; a few pixels across, the detector tells them apart by shape alone, and the
// frames of one pass interleave the two readings (a small shattered patch like a dropping, a
// dropping like a crack). Reporting both would send an operator to one spot twice, once for
// nothing. So a CRACK or BIRD report yields to a report of the other of the two at the same place
// on the panel and of about its size (the larger extent at most twice the smaller) that has more
// evidence, the sum of its sightings' confidences; once that other one is confirmed, the report
// becomes a second finding only with dominance times its evidence. Sand is another colour (a
// dropping on sand is two findings), and the thermal camera sees a hot spot under whatever lies
// on the glass.
// Such a contest is decided once the place is out of view: while the latest frame of a drone saw
// one of the two readings, more frames of it are coming, and neither is confirmed yet. A confirmed
// report cannot be withdrawn, and the first frames of a pass often lean the wrong way (3 frames
// against 1 read as a crack, then 3 against 3 as a dropping). At the end of the frames
// (Frames::ended) every contest is decided.
// Confirmation is decided when the changes are taken, so the frames of one batch vote together. A
// confirmed report stays confirmed.
//
// Report ids are "<mission>/<panel>/<CLASS>/<n>", n counting from 1 per mission, panel and class.
// A report's ΔT (hot spots) is the largest its sightings measured: IEC TS 62446-3 classifies a hot
// spot by its hottest point, and a frame that saw it blurred or from far measures it lower.
//
// Reports restored from a store keep their ids and their sightings' frames, so a station restarted
// mid-mission merges into them, numbers new ones after them and never counts a frame twice.
// Sightings of reports not confirmed yet are handed out too (Changes::unconfirmed), to be stored
// with the panels their frames covered: a station restarted mid-mission takes them up again
// (restore_pending), since nothing flies over those panels a second time.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sunfleet/field/field.hpp"
#include "sunfleet/field/truth.hpp"
#include "sunfleet/report_store/report_store.hpp"

namespace sunfleet::inspection {

/// One geolocated detection in one frame.
struct Sighting {
  std::string vehicle_id;
  std::uint64_t frame_seq = 0;
  double stamp_s = 0.0;  ///< capture sim time, s
  field::AnomalyClass anomaly_class = field::AnomalyClass::other;
  field::PanelId panel;
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();        ///< on the panel, m
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< field frame, m
  double extent_m = 0.0;                               ///< longest side of the detection on the panel, m
  Eigen::AlignedBox2d footprint{};                     ///< the detection's bounding box on the panel, m; empty when unknown
  double confidence = 0.0;                             ///< 0..1
  std::optional<double> delta_t_c = std::nullopt;      ///< hot spots: the detection's ΔT, °C
};

struct MergeConfig {
  /// Geolocation error allowed between sightings, m: an RTK-class navigation error (1-2 cm) and a
  /// fraction of a degree of attitude at 10 m (about 3 cm) in each of two passes, the errors of a
  /// pass being correlated (drift) and possibly opposite to the other's.
  double tolerance_m = 0.10;
  double extent_fraction = 0.25;  ///< share of the sighting's extent added to the tolerance
  int min_observations = 3;       ///< frames that must see an anomaly before it is reported
  /// How many times the evidence of a confirmed report of another class at the same place a
  /// report needs to be confirmed beside it.
  double dominance = 2.0;
};

/// What add() did with a sighting.
struct Merged {
  std::string report_id;
  /// The sighting is its report's most confident so far: cut the report's thumbnail from it.
  bool best = false;
  /// The report's frame had already been counted (a second region of one anomaly, or a frame seen
  /// before a restart): nothing changed.
  bool repeated = false;
};

/// Whether more frames will come after the changes taken now.
enum class Frames { more_to_come, ended };

/// What changed since the last take_changes(), for confirmed reports only.
struct Changes {
  /// Per report, a summary of its new sightings in ReportStore::upsert_report's terms: their count,
  /// mean position, time span and first vehicle, the report's confidence, and the thumbnail when a
  /// better one was cut.
  std::vector<report_store::Report> summaries;
  std::vector<report_store::Observation> observations;
  /// The same reports as they stand now, everything merged.
  std::vector<report_store::Report> reports;
  /// New sightings of reports not confirmed yet, to keep until they are.
  std::vector<report_store::PendingSighting> unconfirmed;
  /// Reports whose sightings were handed out in `unconfirmed` before and need not be kept apart
  /// any more: confirmed now (they are in `observations`), or taken in by another report (they
  /// are handed out again under its id).
  std::vector<std::string> settled;
  bool empty() const { return summaries.empty() && unconfirmed.empty() && settled.empty(); }
};

class ReportMerger {
 public:
  /// Throws std::invalid_argument for an empty mission id or a config that cannot merge
  /// (negative tolerance or fraction, min_observations < 1).
  explicit ReportMerger(std::string mission_id, MergeConfig config = {});

  /// Takes stored reports of the mission (ReportStore::reports) with the frames that saw each
  /// (ReportStore::observations), as confirmed. Throws std::invalid_argument for a report of
  /// another mission or an id already known.
  void restore(const report_store::Report& report, std::span<const report_store::Observation> observations);

  /// Takes the stored sightings of the mission's unconfirmed reports
  /// (ReportStore::pending_sightings) after the confirmed reports were restored: each report
  /// keeps its id and goes on counting from them. They are not handed out as unconfirmed again.
  /// Throws std::invalid_argument for a sighting of another mission or of a confirmed report.
  void restore_pending(std::span<const report_store::PendingSighting> sightings);

  /// A frame of `vehicle_id` was looked at, whether or not it held sightings: what its drone's
  /// earlier frames saw and this one does not is out of that drone's view (see the file comment).
  /// add() counts the frame of its sighting as looked at.
  void saw_frame(const std::string& vehicle_id, std::uint64_t frame_seq);

  Merged add(const Sighting& sighting);
  /// The thumbnail of a report, cut from the sighting add() called best.
  void set_thumbnail(std::string_view report_id, report_store::Thumbnail thumbnail);

  /// What changed since the last call. With Frames::ended, contested readings whose place was still
  /// in view are decided too (see the file comment).
  Changes take_changes(Frames frames = Frames::more_to_come);

  /// The confirmed reports as they stand, by id.
  std::vector<report_store::Report> reports() const;
  /// How many reports are confirmed.
  std::size_t confirmed() const;
  const std::string& mission_id() const { return mission_id_; }

 private:
  using FrameKey = std::pair<std::string, std::uint64_t>;

  /// Sums of the sightings not yet handed out by take_changes().
  struct Pending {
    int count = 0;
    Eigen::Vector3d position_sum = Eigen::Vector3d::Zero();
    Eigen::Vector2d uv_sum = Eigen::Vector2d::Zero();
    double first_s = 0.0, last_s = 0.0;
    std::string first_vehicle;
    std::vector<report_store::Observation> observations;
    bool new_thumbnail = false;
  };
  struct Entry {
    report_store::Report report;  ///< position, uv: the mean of every sighting; footprint: their union
    Eigen::Vector3d position_sum = Eigen::Vector3d::Zero();
    Eigen::Vector2d uv_sum = Eigen::Vector2d::Zero();
    double best_confidence = 0.0;
    double extent_m = 0.0;  ///< largest sighting extent, m; as stored for restored reports
    bool confirmed = false;
    std::set<FrameKey> frames;
    Pending pending;
    /// Every sighting while it is unconfirmed: to be kept until it is, or handed to the report
    /// that takes it in.
    std::vector<report_store::PendingSighting> sightings;
    std::size_t handed_out = 0;  ///< of `sightings`, handed out in Changes::unconfirmed or restored
  };

  Entry* nearest(const Sighting& s);
  /// The smaller of the two lies in the larger's footprint: a piece of one sand drift or streak, or
  /// of one cracked patch.
  bool piece_of(const Sighting& s, const Entry& e) const;
  /// A new unconfirmed report `id` at the sighting.
  Entry& create(const std::string& id, const Sighting& s);
  /// Merges the sighting into the report; true when it is the most confident so far.
  bool accumulate(Entry& e, const Sighting& s);
  /// Two SOILING or CRACK reports that are one thing become one (see the file comment). Returns
  /// the reports taken in whose sightings were handed out.
  std::vector<std::string> join_pieces();
  /// `whole` takes in the sightings and the thumbnail of report `piece_id`, which is then forgotten.
  void take_in(Entry& whole, const std::string& piece_id);
  /// Numbers after `id` for new reports of its panel and class, when it is of this scheme.
  void reserve(const std::string& id, field::PanelId panel, field::AnomalyClass c);
  double gate(double extent_a, double extent_b, field::AnomalyClass c) const;
  /// Seen often enough, and the likeliest reading of its place: see the file comment. `ended`: no
  /// more frames will come, so no contest is still open.
  bool confirmable(const Entry& e, bool ended = false) const;
  /// The sum of its sightings' confidences.
  static double evidence(const Entry& e);
  /// Whether what lies at the place of `a` and `b` is still undecided: frames go on (not `ended`)
  /// and the latest frame of some drone saw one of them.
  bool open(const Entry& a, const Entry& b, bool ended) const;
  /// `other` lies at e's place and is of about its size.
  bool same_thing(const Entry& e, const Entry& other) const;
  std::string next_id(field::PanelId panel, field::AnomalyClass c);
  std::string prefix(field::PanelId panel, field::AnomalyClass c) const;

  std::string mission_id_;
  MergeConfig config_;
  std::map<std::string, Entry> entries_;
  /// Report ids by panel and class, the candidates of a sighting.
  std::map<std::pair<field::PanelId, field::AnomalyClass>, std::vector<std::string>> by_panel_;
  std::map<std::string, int> last_number_;  ///< by id prefix
  std::map<std::string, std::uint64_t> latest_frame_;  ///< by vehicle id: the frame looked at last
};

}  // namespace sunfleet::inspection
