// SPDX-License-Identifier: MIT
#include "drivers/v4l2/fourcc.h"

#include <cctype>
#include <cstring>

namespace lrnav::v4l2 {

FourccName fourcc_name(uint32_t code) {
  FourccName n{};
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>((code >> (8 * i)) & 0xffu);
    n.s[i] = (c >= 0x20 && c < 0x7f) ? c : '.';
  }
  n.s[4] = '\0';
  return n;
}

bool parse_fourcc(const char* text, uint32_t& out) {
  if (text == nullptr) return false;
  char up[8] = {};
  const size_t n = std::strlen(text);
  if (n == 0 || n >= sizeof up) return false;
  for (size_t i = 0; i < n; ++i) up[i] = static_cast<char>(std::toupper(static_cast<unsigned char>(text[i])));
  if (std::strcmp(up, "MJPEG") == 0 || std::strcmp(up, "MJPG") == 0) {
    out = kFourccMjpeg;
    return true;
  }
  if (std::strcmp(up, "GREY") == 0 || std::strcmp(up, "GRAY") == 0) {
    out = kFourccGrey;
    return true;
  }
  if (std::strcmp(up, "YUYV") == 0) {
    out = kFourccYuyv;
    return true;
  }
  if (std::strcmp(up, "JPEG") == 0) {
    out = kFourccJpeg;
    return true;
  }
  return false;
}

}  // namespace lrnav::v4l2
