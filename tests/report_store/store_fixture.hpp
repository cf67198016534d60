#pragma once
// A fresh temporary folder per test, and reports and thumbnails to store in it.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "sunfleet/report_store/report_store.hpp"

namespace sunfleet::report_store {

class StoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("sunfleet_report_store_" + std::to_string(::getpid()) + "_" +
                                                     ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    std::filesystem::permissions(dir_, std::filesystem::perms::owner_all);
    std::filesystem::remove_all(dir_);
  }

  std::filesystem::path db() const { return dir_ / "station.db"; }

  std::filesystem::path dir_;
};

/// Bytes shaped like a JPEG (SOI, APP0, ..., EOI), different for each seed.
inline std::vector<std::uint8_t> fake_jpeg(unsigned seed, std::size_t size = 300) {
  std::mt19937 rng(seed);
  std::vector<std::uint8_t> bytes{0xFF, 0xD8, 0xFF, 0xE0};
  while (bytes.size() < size - 2) bytes.push_back(static_cast<std::uint8_t>(rng()));
  bytes.push_back(0xFF);
  bytes.push_back(0xD9);
  return bytes;
}

/// Bytes shaped like a PNG (its signature, then chunks' worth of bytes), different for each seed.
inline std::vector<std::uint8_t> fake_png(unsigned seed, std::size_t size = 300) {
  std::mt19937 rng(seed);
  std::vector<std::uint8_t> bytes{0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  while (bytes.size() < size) bytes.push_back(static_cast<std::uint8_t>(rng()));
  return bytes;
}

inline Mission mission(std::string id, MissionState state = MissionState::running) {
  return {.id = id,
          .name = "sweep " + id,
          .field_name = "demo",
          .started = WallTime(std::chrono::milliseconds(1'700'000'000'123)),
          .ended = std::nullopt,
          .state = state};
}

inline Report report(std::string id, std::string mission_id, AnomalyClass c, PanelId panel) {
  return {.id = std::move(id),
          .mission_id = std::move(mission_id),
          .anomaly_class = c,
          .panel = panel,
          .position = {1.5 * panel.index, 5.0 * panel.row, 0.9},
          .panel_uv = {0.4, 1.1},
          .confidence = 0.7,
          .observations = 1,
          .first_seen_s = 12.5,
          .last_seen_s = 12.5,
          .first_vehicle = "drone-1",
          .thumbnail = std::nullopt};
}

inline void expect_same(const Report& a, const Report& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.mission_id, b.mission_id);
  EXPECT_EQ(a.anomaly_class, b.anomaly_class);
  EXPECT_EQ(a.panel, b.panel);
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.panel_uv, b.panel_uv);
  EXPECT_EQ(a.confidence, b.confidence);
  EXPECT_EQ(a.observations, b.observations);
  EXPECT_EQ(a.first_seen_s, b.first_seen_s);
  EXPECT_EQ(a.last_seen_s, b.last_seen_s);
  EXPECT_EQ(a.first_vehicle, b.first_vehicle);
  ASSERT_EQ(a.thumbnail.has_value(), b.thumbnail.has_value()) << a.id;
  if (a.thumbnail) {
    EXPECT_EQ(a.thumbnail->jpeg, b.thumbnail->jpeg);
    EXPECT_EQ(a.thumbnail->width_px, b.thumbnail->width_px);
    EXPECT_EQ(a.thumbnail->height_px, b.thumbnail->height_px);
    EXPECT_EQ(a.thumbnail->confidence, b.thumbnail->confidence);
    EXPECT_EQ(a.thumbnail->box, b.thumbnail->box);
    ASSERT_EQ(a.thumbnail->thermal.has_value(), b.thumbnail->thermal.has_value()) << a.id;
    if (a.thumbnail->thermal) {
      EXPECT_EQ(a.thumbnail->thermal->png, b.thumbnail->thermal->png);
      EXPECT_EQ(a.thumbnail->thermal->min_c, b.thumbnail->thermal->min_c);
      EXPECT_EQ(a.thumbnail->thermal->max_c, b.thumbnail->thermal->max_c);
    }
  }
  EXPECT_EQ(a.delta_t_c, b.delta_t_c) << a.id;
}

}  // namespace sunfleet::report_store
