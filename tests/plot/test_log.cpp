#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "sunfleet/log/log.hpp"
#include "sunfleet/log/progress.hpp"

namespace {

using sunfleet::log::ProgressBar;
using sunfleet::log::ProgressStyle;

/// A temporary file that is not a terminal, read back as text.
class Capture {
 public:
  Capture() : file_(std::tmpfile(), &std::fclose) {}
  std::FILE* get() const { return file_.get(); }
  std::string text() const {
    std::fflush(file_.get());
    std::rewind(file_.get());
    std::string out;
    for (int c = std::fgetc(file_.get()); c != EOF; c = std::fgetc(file_.get()))
      out += static_cast<char>(c);
    return out;
  }

 private:
  std::unique_ptr<std::FILE, decltype(&std::fclose)> file_;
};

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  for (std::size_t end; (end = text.find('\n', begin)) != std::string::npos; begin = end + 1)
    out.push_back(text.substr(begin, end - begin));
  EXPECT_EQ(begin, text.size()) << "output does not end with a newline";
  return out;
}

bool has_control_characters(const std::string& text) {
  return std::any_of(text.begin(), text.end(),
                     [](char c) { return c == '\r' || c == '\x1b' || c == '\b'; });
}

TEST(Log, SameNameSameLoggerDifferentNameDifferentLogger) {
  const auto a = sunfleet::log::get("test-a");
  EXPECT_EQ(a, sunfleet::log::get("test-a"));
  EXPECT_EQ(a->name(), "test-a");
  const auto b = sunfleet::log::get("test-b");
  EXPECT_NE(a, b);
  EXPECT_EQ(b->name(), "test-b");
  EXPECT_THROW(sunfleet::log::get(""), std::invalid_argument);
}

TEST(Log, SetLevelAppliesToCurrentAndFutureLoggers) {
  const auto before = sunfleet::log::get("test-level-before");
  const auto initial = before->level();
  sunfleet::log::set_level(spdlog::level::err);
  EXPECT_EQ(before->level(), spdlog::level::err);
  EXPECT_FALSE(before->should_log(spdlog::level::warn));
  EXPECT_TRUE(before->should_log(spdlog::level::err));
  const auto after = sunfleet::log::get("test-level-after");
  EXPECT_EQ(after->level(), spdlog::level::err);
  sunfleet::log::set_level(spdlog::level::trace);
  EXPECT_TRUE(before->should_log(spdlog::level::trace));
  EXPECT_TRUE(after->should_log(spdlog::level::trace));
  sunfleet::log::set_level(initial);
}

// The level variable is read once per process, so each case runs in a freshly started child.
TEST(LogDeathTest, LevelComesFromTheEnvironment) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        setenv("SUNFLEET_LOG_LEVEL", "WARN", 1);
        const auto logger = sunfleet::log::get("env");
        logger->warn("shown");
        std::exit(logger->level() == spdlog::level::warn ? 0 : 1);
      },
      testing::ExitedWithCode(0),
      "^\\[[0-9][0-9]:[0-9][0-9]:[0-9][0-9]\\.[0-9][0-9][0-9]\\] \\[env\\] \\[warning\\] shown\n$");
}

TEST(LogDeathTest, BadLevelIsReportedOnceAndIgnored) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        setenv("SUNFLEET_LOG_LEVEL", "loud", 1);
        const auto a = sunfleet::log::get("env-a");
        const auto b = sunfleet::log::get("env-b");
        a->info("from a");
        b->debug("hidden");
        std::exit(a->level() == spdlog::level::info && b->level() == spdlog::level::info ? 0 : 1);
      },
      testing::ExitedWithCode(0),
      "^[^\n]*\\[log\\] \\[warning\\] SUNFLEET_LOG_LEVEL='loud' is not one of [^\n]*; using info\n"
      "[^\n]*\\[env-a\\] \\[info\\] from a\n$");
}

TEST(ProgressBar, PlainOutputHasOneLinePerTenPercentAndAFinalLine) {
  const Capture out;
  {
    ProgressBar bar("pso", 1000, out.get());  // a temp file is not a terminal: plain mode
    for (std::size_t i = 0; i <= 1000; ++i) bar.update(i, "cost 1.5");
    bar.finish("best 0.25");
  }
  const std::string text = out.text();
  EXPECT_FALSE(has_control_characters(text)) << text;
  const auto rows = lines(text);
  ASSERT_EQ(rows.size(), 10U) << text;
  for (std::size_t k = 1; k <= 9; ++k) {
    const std::regex expected("pso +" + std::to_string(10 * k) + "% " + std::to_string(100 * k) +
                              "/1000 elapsed \\d\\d:\\d\\d eta \\d\\d:\\d\\d \\| cost 1\\.5");
    EXPECT_TRUE(std::regex_match(rows[k - 1], expected)) << rows[k - 1];
  }
  EXPECT_TRUE(
      std::regex_match(rows[9], std::regex("pso 100% 1000/1000 in \\d\\d:\\d\\d \\| best 0\\.25")))
      << rows[9];
}

TEST(ProgressBar, DestructorFinishesAnAbandonedJobWithItsRealCount) {
  const Capture out;
  {
    ProgressBar bar("sweep", 8, out.get(), ProgressStyle::plain);
    bar.update(3);
  }
  const auto rows = lines(out.text());
  // 3/8 = 37.5 % jumps over three steps at once: one line for them, then the final one.
  ASSERT_EQ(rows.size(), 2U);
  EXPECT_EQ(rows[0].substr(0, 17), "sweep  37% 3/8 el");
  EXPECT_EQ(rows[1].substr(0, 17), "sweep  37% 3/8 in");
}

TEST(ProgressBar, UpdatesFromTwoThreadsGiveEachStepOnceInOrder) {
  const Capture out;
  constexpr std::size_t kTotal = 200000;
  std::atomic<std::size_t> done{0};
  {
    ProgressBar bar("jobs", kTotal, out.get(), ProgressStyle::plain);
    auto worker = [&] {
      for (std::size_t i = 0; i < kTotal / 2; ++i) bar.update(done.fetch_add(1) + 1);
    };
    std::thread t1(worker);
    std::thread t2(worker);
    t1.join();
    t2.join();
    bar.finish();
  }
  const auto rows = lines(out.text());
  ASSERT_EQ(rows.size(), 10U);
  for (std::size_t k = 1; k <= 9; ++k) {
    const int percent = std::stoi(rows[k - 1].substr(5, 3));
    // A step line is written by whichever thread crossed it first, possibly a little later.
    EXPECT_GE(percent, static_cast<int>(10 * k)) << rows[k - 1];
    EXPECT_LT(percent, static_cast<int>(10 * (k + 1))) << rows[k - 1];
  }
  EXPECT_EQ(rows[9].substr(0, 21), "jobs 100% 200000/2000");
}

TEST(ProgressBar, InteractiveRedrawsInPlaceAtMostTenTimesPerSecond) {
  const Capture out;
  constexpr std::size_t kTotal = 1000000000;
  const auto start = std::chrono::steady_clock::now();
  const auto seconds_since_start = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  std::size_t updates = 0;
  {
    ProgressBar bar("tune", kTotal, out.get(), ProgressStyle::interactive);
    // Hammer the bar for 0.45 s; the long status first, so the short one must blank it out.
    for (double t = 0.0; t < 0.45; t = seconds_since_start())
      bar.update(++updates, t < 0.2 ? "a long status text" : "short");
    bar.update(kTotal);
    bar.finish();
  }
  const double seconds = seconds_since_start();
  const std::string text = out.text();
  std::vector<std::string> frames;
  for (std::size_t begin = 1, end; begin <= text.size(); begin = end + 1) {
    end = std::min(text.find('\r', begin), text.size());
    frames.push_back(text.substr(begin, end - begin));
  }
  std::cout << updates << " updates in " << seconds << " s, " << frames.size() << " redraws\n";
  RecordProperty("updates", std::to_string(updates));
  RecordProperty("redraws", std::to_string(frames.size()));
  ASSERT_EQ(text.front(), '\r');
  EXPECT_GE(frames.size(), 4U);  // t = 0, 0.1, 0.2, 0.3, 0.4 s, and the final line
  EXPECT_LE(static_cast<double>(frames.size()), 10.0 * seconds + 2.0);
  EXPECT_EQ(text.find('\x1b'), std::string::npos);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1);
  EXPECT_EQ(frames.front().substr(0, 48), "tune [------------------------------]   0% 1/100");
  const std::string& last = frames.back();
  EXPECT_EQ(last.substr(0, 64), "tune [##############################] 100% 1000000000/1000000000");
  for (std::size_t i = 1; i < frames.size(); ++i) {
    const std::size_t visible = frames[i - 1].find_last_not_of(' ') + 1;
    EXPECT_GE(frames[i].size(), visible) << "frame " << i << " leaves old text behind";
  }
}

}  // namespace
