#pragma once
// The window's one source of fleet state, which every fleet view reads: live, a GUI-thread timer
// copies the fleet registry's snapshot (the registry is thread-safe) into a FleetHistory and
// tells the widgets, so no DDS callback ever reaches a widget; replaying, a recording's moment is
// shown through it instead (show()), and the same views draw it.

#include <QObject>
#include <QTimer>

#include <sunfleet/gui/fleet_history.hpp>
#include <sunfleet/station/fleet.hpp>

namespace sunfleet::gui {

class FleetPoller : public QObject {
  Q_OBJECT

 public:
  /// Polls `registry` every `period_ms` once started; the registry must outlive the poller or
  /// be replaced with set_registry() first.
  FleetPoller(station::FleetRegistry* registry, int period_ms, QObject* parent = nullptr);

  void set_registry(station::FleetRegistry* registry);
  const FleetHistory& history() const { return history_; }
  void start() { timer_.start(); }
  void stop() { timer_.stop(); }
  /// One poll now (also what the timer does).
  void poll();
  /// Shows a fleet that was not polled (a recording's moment), as FleetHistory::assign. Stop the
  /// timer first, or the next poll replaces it.
  void show(std::vector<station::VehicleStatus> vehicles, const std::map<std::string, std::vector<Sample>>& samples);

 signals:
  void updated();
  /// A change the registry saw, in words ("uav1: taking_off -> flying_plan").
  void event(const QString& text);

 private:
  station::FleetRegistry* registry_;
  FleetHistory history_;
  QTimer timer_;
};

}  // namespace sunfleet::gui
