// SPDX-License-Identifier: MIT
// The branch memory (core/branch_memory.h): places matched within the radius, exits taken
// least often / least recently preferred, walls last, fixed capacity, disabled.
#include <gtest/gtest.h>

#include "core/branch_memory.h"

namespace {

using lrnav::explore::BranchMemory;
using lrnav::explore::BranchMemoryConfig;
using lrnav::explore::kBranchPlaces;

BranchMemory make(float radius = 2.0f, bool enabled = true) {
  BranchMemory m;
  m.init(BranchMemoryConfig{enabled, radius});
  return m;
}

TEST(BranchMemory, VisitsWithinTheRadiusAreOnePlace) {
  BranchMemory m = make(2.0f);
  const int a = m.visit(10.0f, 5.0f);
  ASSERT_EQ(a, 0);
  EXPECT_EQ(m.visit(11.5f, 5.5f), a);  // 1.58 m away: the same place
  EXPECT_EQ(m.size(), 1);
  // The place moved to the mean of its visits.
  EXPECT_NEAR(m.place(a).x, 10.75f, 1e-5f);
  EXPECT_NEAR(m.place(a).y, 5.25f, 1e-5f);
  const int b = m.visit(14.0f, 5.0f);  // 3.26 m from the mean: another place
  EXPECT_EQ(b, 1);
  EXPECT_EQ(m.size(), 2);
  EXPECT_EQ(m.find(13.5f, 5.0f), b);  // the nearest within the radius
  EXPECT_EQ(m.find(30.0f, 30.0f), -1);
  EXPECT_EQ(m.size(), 2) << "find adds nothing";
}

TEST(BranchMemory, PrefersTheExitTakenLeastOftenThenLeastRecently) {
  BranchMemory m = make();
  const int p = m.visit(0.0f, 0.0f);
  EXPECT_EQ(m.prefer(p, 1, 3, 3), 3) << "nothing known: the fallback";
  EXPECT_EQ(m.prefer(p, 1, 3, 1), 1);
  m.note_probe(p, 1, true);
  m.note_taken(p, 1);
  EXPECT_EQ(m.prefer(p, 1, 3, 1), 3) << "1 was taken once, 3 never";
  m.note_probe(p, 3, true);
  m.note_taken(p, 3);
  EXPECT_EQ(m.prefer(p, 1, 3, 3), 1) << "both once: 1 longer ago";
  m.note_taken(p, 1);
  EXPECT_EQ(m.prefer(p, 1, 3, 1), 3) << "1 twice, 3 once";
  EXPECT_EQ(m.place(p).taken[1], 2);
  EXPECT_EQ(m.place(p).taken[3], 1);
}

TEST(BranchMemory, AKnownWallComesLastAndAKnownOpeningBeforeTheUnknown) {
  BranchMemory m = make();
  const int p = m.visit(0.0f, 0.0f);
  m.note_probe(p, 0, false);
  EXPECT_EQ(m.prefer(p, 0, 2, 0), 2) << "0 is a wall";
  EXPECT_EQ(m.prefer(p, 2, 0, 0), 2);
  m.note_probe(p, 2, true);
  EXPECT_EQ(m.prefer(p, 1, 2, 1), 2) << "untaken both: the known opening first";
  // A later probe that finds the wall open (a person moved away) clears the wall bit.
  m.note_probe(p, 0, true);
  EXPECT_EQ(m.place(p).closed, 0u);
  EXPECT_NE(m.place(p).open & 1u, 0u);
  // Even a much-taken exit beats a wall.
  for (int i = 0; i < 5; ++i) m.note_taken(p, 2);
  m.note_probe(p, 3, false);
  EXPECT_EQ(m.prefer(p, 3, 2, 3), 2);
}

TEST(BranchMemory, BadIndicesAreIgnored) {
  BranchMemory m = make();
  m.note_taken(-1, 0);
  m.note_taken(5, 0);  // no such place yet
  m.note_probe(0, 1, true);
  EXPECT_EQ(m.size(), 0);
  const int p = m.visit(1.0f, 1.0f);
  m.note_taken(p, 4);  // no such direction
  m.note_taken(p, -1);
  EXPECT_EQ(m.place(p).taken[0] + m.place(p).taken[1] + m.place(p).taken[2] + m.place(p).taken[3], 0);
  EXPECT_EQ(m.prefer(-1, 1, 3, 3), 3);
  EXPECT_EQ(m.prefer(p, 1, 7, 1), 1);
}

TEST(BranchMemory, FullMemoryRemembersNoNewPlace) {
  BranchMemory m = make(0.5f);
  for (int i = 0; i < kBranchPlaces; ++i) ASSERT_EQ(m.visit(static_cast<float>(i) * 2.0f, 0.0f), i);
  EXPECT_EQ(m.visit(-50.0f, 0.0f), -1);
  EXPECT_EQ(m.size(), kBranchPlaces);
  EXPECT_EQ(m.visit(2.1f, 0.0f), 1) << "known places are still found";
  m.clear();
  EXPECT_EQ(m.size(), 0);
  EXPECT_EQ(m.visit(-50.0f, 0.0f), 0);
}

TEST(BranchMemory, DisabledRemembersNothing) {
  BranchMemory m = make(2.0f, false);
  EXPECT_EQ(m.visit(0.0f, 0.0f), -1);
  EXPECT_EQ(m.find(0.0f, 0.0f), -1);
  EXPECT_EQ(m.size(), 0);
  EXPECT_EQ(m.prefer(-1, 0, 2, 2), 2);
}

}  // namespace
