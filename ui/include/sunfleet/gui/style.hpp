#pragma once
// The GUI's colours, shared by the map, the tables and the plots so that one drone or one
// anomaly class looks the same everywhere.

#include <QColor>
#include <QString>

#include <sunfleet/field/truth.hpp>
#include <sunfleet/station/fleet.hpp>

namespace sunfleet::gui::style {

/// A distinct colour for the i-th vehicle (by id order).
QColor vehicle(std::size_t index);
QColor anomaly(field::AnomalyClass c);
/// The colour a flight state is shown in (lost vehicles are shown in lost()).
QColor state(station::FlightState s);
QColor lost();
/// Human name of an anomaly class ("hot spot").
QString anomaly_name(field::AnomalyClass c);

/// Panels on the map.
inline const QColor kPanel{46, 72, 110};
inline const QColor kPanelSeen{52, 150, 110};
/// A panel no camera position outside the no-fly zones can inspect: the zone's red, dimmed.
inline const QColor kPanelUnreachable{120, 48, 58};
inline const QColor kGround{30, 33, 38};
inline const QColor kGeofence{240, 190, 60};
inline const QColor kNoFly{220, 60, 60};
/// What the operator must read before trusting what is shown: amber on the dark palette.
inline const QColor kWarning{240, 170, 60};

}  // namespace sunfleet::gui::style
