#pragma once
// The station's view of the Telemetry topic's samples: what StationNode makes of
// them as they arrive, and what a recording's samples become when read back (the GUI's replay).
// Plans convert where the vehicle converts them, in common/dds.

#include <sunfleet/dds/contract.hpp>
#include <sunfleet/station/fleet.hpp>

namespace sunfleet::station {

/// Throws std::runtime_error for a flight state the IDL does not have.
Telemetry from_msg(const msg::Telemetry& sample);
using dds_io::from_msg;

}  // namespace sunfleet::station
