// SPDX-License-Identifier: MIT
// Base port specifications: serial:DEVICE[@BAUD], tcp:HOST:PORT, can:IFACE. Pure parsing.
#pragma once

#include <array>
#include <cstdint>

namespace lrnav::p3at {

enum class PortKind : uint8_t { serial, tcp, can };

struct PortSpec {
  PortKind kind = PortKind::serial;
  std::array<char, 128> path{};  // device, host or CAN interface
  int baud = 9600;               // serial only
  int port = 0;                  // tcp only
};

// Supported serial rates (those HOSTBAUD can select).
bool is_supported_baud(int baud);
// HOSTBAUD argument for a rate: 0=9600 1=19200 2=38400 3=57600 4=115200; -1 if unsupported.
int hostbaud_code(int baud);

// Parses spec; on failure writes a message naming what was wrong into err and returns false.
bool parse_port_spec(const char* spec, PortSpec& out, char* err, int err_size);

}  // namespace lrnav::p3at
