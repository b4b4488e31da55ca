// SPDX-License-Identifier: MIT
// V4L2 pixel format codes (four characters packed little-endian) and the ones the driver decodes.
#pragma once

#include <cstdint>

namespace lrnav::v4l2 {

constexpr uint32_t fourcc(char a, char b, char c, char d) {
  return static_cast<uint32_t>(static_cast<uint8_t>(a)) | (static_cast<uint32_t>(static_cast<uint8_t>(b)) << 8) |
         (static_cast<uint32_t>(static_cast<uint8_t>(c)) << 16) | (static_cast<uint32_t>(static_cast<uint8_t>(d)) << 24);
}

inline constexpr uint32_t kFourccGrey = fourcc('G', 'R', 'E', 'Y');   // 8-bit luma
inline constexpr uint32_t kFourccYuyv = fourcc('Y', 'U', 'Y', 'V');   // 4:2:2 packed, Y0 U Y1 V
inline constexpr uint32_t kFourccMjpeg = fourcc('M', 'J', 'P', 'G');  // motion JPEG
inline constexpr uint32_t kFourccJpeg = fourcc('J', 'P', 'E', 'G');   // JFIF frames (decoded like MJPG)

// The four characters, NUL-terminated ("????" bytes outside printable ASCII become '.').
struct FourccName {
  char s[5];
};
FourccName fourcc_name(uint32_t code);

// "GREY", "YUYV", "MJPG" (also "MJPEG"), "JPEG"; case-insensitive. False for anything else.
bool parse_fourcc(const char* text, uint32_t& out);

// True for the formats the driver can turn into a frame without converting the whole image.
constexpr bool driver_supports(uint32_t code) {
  return code == kFourccGrey || code == kFourccYuyv || code == kFourccMjpeg || code == kFourccJpeg;
}
constexpr bool is_jpeg(uint32_t code) { return code == kFourccMjpeg || code == kFourccJpeg; }

}  // namespace lrnav::v4l2
