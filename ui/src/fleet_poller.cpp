#include "sunfleet/gui/fleet_poller.hpp"

namespace sunfleet::gui {
namespace {

QString describe(const station::FleetEvent& e) {
  const QString id = QString::fromStdString(e.vehicle_id);
  const QString state = QString::fromStdString(fleet::words(e.state));
  switch (e.kind) {
    case station::FleetEventKind::discovered: return id + " discovered (" + state + ")";
    case station::FleetEventKind::state_changed:
      return id + ": " + (e.previous ? QString::fromStdString(fleet::words(*e.previous)) : QString("?")) + " -> " +
             state;
    case station::FleetEventKind::progress:
      return id + ": plan '" + QString::fromStdString(e.progress.plan_id) + "' waypoint " +
             QString::number(e.progress.waypoint_index) +
             (e.progress.total > 0 ? " of " + QString::number(e.progress.total) : QString());
    case station::FleetEventKind::degraded: return id + " degraded: " + QString::fromStdString(e.reason);
    case station::FleetEventKind::lost: return id + " lost: " + QString::fromStdString(e.reason);
    case station::FleetEventKind::reappeared: return id + " reappeared (" + state + ")";
    case station::FleetEventKind::duplicate_id: return id + ": DUPLICATE ID: " + QString::fromStdString(e.reason);
    case station::FleetEventKind::duplicate_resolved: return id + ": one vehicle left under this id";
  }
  return id;
}

}  // namespace

FleetPoller::FleetPoller(station::FleetRegistry* registry, int period_ms, QObject* parent)
    : QObject(parent), registry_(registry) {
  timer_.setInterval(period_ms);
  connect(&timer_, &QTimer::timeout, this, &FleetPoller::poll);
}

void FleetPoller::set_registry(station::FleetRegistry* registry) { registry_ = registry; }

void FleetPoller::poll() {
  if (registry_ == nullptr) return;
  for (const station::FleetEvent& e : registry_->drain_events()) emit event(describe(e));
  history_.update(registry_->snapshot());
  emit updated();
}

void FleetPoller::show(std::vector<station::VehicleStatus> vehicles,
                       const std::map<std::string, std::vector<Sample>>& samples) {
  history_.assign(std::move(vehicles), samples);
  emit updated();
}

}  // namespace sunfleet::gui
