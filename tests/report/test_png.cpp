// SPDX-License-Identifier: MIT
// The PNG encoder checked by an independent reading of its structure (chunk lengths, a
// bitwise CRC-32, stored deflate blocks, Adler-32) and, where python3 is present, by
// Python's zlib.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "firmware/report/png.h"
#include "report_test_util.h"

namespace lrnav::report {
namespace {

uint32_t be32(const std::vector<uint8_t>& b, size_t p) {
  return (uint32_t{b[p]} << 24) | (uint32_t{b[p + 1]} << 16) | (uint32_t{b[p + 2]} << 8) | b[p + 3];
}

// Bit-by-bit CRC-32 (reflected 0xEDB88320), independent of the table the encoder uses.
uint32_t crc_bitwise(const uint8_t* d, size_t n) {
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) {
    c ^= d[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}

struct Chunk {
  std::string type;
  std::vector<uint8_t> data;
};

// Parses the chunks, checking each CRC; fails the test on any structural error.
std::vector<Chunk> chunks_of(const std::vector<uint8_t>& png) {
  std::vector<Chunk> out;
  const uint8_t sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  EXPECT_GE(png.size(), 8u);
  if (png.size() < 8) return out;
  EXPECT_TRUE(std::equal(sig, sig + 8, png.begin()));
  size_t p = 8;
  while (p + 12 <= png.size()) {
    const uint32_t len = be32(png, p);
    EXPECT_LE(p + 12 + len, png.size());
    if (p + 12 + len > png.size()) return out;
    Chunk c;
    c.type.assign(png.begin() + static_cast<std::ptrdiff_t>(p + 4), png.begin() + static_cast<std::ptrdiff_t>(p + 8));
    c.data.assign(png.begin() + static_cast<std::ptrdiff_t>(p + 8), png.begin() + static_cast<std::ptrdiff_t>(p + 8 + len));
    EXPECT_EQ(be32(png, p + 8 + len), crc_bitwise(png.data() + p + 4, len + 4)) << "CRC of " << c.type;
    out.push_back(std::move(c));
    p += 12 + len;
  }
  EXPECT_EQ(p, png.size());
  return out;
}

// Inflates a zlib stream made only of stored blocks.
std::vector<uint8_t> inflate_stored(const std::vector<uint8_t>& z) {
  std::vector<uint8_t> out;
  EXPECT_GE(z.size(), 6u);
  if (z.size() < 6) return out;
  EXPECT_EQ((z[0] * 256u + z[1]) % 31u, 0u);  // FCHECK
  EXPECT_EQ(z[0] & 0x0F, 8);                  // deflate
  size_t p = 2;
  bool final_block = false;
  while (!final_block && p + 5 <= z.size()) {
    final_block = (z[p] & 1) != 0;
    EXPECT_EQ((z[p] >> 1) & 3, 0) << "not a stored block";
    const uint32_t len = z[p + 1] | (uint32_t{z[p + 2]} << 8);
    const uint32_t nlen = z[p + 3] | (uint32_t{z[p + 4]} << 8);
    EXPECT_EQ(len ^ 0xFFFFu, nlen);
    p += 5;
    EXPECT_LE(p + len, z.size());
    if (p + len > z.size()) return out;
    out.insert(out.end(), z.begin() + static_cast<std::ptrdiff_t>(p), z.begin() + static_cast<std::ptrdiff_t>(p + len));
    p += len;
  }
  EXPECT_TRUE(final_block);
  EXPECT_EQ(p + 4, z.size());
  if (p + 4 <= z.size()) {
    EXPECT_EQ(be32(z, p), adler32(out.data(), out.size()));
  }
  return out;
}

TEST(ReportPng, Adler32AndBase64KnownValues) {
  const std::string w = "Wikipedia";
  EXPECT_EQ(adler32(reinterpret_cast<const uint8_t*>(w.data()), w.size()), 0x11E60398u);
  auto b64 = [](const std::string& s) { return base64(std::vector<uint8_t>(s.begin(), s.end())); };
  EXPECT_EQ(b64(""), "");
  EXPECT_EQ(b64("f"), "Zg==");
  EXPECT_EQ(b64("fo"), "Zm8=");
  EXPECT_EQ(b64("foo"), "Zm9v");
  EXPECT_EQ(b64("foobar"), "Zm9vYmFy");
}

TEST(ReportPng, TinyGreyImageHasTheHandComputedBytes) {
  const uint8_t px[2] = {0x00, 0xFF};  // 2x1 grey
  const std::vector<uint8_t> png = encode_png(px, 2, 1, 1);
  const std::vector<Chunk> c = chunks_of(png);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].type, "IHDR");
  EXPECT_EQ(c[0].data, (std::vector<uint8_t>{0, 0, 0, 2, 0, 0, 0, 1, 8, 0, 0, 0, 0}));
  EXPECT_EQ(c[1].type, "IDAT");
  // zlib header, one final stored block of 3 bytes (filter 0, then the two pixels), Adler-32.
  // Adler-32 of {0,0,255}: a = 1+0+0+255 = 256, b = 1+1+256 = 258.
  EXPECT_EQ(c[1].data, (std::vector<uint8_t>{0x78, 0x01, 0x01, 0x03, 0x00, 0xFC, 0xFF, 0x00, 0x00, 0xFF, 0x01,
                                             0x02, 0x01, 0x00}));
  EXPECT_EQ(c[2].type, "IEND");
  EXPECT_TRUE(c[2].data.empty());
  // The well-known CRC of an empty IEND chunk.
  EXPECT_EQ(be32(png, png.size() - 4), 0xAE426082u);
}

TEST(ReportPng, LargeImageSpansSeveralStoredBlocksAndRoundTrips) {
  const int w = 300, h = 250;  // 75 250 bytes of scan lines: two stored blocks
  std::vector<uint8_t> px(static_cast<size_t>(w * h * 3));
  for (size_t i = 0; i < px.size(); ++i) px[i] = static_cast<uint8_t>((i * 31u) ^ (i >> 7));
  const std::vector<Chunk> c = chunks_of(encode_png(px.data(), w, h, 3));
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].data[9], 2);  // colour type RGB
  const std::vector<uint8_t> raw = inflate_stored(c[1].data);
  ASSERT_EQ(raw.size(), static_cast<size_t>(h * (1 + w * 3)));
  for (int y = 0; y < h; ++y) {
    const size_t row = static_cast<size_t>(y) * (1 + w * 3);
    ASSERT_EQ(raw[row], 0) << "filter byte of row " << y;
    ASSERT_TRUE(std::equal(raw.begin() + static_cast<std::ptrdiff_t>(row + 1),
                           raw.begin() + static_cast<std::ptrdiff_t>(row + 1 + w * 3),
                           px.begin() + static_cast<std::ptrdiff_t>(static_cast<size_t>(y) * w * 3)))
        << "row " << y;
  }
}

TEST(ReportPng, RejectsBadSizes) {
  const uint8_t px[4] = {};
  EXPECT_TRUE(encode_png(px, 0, 1, 1).empty());
  EXPECT_TRUE(encode_png(px, 2, 2, 2).empty());
  EXPECT_TRUE(encode_png(nullptr, 2, 2, 1).empty());
}

TEST(ReportPng, PythonZlibDecodesIt) {
  if (test::run("python3 -c 'import zlib'").status != 0) GTEST_SKIP() << "python3 not available";
  test::TempDir dir("png");
  std::vector<uint8_t> px(32 * 24);
  for (size_t i = 0; i < px.size(); ++i) px[i] = static_cast<uint8_t>(i * 7);
  const std::vector<uint8_t> png = encode_png(px.data(), 32, 24, 1);
  test::write_text(dir / "f.png", std::string(png.begin(), png.end()));
  const std::string script =
      "import sys,zlib,struct\n"
      "d=open(sys.argv[1],'rb').read(); p=8; idat=b''\n"
      "while p<len(d):\n"
      "  n,=struct.unpack('>I',d[p:p+4]); t=d[p+4:p+8]; body=d[p+8:p+8+n]\n"
      "  assert struct.unpack('>I',d[p+8+n:p+12+n])[0]==zlib.crc32(t+body), t\n"
      "  if t==b'IHDR': w,h,bd,ct=struct.unpack('>IIBB',body[:10])\n"
      "  if t==b'IDAT': idat+=body\n"
      "  p+=12+n\n"
      "raw=zlib.decompress(idat)\n"
      "rows=[raw[y*(w+1):(y+1)*(w+1)] for y in range(h)]\n"
      "assert all(r[0]==0 for r in rows)\n"
      "sys.stdout.write('%dx%d %d %d '%(w,h,bd,ct)+b''.join(r[1:] for r in rows).hex())\n";
  test::write_text(dir / "check.py", script);
  const test::RunResult r = test::run("python3 " + (dir / "check.py") + " " + (dir / "f.png"));
  ASSERT_EQ(r.status, 0) << r.out;
  std::string hex;
  for (uint8_t v : px) {
    char b[3];
    std::snprintf(b, sizeof b, "%02x", v);
    hex += b;
  }
  EXPECT_EQ(r.out, "32x24 8 0 " + hex);
}

}  // namespace
}  // namespace lrnav::report
