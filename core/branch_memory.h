// SPDX-License-Identifier: MIT
// Memory of the corridor ends the explorer stopped at and the exits it took from each, in the
// explorer's dead-reckoned frame (odometry with the heading snapped to the corridor axes).
// An extension of section 8.3 of the dissertation: its robot chose the open side at each end
// by entropy alone, so on a floor with loops it re-drove the same corridors (at a T it turned
// to whichever side it probed first). With this memory the side probed first at an end is the
// exit taken least often from there (then the one taken least recently), so a T is left by
// its other branch on the next visit; a side found to be a wall is probed last.
//
// Places are matched by distance within match_radius_m (odometry drifts a few per cent of
// the path; the snapped heading keeps the drift to distance errors). Directions are absolute
// in the snapped frame: 0..3 in pi/2 steps counter-clockwise from the frame's x axis.
// Fixed capacity (kBranchPlaces); when it is full a new place is not remembered and the
// caller falls back to its own order.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace lrnav::explore {

inline constexpr int kBranchPlaces = 64;
inline constexpr int kBranchDirs = 4;

struct BranchMemoryConfig {
  bool enabled = true;
  float match_radius_m = 2.0f;  // a stop this close to a remembered place is that place
};

class BranchMemory {
 public:
  struct Place {
    float x = 0.0f, y = 0.0f;
    uint8_t open = 0;     // bit per direction: probed and found open
    uint8_t closed = 0;   // bit per direction: probed and found a wall
    std::array<uint16_t, kBranchDirs> taken{};     // times left through each direction
    std::array<uint32_t, kBranchDirs> last_seq{};  // the decision number of the last take (0: never)
  };

  BranchMemory() = default;
  void init(const BranchMemoryConfig& cfg);
  void clear();

  // The place at (x, y): the nearest one within match_radius_m, else a new one; -1 when the
  // memory is disabled or full. A remembered place moves a little towards each new visit
  // (the mean of its visits), so a slow drift does not split it.
  int visit(float x, float y);
  // The nearest place within match_radius_m, or -1 (no new entry).
  [[nodiscard]] int find(float x, float y) const;

  // A probe of direction dir from place found it open or a wall.
  void note_probe(int place, int dir, bool open);
  // The robot left place through direction dir.
  void note_taken(int place, int dir);

  // Of the two candidate exits a and b, the one to try first: a known wall last, then the
  // one taken fewer times, then the one taken less recently, then a known open one; when all
  // of that is equal (or place < 0), fallback (a or b).
  [[nodiscard]] int prefer(int place, int a, int b, int fallback) const;

  [[nodiscard]] int size() const { return n_; }
  [[nodiscard]] const Place& place(int i) const { return places_[static_cast<std::size_t>(i)]; }
  [[nodiscard]] const BranchMemoryConfig& config() const { return cfg_; }

 private:
  [[nodiscard]] bool valid(int place, int dir) const;
  BranchMemoryConfig cfg_{};
  std::array<Place, kBranchPlaces> places_{};
  std::array<uint16_t, kBranchPlaces> visits_{};
  int n_ = 0;
  uint32_t seq_ = 0;  // decision counter
};
static_assert(sizeof(BranchMemory::Place) <= 40, "a place is small");

}  // namespace lrnav::explore
