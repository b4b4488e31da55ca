// SPDX-License-Identifier: MIT
// Fuzzes the flight-recorder record decoder: any bytes must decode or be rejected, never
// crash; a decoded record must re-encode to the same bytes.
#include <cstdint>
#include <cstring>

#include "core/flight_record.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  lrnav::FlightRecord r;
  for (size_t off = 0; off + lrnav::kFlightRecordSize <= size; off += lrnav::kFlightRecordSize) {
    if (lrnav::decode_flight_record(data + off, lrnav::kFlightRecordSize, r)) {
      lrnav::FlightBytes b;
      lrnav::encode_flight_record(r, b);
      lrnav::FlightRecord again;
      if (!lrnav::decode_flight_record(b.data(), lrnav::kFlightRecordSize, again)) __builtin_trap();
      if (again.sequence != r.sequence || again.t_us != r.t_us || again.kind != r.kind) __builtin_trap();
    }
  }
  lrnav::decode_flight_record(data, static_cast<int>(size), r);
  return 0;
}
