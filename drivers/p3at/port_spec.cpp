// SPDX-License-Identifier: MIT
#include "drivers/p3at/port_spec.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace lrnav::p3at {

namespace {
constexpr int kBauds[] = {9600, 19200, 38400, 57600, 115200};

bool parse_int(const char* s, long lo, long hi, long& out) {
  if (!s || !*s) return false;
  char* end = nullptr;
  const long v = std::strtol(s, &end, 10);
  if (*end != '\0' || v < lo || v > hi) return false;
  out = v;
  return true;
}

bool copy_path(const char* s, size_t n, PortSpec& out) {
  if (n == 0 || n >= out.path.size()) return false;
  std::memcpy(out.path.data(), s, n);
  out.path[n] = '\0';
  return true;
}
}  // namespace

bool is_supported_baud(int baud) { return hostbaud_code(baud) >= 0; }

int hostbaud_code(int baud) {
  for (int i = 0; i < 5; ++i)
    if (kBauds[i] == baud) return i;
  return -1;
}

bool parse_port_spec(const char* spec, PortSpec& out, char* err, int err_size) {
  out = PortSpec{};
  if (!spec || !*spec) {
    std::snprintf(err, static_cast<size_t>(err_size), "empty port spec (want serial:DEVICE[@BAUD], tcp:HOST:PORT or can:IFACE)");
    return false;
  }
  if (std::strncmp(spec, "serial:", 7) == 0) {
    out.kind = PortKind::serial;
    const char* dev = spec + 7;
    const char* at = std::strchr(dev, '@');
    const size_t n = at ? static_cast<size_t>(at - dev) : std::strlen(dev);
    if (!copy_path(dev, n, out)) {
      std::snprintf(err, static_cast<size_t>(err_size), "port '%s': missing or over-long serial device", spec);
      return false;
    }
    if (at) {
      long b = 0;
      if (!parse_int(at + 1, 1, 4000000, b) || !is_supported_baud(static_cast<int>(b))) {
        std::snprintf(err, static_cast<size_t>(err_size),
                      "port '%s': baud '%s' is not one of 9600, 19200, 38400, 57600, 115200", spec, at + 1);
        return false;
      }
      out.baud = static_cast<int>(b);
    }
    return true;
  }
  if (std::strncmp(spec, "tcp:", 4) == 0) {
    out.kind = PortKind::tcp;
    const char* host = spec + 4;
    const char* colon = std::strrchr(host, ':');
    if (!colon || colon == host || !copy_path(host, static_cast<size_t>(colon - host), out)) {
      std::snprintf(err, static_cast<size_t>(err_size), "port '%s': want tcp:HOST:PORT", spec);
      return false;
    }
    long p = 0;
    if (!parse_int(colon + 1, 1, 65535, p)) {
      std::snprintf(err, static_cast<size_t>(err_size), "port '%s': TCP port '%s' is not in [1, 65535]", spec, colon + 1);
      return false;
    }
    out.port = static_cast<int>(p);
    return true;
  }
  if (std::strncmp(spec, "can:", 4) == 0) {
    out.kind = PortKind::can;
    const char* ifc = spec + 4;
    const size_t n = std::strlen(ifc);
    if (n == 0 || n >= 16 || !copy_path(ifc, n, out)) {  // IFNAMSIZ is 16
      std::snprintf(err, static_cast<size_t>(err_size), "port '%s': missing or over-long CAN interface name", spec);
      return false;
    }
    return true;
  }
  std::snprintf(err, static_cast<size_t>(err_size),
                "port '%s': unknown kind (want serial:DEVICE[@BAUD], tcp:HOST:PORT or can:IFACE)", spec);
  return false;
}

}  // namespace lrnav::p3at
