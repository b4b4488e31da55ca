// SPDX-License-Identifier: MIT
// Every problem the fuzzers found, as a unit test with the input (tests/fuzz/regressions/
// holds the same inputs for the replay tests). docs/reliability.md lists them.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/toml_prescan.h"
#include "drivers/file/image_file.h"
#include "drivers/sim/world_toml.h"
#include "firmware/config.h"

namespace lrnav {
namespace {

// fuzz_pnm: a 20-byte ASCII PGM header claiming 16384 x 16384 made the reader allocate
// 256 MiB before it found the samples missing (each of 10 000 such files in a replay folder
// would do it again). The header is now checked against the bytes present first.
TEST(FuzzRegression, PnmHugeAsciiHeaderAllocatesNothing) {
  const std::string f = "P2\n16384 16384\n255\n1 2 3\n";
  drv::GreyImage img;
  std::string err;
  const Status s = drv::decode_pnm(reinterpret_cast<const uint8_t*>(f.data()), f.size(), "big.pgm", 32, 24, img, err);
  EXPECT_EQ(s.code, Errc::corrupt);
  EXPECT_NE(err.find("big.pgm: truncated"), std::string::npos) << err;
  EXPECT_EQ(img.px.capacity(), 0u);
}

// The same for a binary PGM: the pixel bytes are counted before anything is allocated.
TEST(FuzzRegression, PnmHugeBinaryHeaderAllocatesNothing) {
  const std::string f = "P5\n16384 16384\n255\n\x01\x02";
  drv::GreyImage img;
  std::string err;
  const Status s = drv::decode_pnm(reinterpret_cast<const uint8_t*>(f.data()), f.size(), "big.pgm", 32, 24, img, err);
  EXPECT_EQ(s.code, Errc::corrupt);
  EXPECT_NE(err.find("truncated"), std::string::npos) << err;
  EXPECT_EQ(img.px.capacity(), 0u);
}

// A well-formed ASCII PGM with the fewest bytes possible (one-digit samples, one space) is
// still read: the size check must not reject it.
TEST(FuzzRegression, PnmSmallestAsciiStillReads) {
  std::string f = "P2\n32 24\n9\n";
  for (int i = 0; i < 32 * 24; ++i) f += (i + 1 < 32 * 24) ? "5 " : "5";
  drv::GreyImage img;
  std::string err;
  ASSERT_TRUE(drv::decode_pnm(reinterpret_cast<const uint8_t*>(f.data()), f.size(), "min.pgm", 32, 24, img, err).ok())
      << err;
  EXPECT_EQ(img.px[0], 142);  // 5 * 255 / 9, rounded
}

}  // namespace
}  // namespace lrnav

namespace lrnav {
namespace {

// fuzz_world: a byte sequence >= 0x80 after a value (here U+01DB, "\xc7\x9b") made toml++
// 3.3.0 reach __builtin_unreachable() in is_non_ascii_horizontal_whitespace (undefined
// behaviour: UBSan's "execution reached an unreachable program point"). The configuration and
// world readers now reject non-ASCII outside strings and comments (invalid TOML) first.
TEST(FuzzRegression, WorldNonAsciiOutsideStringsIsRejectedBeforeToml) {
  const std::string text = "name = \"t\"\n[robot]\nx = 1.0 \xc7\x9b\nz = 1.0\n";
  sim::World w;
  std::string err;
  EXPECT_EQ(sim::parse_world(text, "w.toml", w, err).code, Errc::invalid_argument);
  EXPECT_EQ(err, "w.toml:3: non-ASCII character outside a string or comment (TOML allows them only there)");
}

TEST(FuzzRegression, ConfigNonAsciiOutsideStringsIsRejectedBeforeToml) {
  fw::Config c;
  std::vector<fw::ConfigError> errors;
  EXPECT_FALSE(fw::load_config_string("# fine\nlog_level = \"info\" \xc7\x9b\n", "c.toml", c, errors));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].line, 2);
  EXPECT_EQ(fw::format_error("c.toml", errors[0]),
            "c.toml:2: non-ASCII character outside a string or comment (TOML allows them only there)");
}

TEST(FuzzRegression, NonAsciiInStringsAndCommentsIsStillAccepted) {
  fw::Config c;
  std::vector<fw::ConfigError> errors;
  EXPECT_TRUE(fw::load_config_string("# Gr\xc3\xbc\xc3\x9f" "e\nlog.flight_recorder = \"/tmp/fl\xc3\xbcg.bin\"\n"
                                     "camera.device = '/dev/video0' # \xe2\x82\xac\n",
                                     "c.toml", c, errors))
      << (errors.empty() ? "" : errors[0].message);
  EXPECT_EQ(c.log.flight_recorder, "/tmp/fl\xc3\xbcg.bin");
  TomlPrescan ps;
  const std::string ml = "a = \"\"\"x\n\xc3\xa9 \\\" \"\"\"\nb = '''\xc3\xa9'''\nc = 'a' \xc3\xa9\n";
  EXPECT_FALSE(toml_prescan(ml.data(), ml.size(), ps));
  EXPECT_EQ(ps.line, 4);
}

// fuzz_config / fuzz_world (session 3): a quote where no string can start ("33'", "--\"") is
// no string for toml++, whose error path then classified the next code point (U+FEDF) with
// the same faulty table. The prescan now opens a string only where TOML allows one.
TEST(FuzzRegression, StrayQuoteDoesNotHideNonAscii) {
  TomlPrescan ps;
  const std::string a = "99=99=33'2499=99\xef\xbb\x9fz";
  EXPECT_FALSE(toml_prescan(a.data(), a.size(), ps));
  EXPECT_EQ(ps.line, 1);
  EXPECT_EQ(ps.offset, 16u);
  const std::string b = "b=--\"\xef\xbb\x9f";
  EXPECT_FALSE(toml_prescan(b.data(), b.size(), ps));
  const std::string c = "a = \"x\" \"\xc3\xa9\"\n";  // after a closed string
  EXPECT_FALSE(toml_prescan(c.data(), c.size(), ps));
  // Where strings may start, non-ASCII inside them stays accepted.
  const std::string ok = "\"k\xc3\xa9\" = 1\n[t.\"\xc3\xa9\"]\nv = [\"\xc3\xa9\", '\xc3\xa9']\nw = { a = \"\xc3\xa9\" }\n";
  EXPECT_TRUE(toml_prescan(ok.data(), ok.size(), ps)) << ps.line;
  sim::World w;
  std::string err;
  EXPECT_EQ(sim::parse_world(b, "w.toml", w, err).code, Errc::invalid_argument);
  EXPECT_EQ(err, "w.toml:1: non-ASCII character outside a string or comment (TOML allows them only there)");
}

}  // namespace
}  // namespace lrnav
