// Listens on a DDS domain with a given participant profile for Telemetry of one vehicle and
// exits 0 as soon as a sample arrives, 1 when none came within the time given. test_lan runs it
// inside a network namespace to see whether a vehicle in another namespace can be heard.
#include <atomic>
#include <chrono>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>

#include <sunfleet/dds/participant.hpp>

int main(int argc, char** argv) {
  if (argc != 5) {
    std::cerr << "usage: dds_lan_probe DOMAIN PROFILE VEHICLE_ID SECONDS\n";
    return 2;
  }
  try {
    namespace sd = sunfleet::dds_io;
    const std::string vehicle = argv[3];
    std::atomic<bool> heard{false};
    const sd::Participant participant({.domain = std::stoi(argv[1]), .profile = argv[2], .name = "lan_probe"});
    sd::ReaderCallbacks<sunfleet::msg::Telemetry> callbacks;
    callbacks.on_sample = [&](const sunfleet::msg::Telemetry& t, const sd::SampleInfo&) {
      if (t.vehicle_id() == vehicle) heard = true;
    };
    const auto reader = participant.reader<sunfleet::msg::Telemetry>(std::move(callbacks));
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(std::stod(argv[4]));
    while (!heard && std::chrono::steady_clock::now() < end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::cout << (heard ? "heard " : "did not hear ") << vehicle << '\n';
    return heard ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "dds_lan_probe: " << e.what() << '\n';
    return 2;
  }
}
