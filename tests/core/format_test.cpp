#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "proc/core/format.hpp"
#include "proc/core/utf8.hpp"

namespace proc {
namespace {

// The well-formed byte sequences of Unicode 15, table 3-7: overlongs,
// surrogates, code points past U+10FFFF and truncated sequences are not.
TEST(Utf8, LengthsFollowTheUnicodeTable) {
  EXPECT_EQ(utf8Length("a", 0), 1u);
  EXPECT_EQ(utf8Length("\xC3\xA9", 0), 2u);          // é
  EXPECT_EQ(utf8Length("\xE2\x82\xAC", 0), 3u);      // €
  EXPECT_EQ(utf8Length("\xF0\x9F\x8C\xB3", 0), 4u);  // 🌳
  EXPECT_EQ(utf8Length("\xF4\x8F\xBF\xBF", 0), 4u);  // U+10FFFF
  EXPECT_EQ(utf8Length("\xC0\x80", 0), 0u);          // overlong NUL
  EXPECT_EQ(utf8Length("\xE0\x80\xAF", 0), 0u);      // overlong '/'
  EXPECT_EQ(utf8Length("\xED\xA0\x80", 0), 0u);      // surrogate D800
  EXPECT_EQ(utf8Length("\xF4\x90\x80\x80", 0), 0u);  // U+110000
  EXPECT_EQ(utf8Length("\xE2\x82", 0), 0u);          // truncated
  EXPECT_EQ(utf8Length("\xE9", 0), 0u);              // Latin-1 é
  EXPECT_EQ(utf8Length("\x80", 0), 0u);              // a lone continuation
  EXPECT_EQ(validUtf8("caf\xE9 \xE2\x82\xAC"), "caf\xEF\xBF\xBD \xE2\x82\xAC");
  EXPECT_EQ(validUtf8("ok"), "ok");
}

TEST(Format, ShortestRoundTrips) {
  for (double v : {0.1, 1.0 / 3.0, 1e300, -2.5e-310, 123456789.125})
    EXPECT_EQ(std::strtod(shortest(v).c_str(), nullptr), v);
  EXPECT_EQ(shortest(0.1), "0.1");
  EXPECT_EQ(shortest(std::nan("")), "nan");
  EXPECT_EQ(formatBytes(3 << 20), "3.00 MiB");
}

}  // namespace
}  // namespace proc
