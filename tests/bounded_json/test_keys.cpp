// Typed reads of a JSON object, each mistake in the one message form
// "<source>: key \"<path>\" <what is wrong>".
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include <sunfleet/bounded_json/keys.hpp>
#include <sunfleet/bounded_json/message.hpp>

namespace {

namespace bj = sunfleet::bounded_json;
using nlohmann::json;

template <typename F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no exception>";
}

TEST(Range, SaysItsBoundInWords) {
  EXPECT_EQ(bj::Range::positive().text(), "> 0");
  EXPECT_EQ(bj::Range::non_negative().text(), ">= 0");
  EXPECT_EQ(bj::Range::between(5, 150).text(), "in [5, 150]");
  EXPECT_EQ((bj::Range{.lo = 0, .hi = 1e6, .lo_open = true}).text(), "in (0, 1e+06]");
  EXPECT_EQ(bj::Range::any().text(), "");
}

TEST(Range, HoldsOnlyFiniteNumbersWithinItsBounds) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(bj::Range::positive().contains(1e-300));
  EXPECT_FALSE(bj::Range::positive().contains(0.0));
  EXPECT_TRUE(bj::Range::non_negative().contains(0.0));
  EXPECT_FALSE(bj::Range::any().contains(inf));
  EXPECT_FALSE(bj::Range::any().contains(std::numeric_limits<double>::quiet_NaN()));
  const bj::Range open{.lo = 0, .hi = 1, .lo_open = true, .hi_open = true};
  EXPECT_FALSE(open.contains(1.0));
  EXPECT_TRUE(open.contains(0.5));
}

TEST(Keys, ReadsPresentKeysAndFallsBackForAbsentOnes) {
  const json j = json::parse(R"({"a": 2.5, "v": [1, 2, 3], "name": "x", "on": true, "n": 4})");
  const bj::Keys k(j, "f.json", "", "the file", {"a", "v", "name", "on", "n"});
  EXPECT_EQ(k.number("a", 0.0, bj::Range::positive()), 2.5);
  EXPECT_EQ(k.number("b", 7.0, bj::Range::positive()), 7.0);
  EXPECT_EQ(k.numbers("v", {0, 0, 0}, bj::Range::positive()), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(k.numbers("w", {4, 5}, bj::Range::any()), (std::vector<double>{4, 5}));
  EXPECT_EQ(k.text("name", ""), "x");
  EXPECT_EQ(k.text("other", "fallback"), "fallback");
  EXPECT_TRUE(k.boolean("on", false));
  EXPECT_EQ(k.integer("n", 0, 1, 10), 4);
  EXPECT_TRUE(k.array("none").empty());
}

TEST(Keys, EveryMistakeNamesTheFileAndTheKeysPath) {
  const json j = json::parse(R"({"a": -1, "v": [1, 0], "name": 3, "list": [{"x": 1}, {"y": 2}, 5],
                                "inner": {"deep": "no"}, "flat": 2})");
  const bj::Keys k(j, "f.json", "", "the file");
  EXPECT_EQ(message_of([&] { (void)k.number("a", 0, bj::Range::positive()); }), "f.json: key \"a\" must be > 0, got -1");
  EXPECT_EQ(message_of([&] { (void)k.numbers("v", {0, 0, 0}, bj::Range::positive()); }),
            "f.json: key \"v\" must be an array of 3 numbers > 0, got [1,0]");
  EXPECT_EQ(message_of([&] { (void)k.numbers("v", {0, 0}, bj::Range::positive()); }),
            "f.json: key \"v\" must be an array of 2 numbers > 0, got [1,0]");
  EXPECT_EQ(message_of([&] { (void)k.text("name", ""); }), "f.json: key \"name\" must be a string, got 3");
  EXPECT_EQ(message_of([&] { k.require({"a", "missing"}); }), "f.json: key \"missing\" is missing");
  EXPECT_EQ(message_of([&] { (void)k.array("a"); }), "f.json: key \"a\" must be an array, got -1");
  EXPECT_EQ(message_of([&] { (void)k.element("list", 1, {"x"}); }),
            "f.json: key \"list[1].y\" is not a known key (x)");
  EXPECT_EQ(message_of([&] { (void)k.element("list", 2, {"x"}); }), "f.json: key \"list[2]\" must be an object, got 5");
  EXPECT_EQ(message_of([&] { (void)k.object("inner", {"deep"}).number("deep", 0, bj::Range::any()); }),
            "f.json: key \"inner.deep\" must be a number, got \"no\"");
  EXPECT_EQ(message_of([&] { (void)k.object("inner", {"deep"}).object("deep", {"z"}); }),
            "f.json: key \"inner.deep\" must be an object, got \"no\"");
  EXPECT_EQ(message_of([&] { (void)k.object("flat", {"z"}); }), "f.json: key \"flat\" must be an object, got 2");
  EXPECT_EQ(message_of([&] { (void)bj::Keys(json::array(), "f.json", "", "the file"); }), "f.json: the file must be an object");
}

TEST(Check, ValuesBuiltInCodeReadTheSameAsAFilesKeys) {
  EXPECT_EQ(bj::check("config", "k", 2.0, bj::Range::positive()), 2.0);
  EXPECT_EQ(message_of([] { bj::check("config", "gains.k.x", 2e6, bj::Range::between(0, 1e6)); }),
            "config: key \"gains.k.x\" must be in [0, 1e+06], got 2e+06");
  EXPECT_EQ(message_of([] { bj::check("config", "t", std::numeric_limits<double>::quiet_NaN(), bj::Range::any()); }),
            "config: key \"t\" must be finite, got nan");
}

TEST(Message, NumbersReadAsAStreamWritesThemAndLongValuesAreCut) {
  EXPECT_EQ(bj::num(3.0), "3");
  EXPECT_EQ(bj::num(0.25), "0.25");
  EXPECT_EQ(bj::num(1e12), "1e+12");
  EXPECT_EQ(bj::num(1.23456789), "1.23457");
  EXPECT_EQ(bj::num(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(bj::shown(json::parse(R"({"a": [1, 2]})")), R"({"a":[1,2]})");
  json many = json::array();
  for (int i = 0; i < 100; ++i) many.push_back(i);
  const std::string cut = bj::shown(many);
  EXPECT_EQ(cut, many.dump().substr(0, 60) + "...");
}

TEST(Message, AReaderListingEveryMistakeSaysEachInTheWordsOfKeys) {
  // What Keys throws after "<source>: ", built from the same pieces.
  const json j = json::parse(R"({"a": "x"})");
  const bj::Keys k(j, "f.json", "", "the file");
  EXPECT_EQ(message_of([&] { (void)k.number("a", 0, bj::Range::any()); }),
            "f.json: " + bj::key_problem("a", bj::must_be("a number", j["a"])));
  EXPECT_EQ(bj::problem("the field file", "", bj::must_be("an object", json::array({1, 2}))),
            "the field file must be an object, got [1,2]");
  EXPECT_EQ(bj::problem("the field file", "rows[1].tilt", bj::out_of(bj::Range::between(0, 1.2), bj::num(3), "rad")),
            "key \"rows[1].tilt\" must be in [0, 1.2] rad, got 3");
  EXPECT_EQ(bj::out_of(bj::Range::any(), "nan"), "must be finite, got nan");
  const std::vector<std::string_view> known{"x", "y"};
  EXPECT_EQ(bj::not_known(known), "is not a known key (x, y)");
}

}  // namespace
