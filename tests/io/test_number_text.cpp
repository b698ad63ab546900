// The number-text rule for messages (format_number), the echo rule (quote_token), and their
// use where the readers echo input; checked against strtod and byte-level UTF-8 validation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "../support/expect_error.hpp"
#include "flatflight/error.hpp"
#include "flatflight/io/crazyflie_csv.hpp"
#include "flatflight/io/trajectory_files.hpp"
#include "flatflight/io/trajectory_json.hpp"
#include "flatflight/io/waypoints.hpp"

namespace {

using flatflight::format_number;
using flatflight::InputError;
using flatflight::quote_token;
namespace io = flatflight::io;

int significant_digits(const std::string& s) {
  std::string digits;
  for (const char c : s.substr(0, s.find_first_of("eE"))) {
    if (c >= '0' && c <= '9') digits += c;
  }
  const auto first = digits.find_first_not_of('0');
  return first == std::string::npos ? 0 : static_cast<int>(digits.size() - first);
}

bool valid_utf8(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const std::size_t n = c < 0x80 ? 1 : (c & 0xE0) == 0xC0 ? 2 : (c & 0xF0) == 0xE0 ? 3 : 4;
    if (i + n > s.size()) return false;
    for (std::size_t k = 1; k < n; ++k) {
      if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return false;
    }
    i += n;
  }
  return true;
}

template <class F>
std::string message_of(F&& f) {
  return flatflight::testing::input_error(f);
}

}  // namespace

TEST(NumberText, NeverPrintsZeroForANonzeroValue) {
  EXPECT_EQ(format_number(1e-300), "1e-300");
  EXPECT_EQ(format_number(-4.9e-324), "-4.94066e-324");
  EXPECT_EQ(format_number(0.0005), "0.0005");
  EXPECT_EQ(format_number(123456789.0), "1.23457e+08");
  EXPECT_EQ(format_number(0.03, 3), "0.03");
  EXPECT_EQ(format_number(0.0), "0");
  EXPECT_EQ(format_number(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(format_number(-std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(format_number(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(format_number(-std::numeric_limits<double>::infinity()), "-inf");
}

// Over the whole exponent range: the text reads back (strtod) as a nonzero value within the
// rounding of `digits` significant digits, and holds at most that many.
TEST(NumberText, RoundsToTheRequestedDigitsAcrossTheWholeRange) {
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> mantissa(1.0, 10.0);
  std::uniform_int_distribution<int> exponent(-323, 307);
  for (int k = 0; k < 20000; ++k) {
    const int digits = 1 + k % 17;
    const double v = (k % 2 ? -1.0 : 1.0) * mantissa(gen) * std::pow(10.0, exponent(gen));
    if (v == 0.0 || !std::isfinite(v)) continue;
    const std::string text = format_number(v, digits);
    const double back = std::strtod(text.c_str(), nullptr);
    ASSERT_NE(back, 0.0) << v << " -> " << text;
    EXPECT_LE(significant_digits(text), digits) << text;
    // Subnormals carry fewer digits than asked for; elsewhere half a unit in the last place.
    if (std::abs(v) > 1e-300) {
      EXPECT_LE(std::abs(back - v), 0.5 * std::pow(10.0, 1 - digits) * std::abs(v) * (1 + 1e-15))
          << v << " -> " << text;
    }
  }
}

TEST(QuoteToken, ShortTokensAreQuotedWhole) {
  EXPECT_EQ(quote_token("abc"), "'abc'");
  EXPECT_EQ(quote_token(""), "''");
  EXPECT_EQ(quote_token(std::string(40, 'x')), "'" + std::string(40, 'x') + "'");
  EXPECT_EQ(quote_token("a\nb\tc"), "'a?b?c'");
}

TEST(QuoteToken, LongTokensAreCutWithTheirLength) {
  EXPECT_EQ(quote_token(std::string(1000000, 'a')),
            "'" + std::string(40, 'a') + "...' (1000000 bytes)");
  EXPECT_EQ(quote_token(std::string(41, 'b')), "'" + std::string(40, 'b') + "...' (41 bytes)");
  // Never inside a UTF-8 sequence: 2-, 3- and 4-byte characters at every offset.
  for (const std::string& ch :
       std::vector<std::string>{"\xC3\xA9", "\xE2\x82\xAC", "\xF0\x9F\x9A\x81"}) {
    for (int pad = 0; pad < 4; ++pad) {
      std::string token(static_cast<std::size_t>(pad), 'p');
      while (token.size() < 100) token += ch;
      const std::string q = quote_token(token);
      EXPECT_TRUE(valid_utf8(q)) << q;
      EXPECT_LE(q.size(), 40u + 30u);
      EXPECT_NE(q.find("(" + std::to_string(token.size()) + " bytes)"), std::string::npos);
    }
  }
}

// Every reader that echoes a token cuts it: a megabyte of junk in a field gives a short line.
TEST(QuoteToken, ReadersEchoLongTokensCut) {
  const std::string junk(1000000, 'z');
  const std::string csv_header =
      "Duration,x^0,x^1,x^2,x^3,x^4,x^5,x^6,x^7,y^0,y^1,y^2,y^3,y^4,y^5,y^6,y^7,z^0,z^1,z^2,"
      "z^3,z^4,z^5,z^6,z^7,yaw^0,yaw^1,yaw^2,yaw^3,yaw^4,yaw^5,yaw^6,yaw^7\n";
  std::string row = "1";
  for (int c = 1; c < 33; ++c) row += c == 5 ? "," + junk : ",0";
  const std::string cf = message_of([&] { io::parse_crazyflie_csv(csv_header + row, "cf.csv"); });
  EXPECT_EQ(cf, "cf.csv:2: x^4: expected a finite number, got '" + std::string(40, 'z') +
                    "...' (1000000 bytes)");
  const std::string wp =
      message_of([&] { io::parse_waypoints_csv("x,y,z\n0,0,0\n1," + junk + ",0\n", "w.csv"); });
  EXPECT_LT(wp.size(), 120u) << wp.substr(0, 200);
  EXPECT_NE(wp.find("(1000000 bytes)"), std::string::npos);
  const std::string fmt = message_of([&] { io::parse_trajectory_format(junk); });
  EXPECT_LT(fmt.size(), 120u) << fmt.substr(0, 200);
  // nlohmann::json's "last read: '...'" echo, cut the same way.
  const std::string json =
      message_of([&] { io::parse_trajectory_json("{\"format\": \"" + junk + "\x01", "t.json"); });
  EXPECT_LT(json.size(), 300u) << json.substr(0, 400);
  EXPECT_EQ(json.rfind("t.json:1: json: syntax error", 0), 0u) << json.substr(0, 400);
  const std::string overflow = message_of([&] {
    io::parse_trajectory_json("{\"degree\": " + std::string(100000, '9') + "e999}", "t.json");
  });
  EXPECT_LT(overflow.size(), 300u) << overflow.substr(0, 400);
  EXPECT_NE(overflow.find("number overflow parsing '999"), std::string::npos) << overflow;
}
