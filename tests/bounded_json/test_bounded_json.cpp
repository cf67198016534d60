// Outside JSON within limits: deep nesting and huge documents are refused in one linear pass,
// before anything is built, with a message naming the source; brackets inside strings do not count.
#include <gtest/gtest.h>

#include <chrono>
#include <iostream>
#include <filesystem>
#include <fstream>
#include <string>

#include <sunfleet/bounded_json/parse.hpp>
#include <sunfleet/test_support.hpp>

namespace {

namespace bj = sunfleet::bounded_json;

std::string nested(std::size_t depth) { return std::string(depth, '[') + std::string(depth, ']'); }

std::string message_of(const std::string& text, const bj::Limits& limits = {}) {
  try {
    bj::parse(text, "f.json", limits);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST(BoundedJson, NestingUpToTheLimitParsesAndOneLevelMoreIsRefused) {
  const bj::Limits limits{.max_bytes = 1 << 20, .max_depth = 8};
  EXPECT_TRUE(bj::parse(nested(8), "f.json", limits).is_array());
  const std::string why = message_of(nested(9), limits);
  EXPECT_EQ(why, "f.json: refused: nested deeper than 8 levels at byte 8");
  EXPECT_TRUE(bj::limit_problem(R"({"a": "[[[[[[[[[[[[[[[[[[", "b": "\"[[[[[[[[[["})", limits).empty())
      << "brackets in strings, escaped quotes included, are text";
}

TEST(BoundedJson, AMillionLevelsDeepIsRefusedQuicklyWithoutTouchingTheStack) {
  const std::string deep = nested(1'000'000);
  const auto start = std::chrono::steady_clock::now();
  const std::string why = message_of(deep);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  EXPECT_NE(why.find("nested deeper than 64 levels"), std::string::npos) << why;
  EXPECT_LT(ms, 1000.0 * sunfleet::test::time_scale()) << "an instrumented build is given its slowdown";
  std::cout << "10^6 levels refused in " << ms << " ms\n";
}

TEST(BoundedJson, ADocumentOverTheSizeLimitIsRefusedAndAFileBeforeItIsRead) {
  const bj::Limits limits{.max_bytes = 100, .max_depth = 64};
  EXPECT_EQ(message_of(std::string(101, ' '), limits), "f.json: refused: 101 bytes, more than the limit of 100");
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "sunfleet-bounded-json-big.json";
  std::ofstream(file) << "[" << std::string(200, ' ') << "]";
  try {
    bj::read_file(file, limits);
    FAIL() << "a file over the limit was read";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("202 bytes, more than the limit of 100"), std::string::npos) << e.what();
  }
  std::filesystem::remove(file);
}

TEST(BoundedJson, BadJsonNamesTheSourceAndSaysWhenItEndsEarly) {
  EXPECT_NE(message_of(R"({"a": [1, 2)").find("f.json: not valid JSON (the file ends early: truncated?)"), std::string::npos);
  EXPECT_NE(message_of(R"({"a": 1e999})").find("f.json: not valid JSON"), std::string::npos);
  EXPECT_NE(message_of(R"({"a": x})").find("f.json: not valid JSON: "), std::string::npos);
  EXPECT_THROW(bj::read_file("/nonexistent/sunfleet.json"), std::invalid_argument);
}
