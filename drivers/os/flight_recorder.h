// SPDX-License-Identifier: MIT
// The flight recorder: a fixed ring of FlightRecords in a memory-mapped file. Each record
// costs one 64-byte copy into the shared mapping, so a crash of the process loses nothing
// the kernel already has; msync every sync_every records bounds what a power cut can lose.
// A torn record (power cut mid-write) fails its CRC and is skipped by the reader.
//
// File: a 64-byte header {"LRNAVFR1", u32 record_size=64, u32 slots, u64 created_us,
// rest zero}, then `slots` records; record with sequence s lives in slot (s-1) % slots.
#pragma once

#include <cstdint>
#include <vector>

#include "core/flight_record.h"
#include "core/status.h"
#include "drivers/os/unique_fd.h"

namespace lrnav::os {

inline constexpr int kFlightHeaderSize = 64;

class FlightRecorder {
 public:
  FlightRecorder() = default;
  FlightRecorder(const FlightRecorder&) = delete;
  FlightRecorder& operator=(const FlightRecorder&) = delete;
  ~FlightRecorder() { close(); }

  // Creates or reuses the file. An existing recorder file with the same slot count is
  // continued after its highest sequence; anything else is replaced.
  Status open(const char* path, uint32_t slots, int64_t now_us, uint32_t sync_every = 32);
  void close();
  bool is_open() const { return map_ != nullptr; }

  // Assigns the next sequence number and stores the record. No allocation, no system call
  // except the periodic msync.
  Status append(FlightRecord& r);
  uint32_t last_sequence() const { return seq_; }

 private:
  UniqueFd fd_;
  uint8_t* map_ = nullptr;
  size_t map_len_ = 0;
  uint32_t slots_ = 0;
  uint32_t seq_ = 0;
  uint32_t sync_every_ = 32;
};

struct FlightReadResult {
  std::vector<FlightRecord> records;  // intact records in sequence order
  uint32_t slots = 0;
  uint32_t torn = 0;                  // slots written but failing their check
  uint32_t gaps = 0;                  // missing sequence numbers inside the range read
};

// Reads a recorder file. Fails with a Status (corrupt / io) when the header is not a
// recorder header; damaged records are counted, not fatal.
Status read_flight_file(const char* path, FlightReadResult& out);

}  // namespace lrnav::os
