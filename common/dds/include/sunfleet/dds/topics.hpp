#pragma once

#include <string_view>
#include <type_traits>

#include <sunfleet/msg/sunfleet.h>

namespace sunfleet::dds_io {

/// Where a message type travels: its topic and the QoS profiles of sunfleet_qos.xml for its
/// writers and readers. The one place that names them, so that every process agrees.
struct TopicSpec {
  std::string_view name;
  std::string_view writer_profile;
  std::string_view reader_profile;
};

constexpr TopicSpec topic_of(std::type_identity<msg::Telemetry>) {
  return {"sunfleet/telemetry", "telemetry_writer", "telemetry_reader"};
}
constexpr TopicSpec topic_of(std::type_identity<msg::CameraFrame>) {
  return {"sunfleet/camera", "camera_writer", "camera_reader"};
}
constexpr TopicSpec topic_of(std::type_identity<msg::MissionPlan>) {
  return {"sunfleet/plan", "plan_writer", "plan_reader"};
}
constexpr TopicSpec topic_of(std::type_identity<msg::MissionAck>) {
  return {"sunfleet/plan_ack", "ack_writer", "ack_reader"};
}
constexpr TopicSpec topic_of(std::type_identity<msg::Command>) {
  return {"sunfleet/command", "command_writer", "command_reader"};
}
constexpr TopicSpec topic_of(std::type_identity<msg::AnomalyReport>) {
  return {"sunfleet/anomaly", "anomaly_writer", "anomaly_reader"};
}

}  // namespace sunfleet::dds_io
