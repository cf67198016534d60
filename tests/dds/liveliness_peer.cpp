// A vehicle stand-in for test_dds: publishes Telemetry of one vehicle at 50 Hz on the domain given
// as argument until killed, so that the test can SIGKILL it and watch the reader notice.
// Exits by itself after 60 s so that a crashed test can never leave it running for long.
#include <chrono>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>

#include <sunfleet/dds/participant.hpp>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: dds_liveliness_peer DOMAIN VEHICLE_ID\n";
    return 2;
  }
  try {
    namespace sd = sunfleet::dds_io;
    const sd::Participant participant({.domain = std::stoi(argv[1]), .name = argv[2]});
    auto writer = participant.writer<sunfleet::msg::Telemetry>();
    sunfleet::msg::Telemetry telemetry;
    telemetry.vehicle_id(argv[2]);
    const auto start = std::chrono::steady_clock::now();
    for (auto now = start; now - start < std::chrono::seconds(60);
         now = std::chrono::steady_clock::now()) {
      telemetry.stamp_s(std::chrono::duration<double>(now - start).count());
      writer.write(telemetry);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  } catch (const std::exception& e) {
    std::cerr << "dds_liveliness_peer: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
