// Command numbering and names.
#include <gtest/gtest.h>

#include <sunfleet/station/commands.hpp>

namespace {

using namespace sunfleet::station;

TEST(Commands, SequenceIncreasesPerVehicleIndependently) {
  CommandSequencer seq(100);
  EXPECT_EQ(seq.next("uav1", CommandKind::takeoff).seq, 100U);
  EXPECT_EQ(seq.next("uav1", CommandKind::pause).seq, 101U);
  const Command other = seq.next("uav2", CommandKind::land);
  EXPECT_EQ(other.seq, 100U);
  EXPECT_EQ(other.vehicle_id, "uav2");
  EXPECT_EQ(other.kind, CommandKind::land);
  EXPECT_EQ(seq.next("uav1", CommandKind::resume).seq, 102U);
  EXPECT_THROW(seq.next("", CommandKind::land), std::invalid_argument);
}

TEST(Commands, LaterStationsStartAboveEarlierOnes) {
  const auto t = std::chrono::system_clock::time_point(std::chrono::seconds(1'700'000'000));
  EXPECT_EQ(first_sequence_at(t), 1'700'000'000'000'000U);
  // Microseconds since the epoch: a station started later starts higher.
  EXPECT_EQ(first_sequence_at(t + std::chrono::microseconds(1)), first_sequence_at(t) + 1);
}

TEST(Commands, NamesRoundTripAndUnknownNamesListTheValidOnes) {
  for (const CommandKind kind : {CommandKind::takeoff, CommandKind::land, CommandKind::return_home,
                                 CommandKind::pause, CommandKind::resume, CommandKind::abort}) {
    EXPECT_EQ(parse_command_kind(to_string(kind)), kind);
  }
  EXPECT_EQ(parse_command_kind("return-home"), CommandKind::return_home);
  try {
    parse_command_kind("launch");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'launch'"), std::string::npos) << what;
    EXPECT_NE(what.find("takeoff, land, return_home, pause, resume, abort"), std::string::npos)
        << what;
  }
}

TEST(VehicleIds, AnIdFitsTheKeyOrIsRefusedWithItsLength) {
  EXPECT_EQ(sunfleet::fleet::vehicle_id_problem("uav1"), "");
  EXPECT_EQ(sunfleet::fleet::vehicle_id_problem(std::string(sunfleet::fleet::kMaxVehicleIdLength, 'u')), "");
  EXPECT_EQ(sunfleet::fleet::vehicle_id_problem(""), "the vehicle id is empty");
  EXPECT_EQ(sunfleet::fleet::vehicle_id_problem("uav-process-test"),
            "vehicle id 'uav-process-test' has 16 characters, at most 11 fit the key");
}

}  // namespace
