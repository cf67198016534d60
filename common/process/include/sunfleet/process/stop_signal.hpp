#pragma once
// How a long-running program (a vehicle, a station command) learns that it should stop: SIGINT
// and SIGTERM set a flag instead of ending the process at once, so the program can finish its
// loop, stop its children and keep what it holds.

namespace sunfleet::process {

/// From now on SIGINT and SIGTERM only set the flag stop_requested() reads. Idempotent.
void catch_stop_signals();

/// Whether SIGINT or SIGTERM arrived since catch_stop_signals().
bool stop_requested();

}  // namespace sunfleet::process
