// SPDX-License-Identifier: MIT
#include "drivers/os/flight_recorder.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace lrnav::os {
namespace {

constexpr char kFileMagic[8] = {'L', 'R', 'N', 'A', 'V', 'F', 'R', '1'};

void put_u32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
uint32_t get_u32(const uint8_t* p) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(p[i]) << (8 * i);
  return v;
}

bool header_ok(const uint8_t* h, uint32_t* slots) {
  if (std::memcmp(h, kFileMagic, 8) != 0) return false;
  if (get_u32(h + 8) != static_cast<uint32_t>(kFlightRecordSize)) return false;
  *slots = get_u32(h + 12);
  return *slots > 0 && *slots <= (1u << 24);
}

}  // namespace

Status FlightRecorder::open(const char* path, uint32_t slots, int64_t now_us, uint32_t sync_every) {
  close();
  if (slots == 0 || slots > (1u << 24)) return Errc::invalid_argument;
  const int fd = ::open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0640);
  if (fd < 0) return {Errc::io, errno};
  fd_.reset(fd);
  const size_t len = kFlightHeaderSize + static_cast<size_t>(slots) * kFlightRecordSize;
  struct stat st {};
  if (::fstat(fd, &st) != 0) return {Errc::io, errno};
  bool reuse = false;
  if (static_cast<size_t>(st.st_size) == len) {
    uint8_t h[kFlightHeaderSize];
    uint32_t s = 0;
    reuse = ::pread(fd, h, sizeof h, 0) == static_cast<ssize_t>(sizeof h) && header_ok(h, &s) && s == slots;
  }
  if (!reuse) {
    if (::ftruncate(fd, 0) != 0 || ::ftruncate(fd, static_cast<off_t>(len)) != 0) return {Errc::io, errno};
  }
  void* m = ::mmap(nullptr, len, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  if (m == MAP_FAILED) return {Errc::io, errno};
  map_ = static_cast<uint8_t*>(m);
  map_len_ = len;
  slots_ = slots;
  sync_every_ = sync_every == 0 ? 1 : sync_every;
  seq_ = 0;
  if (reuse) {
    for (uint32_t i = 0; i < slots; ++i) {
      FlightRecord r;
      if (decode_flight_record(map_ + kFlightHeaderSize + static_cast<size_t>(i) * kFlightRecordSize,
                               kFlightRecordSize, r))
        seq_ = std::max(seq_, r.sequence);
    }
  } else {
    std::memcpy(map_, kFileMagic, 8);
    put_u32(map_ + 8, kFlightRecordSize);
    put_u32(map_ + 12, slots);
    const uint64_t c = static_cast<uint64_t>(now_us);
    put_u32(map_ + 16, static_cast<uint32_t>(c));
    put_u32(map_ + 20, static_cast<uint32_t>(c >> 32));
    ::msync(map_, kFlightHeaderSize, MS_SYNC);
  }
  return {};
}

void FlightRecorder::close() {
  if (map_) {
    ::msync(map_, map_len_, MS_SYNC);
    ::munmap(map_, map_len_);
    map_ = nullptr;
  }
  fd_.reset();
}

Status FlightRecorder::append(FlightRecord& r) {
  if (!map_) return Errc::bad_state;
  r.sequence = ++seq_;
  FlightBytes b;
  encode_flight_record(r, b);
  uint8_t* slot = map_ + kFlightHeaderSize + static_cast<size_t>((r.sequence - 1) % slots_) * kFlightRecordSize;
  std::memcpy(slot, b.data(), b.size());
  if (r.sequence % sync_every_ == 0) {
    // Flush the pages written since the last sync (asynchronously: bounded cost per tick).
    if (::msync(map_, map_len_, MS_ASYNC) != 0) return {Errc::io, errno};
  }
  return {};
}

Status read_flight_file(const char* path, FlightReadResult& out) {
  out = FlightReadResult{};
  UniqueFd fd(::open(path, O_RDONLY | O_CLOEXEC));
  if (!fd.valid()) return {Errc::io, errno};
  uint8_t h[kFlightHeaderSize];
  if (::pread(fd.get(), h, sizeof h, 0) != static_cast<ssize_t>(sizeof h)) return Errc::corrupt;
  uint32_t slots = 0;
  if (!header_ok(h, &slots)) return Errc::corrupt;
  out.slots = slots;
  std::vector<uint8_t> buf(kFlightRecordSize * 1024);
  for (uint32_t first = 0; first < slots; first += 1024) {
    const uint32_t n = std::min<uint32_t>(1024, slots - first);
    const ssize_t got = ::pread(fd.get(), buf.data(), static_cast<size_t>(n) * kFlightRecordSize,
                                kFlightHeaderSize + static_cast<off_t>(first) * kFlightRecordSize);
    if (got < 0) return {Errc::io, errno};
    const uint32_t whole = static_cast<uint32_t>(got / kFlightRecordSize);  // a cut file ends early
    for (uint32_t i = 0; i < whole; ++i) {
      const uint8_t* p = buf.data() + static_cast<size_t>(i) * kFlightRecordSize;
      bool blank = true;
      for (int k = 0; k < kFlightRecordSize && blank; ++k) blank = p[k] == 0;
      if (blank) continue;
      FlightRecord r;
      if (decode_flight_record(p, kFlightRecordSize, r)) out.records.push_back(r);
      else ++out.torn;
    }
    if (whole < n) break;
  }
  std::sort(out.records.begin(), out.records.end(),
            [](const FlightRecord& a, const FlightRecord& b) { return a.sequence < b.sequence; });
  for (size_t i = 1; i < out.records.size(); ++i)
    out.gaps += out.records[i].sequence - out.records[i - 1].sequence - 1;
  return {};
}

}  // namespace lrnav::os
