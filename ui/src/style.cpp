#include "sunfleet/gui/style.hpp"

#include <array>

namespace sunfleet::gui::style {

QColor vehicle(std::size_t index) {
  static const std::array<QColor, 10> palette{
      QColor(0, 200, 255),  QColor(255, 120, 200), QColor(255, 230, 80),  QColor(140, 255, 120),
      QColor(255, 150, 60), QColor(180, 140, 255), QColor(80, 255, 220),  QColor(255, 90, 90),
      QColor(200, 200, 200), QColor(150, 200, 60)};
  return palette[index % palette.size()];
}

QColor anomaly(field::AnomalyClass c) {
  switch (c) {
    case field::AnomalyClass::soiling: return {214, 170, 90};
    case field::AnomalyClass::crack: return {240, 70, 200};
    case field::AnomalyClass::bird: return {250, 250, 250};
    case field::AnomalyClass::hot_spot: return {255, 60, 30};
    case field::AnomalyClass::other: return {160, 160, 160};
  }
  return {160, 160, 160};
}

QColor state(station::FlightState s) {
  switch (s) {
    case station::FlightState::idle:
    case station::FlightState::landed: return {150, 160, 170};
    case station::FlightState::taking_off:
    case station::FlightState::landing: return {120, 190, 255};
    case station::FlightState::flying_plan: return {90, 220, 120};
    case station::FlightState::holding: return {240, 210, 90};
    case station::FlightState::returning_home: return {255, 160, 70};
    case station::FlightState::failsafe: return {255, 80, 80};
  }
  return {150, 160, 170};
}

QColor lost() { return {200, 60, 60}; }

QString anomaly_name(field::AnomalyClass c) {
  return QString::fromUtf8(field::to_string(c)).toLower().replace('_', ' ');
}

}  // namespace sunfleet::gui::style
