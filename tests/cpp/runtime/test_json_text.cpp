// The vehicle program's one JSON parser: its limits hold before any parsing, hostile inputs come
// back as an outcome (never an exception), and typed access refuses what a driver must not fuse.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "json_text.hpp"

namespace mvp::json_text {
namespace {

TEST(JsonText, ParsesAnObjectAndReadsTypedMembers) {
  nlohmann::json v;
  ASSERT_EQ(parse(R"({"vx": 0.25, "valid": true, "type": "velocity", "n": 3})" "\n", {}, v), Outcome::ok);
  double vx = 0;
  bool valid = false;
  std::string_view type;
  long long n = 0;
  EXPECT_TRUE(get(v, "vx", vx));
  EXPECT_DOUBLE_EQ(vx, 0.25);
  EXPECT_TRUE(get(v, "valid", valid));
  EXPECT_TRUE(valid);
  EXPECT_TRUE(get(v, "type", type));
  EXPECT_EQ(type, "velocity");
  EXPECT_TRUE(get(v, "n", 0, 10, n));
  EXPECT_EQ(n, 3);
  // Wrong types and missing members are refused, and the output is left alone.
  vx = -7;
  EXPECT_FALSE(get(v, "type", vx));
  EXPECT_FALSE(get(v, "missing", vx));
  EXPECT_EQ(vx, -7);
  EXPECT_FALSE(get(v, "vx", valid));
  EXPECT_FALSE(get(v, "n", 4, 10, n));
  EXPECT_FALSE(get(v, "vx", 0, 10, n));  // 0.25 is not an integer
}

TEST(JsonText, RefusesNonFiniteAndHugeNumbers) {
  nlohmann::json v;
  double d = 1;
  // 1e400 overflows a double: whatever the parser makes of it, it is never handed out as a number.
  const Outcome o = parse(R"({"x": 1e400, "y": 1e308, "z": -1e999})", {}, v);
  if (o == Outcome::ok) {
    EXPECT_FALSE(get(v, "x", d));
    EXPECT_FALSE(get(v, "z", d));
    EXPECT_TRUE(get(v, "y", d));
    EXPECT_EQ(d, 1e308);
  } else {
    EXPECT_EQ(o, Outcome::malformed);
  }
  long long n = 0;
  ASSERT_EQ(parse(R"({"big": 18446744073709551615, "neg": -9223372036854775808})", {}, v), Outcome::ok);
  EXPECT_FALSE(get(v, "big", 0, 1000, n));
  EXPECT_FALSE(get(v, "neg", 0, 1000, n));
  // NaN and Infinity are not JSON.
  EXPECT_EQ(parse(R"({"x": NaN})", {}, v), Outcome::malformed);
  EXPECT_EQ(parse(R"({"x": Infinity})", {}, v), Outcome::malformed);
}

TEST(JsonText, LimitsHoldBeforeParsing) {
  nlohmann::json v = 5;
  const Limits limits{64, 3};
  EXPECT_EQ(parse(std::string(65, ' ') + "1", limits, v), Outcome::too_large);
  EXPECT_TRUE(v.is_null());
  EXPECT_EQ(parse("[[[1]]]", limits, v), Outcome::ok);
  EXPECT_EQ(parse("[[[[1]]]]", limits, v), Outcome::too_deep);
  // Brackets inside strings (escaped quotes included) are not nesting.
  EXPECT_EQ(parse(R"({"a": "[[[[\"[[[[", "b": [1]})", limits, v), Outcome::ok);
  EXPECT_EQ(nesting_depth(R"("\\" [[ ])", 10), 2);
  // A nesting bomb the size of the default limit costs one pass and no parse.
  const std::string bomb(16000, '[');
  EXPECT_EQ(parse(bomb, {}, v), Outcome::too_deep);
  EXPECT_EQ(parse("", {}, v), Outcome::empty);
  EXPECT_EQ(parse(" \r\n", {}, v), Outcome::empty);
}

TEST(JsonText, MalformedInputsComeBackAsAnOutcome) {
  nlohmann::json v;
  for (const char* text : {"{", "}", R"({"a":})", R"({"a" 1})", "[1,]", "\"unterminated", "nul",
                           "{\"a\":1}{\"b\":2}", "\xff\xfe", "{\"s\":\"\xc3\x28\"}"}) {
    EXPECT_EQ(parse(text, {}, v), Outcome::malformed) << text;
    EXPECT_TRUE(v.is_null());
  }
}

TEST(JsonText, RandomBytesNeverThrowAndAlwaysLeaveAValue) {
  std::mt19937 rng(7);
  const std::string alphabet = "{}[]\":,0123456789.eE+-truefalsnl \\\n\x01\xff";
  std::uniform_int_distribution<std::size_t> pick(0, alphabet.size() - 1);
  std::uniform_int_distribution<int> length(0, 200);
  int ok = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string text(static_cast<std::size_t>(length(rng)), ' ');
    for (char& c : text) c = alphabet[pick(rng)];
    if (i % 3 == 0) text = "{\"k\":" + text + "}";
    nlohmann::json v;
    const Outcome o = parse(text, {}, v);
    if (o == Outcome::ok) {
      ++ok;
    } else {
      EXPECT_TRUE(v.is_null());
    }
    double d = 0;
    (void)get(v, "k", d);
  }
  EXPECT_GT(ok, 0);  // the generator does reach valid inputs: the loop tests both branches
}

}  // namespace
}  // namespace mvp::json_text
