// SPDX-License-Identifier: MIT
// Ends visited and exits taken (see core/branch_memory.h; extends section 8.3).
#include "core/branch_memory.h"

#include <cstddef>

namespace lrnav::explore {

void BranchMemory::init(const BranchMemoryConfig& cfg) {
  cfg_ = cfg;
  clear();
}

void BranchMemory::clear() {
  places_ = {};
  visits_ = {};
  n_ = 0;
  seq_ = 0;
}

int BranchMemory::find(float x, float y) const {
  if (!cfg_.enabled) return -1;
  int best = -1;
  float best_d = cfg_.match_radius_m * cfg_.match_radius_m;
  for (int i = 0; i < n_; ++i) {
    const Place& p = places_[static_cast<std::size_t>(i)];
    const float dx = x - p.x, dy = y - p.y, d = dx * dx + dy * dy;
    if (d <= best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

int BranchMemory::visit(float x, float y) {
  if (!cfg_.enabled) return -1;
  const int k = find(x, y);
  if (k >= 0) {
    Place& p = places_[static_cast<std::size_t>(k)];
    uint16_t& n = visits_[static_cast<std::size_t>(k)];
    if (n < 0xffffu) ++n;
    const float w = 1.0f / static_cast<float>(n);
    p.x += w * (x - p.x);
    p.y += w * (y - p.y);
    return k;
  }
  if (n_ >= kBranchPlaces) return -1;
  const int i = n_++;
  places_[static_cast<std::size_t>(i)] = Place{};
  places_[static_cast<std::size_t>(i)].x = x;
  places_[static_cast<std::size_t>(i)].y = y;
  visits_[static_cast<std::size_t>(i)] = 1;
  return i;
}

bool BranchMemory::valid(int place, int dir) const {
  return place >= 0 && place < n_ && dir >= 0 && dir < kBranchDirs;
}

void BranchMemory::note_probe(int place, int dir, bool open) {
  if (!valid(place, dir)) return;
  Place& p = places_[static_cast<std::size_t>(place)];
  const auto bit = static_cast<uint8_t>(1u << dir);
  if (open) {
    p.open = static_cast<uint8_t>(p.open | bit);
    p.closed = static_cast<uint8_t>(p.closed & ~bit);
  } else {
    p.closed = static_cast<uint8_t>(p.closed | bit);
    p.open = static_cast<uint8_t>(p.open & ~bit);
  }
}

void BranchMemory::note_taken(int place, int dir) {
  if (!valid(place, dir)) return;
  Place& p = places_[static_cast<std::size_t>(place)];
  const auto d = static_cast<std::size_t>(dir);
  if (p.taken[d] < 0xffffu) ++p.taken[d];
  p.last_seq[d] = ++seq_;
}

int BranchMemory::prefer(int place, int a, int b, int fallback) const {
  if (!valid(place, a) || !valid(place, b)) return fallback;
  const Place& p = places_[static_cast<std::size_t>(place)];
  const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
  const bool wall_a = (p.closed >> a) & 1u, wall_b = (p.closed >> b) & 1u;
  if (wall_a != wall_b) return wall_a ? b : a;
  if (p.taken[ua] != p.taken[ub]) return p.taken[ua] < p.taken[ub] ? a : b;
  if (p.last_seq[ua] != p.last_seq[ub]) return p.last_seq[ua] < p.last_seq[ub] ? a : b;
  const bool open_a = (p.open >> a) & 1u, open_b = (p.open >> b) & 1u;
  if (open_a != open_b) return open_a ? a : b;
  return fallback;
}

}  // namespace lrnav::explore
