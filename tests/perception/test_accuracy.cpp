// SPDX-License-Identifier: MIT
// Closed-loop-free accuracy check: `lrnav eval` over the shared render set must keep the
// figures of docs/accuracy.md (issue 2's targets where they are met, the recorded level
// otherwise), so that a regression in any measure, the fusion or the filter fails CI.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "cli_util.h"
#include "firmware/commands.h"

namespace lrnav::test {
namespace {

namespace fs = std::filesystem;

std::map<std::string, double> pooled(const std::string& csv) {
  std::map<std::string, double> m;  // "group/quantity/metric"
  for (const auto& r : csv_rows(csv))
    if (r.size() == 5 && r[0] == "ALL") m[r[1] + "/" + r[2] + "/" + r[3]] = std::stod(r[4]);
  return m;
}

TEST(Accuracy, RenderSetMeetsTheRecordedFigures) {
  const std::string root = renders();
  if (!fs::exists(root + "/drive_00c")) GTEST_SKIP() << "render set not found at " << root;
  std::vector<std::string> args;
  for (const auto& e : fs::directory_iterator(root)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("drive_", 0) == 0 || n.rfind("orient_", 0) == 0) args.push_back(e.path().string());
  }
  ASSERT_EQ(args.size(), 16u) << "10 drives and 6 orientation sweeps expected";
  const std::string out = scratch_dir() + "/eval.csv";
  args.insert(args.end(), {"--csv", out});
  ASSERT_EQ(run(fw::cmd_eval, args), 0);
  const auto m = pooled(slurp(out));
  struct Bound {
    const char* key;
    bool upper;  // value must be <= limit (else >=)
    double limit;
    const char* what;
  };
  // Issue 2's targets are marked [target]; the others are the level docs/accuracy.md
  // records, a regression bound until the target is met.
  const Bound bounds[] = {
#include "accuracy_bounds.inc"
  };
  for (const Bound& b : bounds) {
    auto it = m.find(b.key);
    ASSERT_NE(it, m.end()) << b.key << " missing from lrnav eval's output";
    if (b.upper) EXPECT_LE(it->second, b.limit) << b.key << ": " << b.what;
    else EXPECT_GE(it->second, b.limit) << b.key << ": " << b.what;
  }
}

}  // namespace
}  // namespace lrnav::test
