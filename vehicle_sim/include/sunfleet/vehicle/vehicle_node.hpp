#pragma once
// The vehicle's DDS shell around VehicleSim, PX4's module shape: the participant, the writers
// it publishes on and the readers as members, the algorithm in the pure class. Reader callbacks
// only queue this vehicle's plans and commands; serve() applies them on the caller's thread, so
// VehicleSim is only ever touched there. When the CaptureTrigger fires, step() hands a snapshot
// of the true state to a camera thread, which renders the frame, encodes it and publishes the
// CameraFrame: rendering never runs in the sim loop.
//
//   vehicle::VehicleNode node({.id = "uav1", .domain = 17, .camera = camera}, std::move(sim),
//                             std::move(scene), *log);
//   for (;;) { node.serve(); node.step(); }   // paced to the wall clock by the caller (Pacer)
//
// A station counts as heard while any writer is matched on the plan or command topic (a station
// process is there, whether or not it talks), and whenever a plan or command sample for this
// vehicle arrives; only vehicles publish on neither topic.

#include <filesystem>
#include <memory>
#include <string>

#include <sunfleet/dds/participant.hpp>

#include "sunfleet/renderer/renderer.hpp"
#include "sunfleet/vehicle/camera_config.hpp"
#include "sunfleet/vehicle/vehicle_sim.hpp"

namespace spdlog {
class logger;
}

namespace sunfleet::vehicle {

struct NodeConfig {
  std::string id{};  ///< the key of its samples (fleet::vehicle_id_problem() must accept it)
  int domain = 0;
  std::string profile = std::string(dds_io::default_profile);  ///< participant profile of the QoS file
  std::filesystem::path secure{};  ///< fleet PKI directory (scripts/fleet-pki); empty: plain DDS
  double telemetry_rate_hz = 50.0;  ///< Telemetry samples per sim second
  CameraConfig camera{};           ///< what the camera captures and how frames are encoded
};

class VehicleNode {
 public:
  /// Joins the domain. Throws what dds_io::Participant throws (bad domain, profile or PKI).
  VehicleNode(NodeConfig config, VehicleSim sim, renderer::Renderer scene, spdlog::logger& log);
  /// Disposes the vehicle's telemetry instance, so the station sees it leave rather than fall
  /// silent, and publishes the frames still queued.
  ~VehicleNode();
  VehicleNode(const VehicleNode&) = delete;
  VehicleNode& operator=(const VehicleNode&) = delete;

  const VehicleSim& sim() const;
  const std::string& profile() const;

  /// Applies the plans (answered with a MissionAck) and commands (each command_seq once) that
  /// arrived since the last call.
  void serve();
  /// One sim step, with the Telemetry sample due before it (one every 1 / telemetry_rate_hz sim
  /// seconds, the first at 0) and the capture its trigger asks for after it.
  void step();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sunfleet::vehicle
