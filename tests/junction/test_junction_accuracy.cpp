// SPDX-License-Identifier: MIT
// Targets of issue 3 on the shared render set: every junction_* sweep and every panorama
// classified correctly, every open direction within 15 degrees of the truth. Prints the
// confusion matrices and the ROC over the minimum separation (docs/accuracy-junction.md).
// Skips when ../shared/datasets/corridor-renders is absent.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/junction_classifier.h"
#include "firmware/junction_sweep.h"

namespace lrnav {
namespace {

const std::string kRenders = std::string(LRNAV_SHARED_DIR) + "/datasets/corridor-renders/";

float circ(float a, float b) {
  float d = std::fabs(std::fmod(a - b + 720.0f, 360.0f));
  return d > 180.0f ? 360.0f - d : d;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::vector<float> number_list(const std::string& s, size_t from) {
  std::vector<float> v;
  const size_t a = s.find('[', from), b = s.find(']', a);
  std::stringstream ss(s.substr(a + 1, b - a - 1));
  std::string tok;
  while (std::getline(ss, tok, ',')) v.push_back(std::stof(tok));
  return v;
}

char string_after(const std::string& s, const std::string& key, size_t from) {
  const size_t k = s.find(key, from);
  const size_t q = s.find('"', s.find(':', k) + 1);
  return s[q + 1];
}

struct Case {
  std::string name;
  char type = '?';
  std::vector<float> open;  // truth, degrees clockwise from sample 0's heading
  std::vector<float> curve;  // entropy per sample
  float step = 0;
  float offset = 0;  // heading of sample 0
};

int type_index(char c) {
  const char* t = "DMLTX";
  for (int i = 0; i < 5; ++i) {
    if (t[i] == c) return i;
  }
  return -1;
}

std::vector<Case> load_sweeps() {
  std::vector<Case> out;
  std::vector<std::string> dirs;
  for (const auto& d : std::filesystem::directory_iterator(kRenders)) {
    const std::string n = d.path().filename().string();
    if (n.rfind("junction_", 0) == 0) dirs.push_back(n);
  }
  std::sort(dirs.begin(), dirs.end());
  for (const std::string& n : dirs) {
    Case c;
    c.name = n;
    const std::string meta = slurp(kRenders + n + "/meta.json");
    c.type = string_after(meta, "\"junction\"", 0);
    std::ifstream t(kRenders + n + "/truth.csv");
    std::string line;
    std::getline(t, line);
    std::getline(t, line);
    const float yaw0 = std::stof(line.substr(line.find(',') + 1));
    for (float o : number_list(meta, meta.find("\"open_yaw_deg\""))) c.open.push_back(std::fmod(o - yaw0 + 720.0f, 360.0f));
    c.step = std::stof(meta.substr(meta.find(':', meta.find("\"step_deg\"")) + 1));
    std::string err;
    EXPECT_TRUE(fw::sweep_entropy(kRenders + n, fw::FrameMeasure::opening, c.curve, err)) << err;
    out.push_back(c);
  }
  return out;
}

std::vector<Case> load_panoramas() {
  std::vector<Case> out;
  const std::string dir = kRenders + "panoramas/";
  const std::string idx = slurp(dir + "index.json");
  for (size_t at = idx.find("\"file\""); at != std::string::npos; at = idx.find("\"file\"", at + 1)) {
    Case c;
    const size_t q = idx.find('"', idx.find(':', at) + 1);
    c.name = idx.substr(q + 1, idx.find('"', q + 1) - q - 1);
    c.type = string_after(idx, "\"junction\"", at);
    c.open = number_list(idx, idx.find("\"open_deg_from_heading\"", at));
    fw::PanoramaOptions po;
    std::string err;
    EXPECT_TRUE(fw::panorama_entropy(dir + c.name, po, c.curve, err)) << err;
    c.step = 360.0f / static_cast<float>(c.curve.size());
    c.offset = 0.5f * c.step - 180.0f;
    out.push_back(c);
  }
  return out;
}

struct Score {
  std::array<std::array<int, 5>, 5> confusion{};  // [truth][predicted]
  int correct = 0;
  float max_dir_err = 0;
  int tp = 0, fp = 0, pos = 0, neg = 0;  // open / closed cardinal directions
};

Score score(const std::vector<Case>& cases, const JunctionParams& p, bool verbose) {
  Score s;
  for (const Case& c : cases) {
    JunctionResult r;
    const Status st = classify_junction(c.curve.data(), static_cast<int>(c.curve.size()), c.step, p, r);
    EXPECT_TRUE(st.ok()) << c.name << ": " << junction_fault_text(r.fault);
    if (!st.ok()) continue;
    std::vector<float> got;
    for (int i = 0; i < r.n_open; ++i) got.push_back(std::fmod(r.open_deg[static_cast<size_t>(i)] + c.offset + 720.0f, 360.0f));
    const int ti = type_index(c.type), pi = type_index(junction_letter(r.type)[0]);
    ++s.confusion[static_cast<size_t>(ti)][static_cast<size_t>(pi)];
    float worst = 0;
    if (ti == pi) {
      ++s.correct;
      for (float o : c.open) {
        float best = 360;
        for (float g : got) best = std::min(best, circ(g, o));
        worst = std::max(worst, best);
      }
      s.max_dir_err = std::max(s.max_dir_err, worst);
    }
    // The four corridor directions of the junction (the grid through the first true opening):
    // positive when open, detected when a found direction lies within 45 degrees.
    for (int k = 0; k < 4; ++k) {
      const float d = std::fmod(c.open[0] + 90.0f * static_cast<float>(k), 360.0f);
      bool open = false, found = false;
      for (float o : c.open) open = open || circ(o, d) < 10.0f;
      for (float g : got) found = found || circ(g, d) < 45.0f;
      (open ? s.pos : s.neg) += 1;
      if (found) (open ? s.tp : s.fp) += 1;
    }
    if (verbose) {
      std::printf("  %-16s truth %c got %s (confidence %.2f), worst direction error %.1f deg:", c.name.c_str(), c.type,
                  junction_letter(r.type), static_cast<double>(r.confidence), static_cast<double>(worst));
      for (float g : got) std::printf(" %.1f", static_cast<double>(g));
      std::printf("\n");
    }
  }
  return s;
}

void print_confusion(const Score& s) {
  std::printf("  truth\\found   D   M   L   T   X\n");
  const char* t = "DMLTX";
  for (size_t i = 0; i < 5; ++i) {
    std::printf("  %c          ", t[i]);
    for (size_t j = 0; j < 5; ++j) std::printf(" %3d", s.confusion[i][j]);
    std::printf("\n");
  }
}

void print_roc(const std::vector<Case>& cases, float prominence) {
  std::printf("  ROC over the minimum separation w, min_prominence %.2f\n  w_deg  TPR    FPR    correct\n",
              static_cast<double>(prominence));
  for (float w = 10.0f; w <= 180.0f; w += 10.0f) {
    JunctionParams p;
    p.min_prominence = prominence;
    p.min_separation_deg = w;
    const Score s = score(cases, p, false);
    std::printf("  %5.0f  %.3f  %.3f  %d/%zu\n", static_cast<double>(w), static_cast<double>(s.tp) / s.pos,
                static_cast<double>(s.fp) / s.neg, s.correct, cases.size());
  }
}

class JunctionAccuracy : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kRenders + "junction_00D")) GTEST_SKIP() << "no shared render set at " << kRenders;
  }
};

TEST_F(JunctionAccuracy, RenderSweepsAllCorrectWithin15Degrees) {
  const std::vector<Case> cases = load_sweeps();
  ASSERT_EQ(cases.size(), 15u);
  std::printf("Rotation sweeps (32x24 opening entropy, default parameters):\n");
  const Score s = score(cases, JunctionParams{}, true);
  print_confusion(s);
  std::printf("  correct %d/%zu, worst open-direction error %.1f deg\n", s.correct, cases.size(),
              static_cast<double>(s.max_dir_err));
  print_roc(cases, JunctionParams{}.min_prominence);
  print_roc(cases, 0.0f);
  EXPECT_EQ(s.correct, static_cast<int>(cases.size()));
  EXPECT_LE(s.max_dir_err, 15.0f);
}

TEST_F(JunctionAccuracy, PanoramasAllCorrectWithin15Degrees) {
  const std::vector<Case> cases = load_panoramas();
  ASSERT_EQ(cases.size(), 15u);
  std::printf("Panoramas (180x30 strip, 14-degree column window, gradient entropy):\n");
  const Score s = score(cases, JunctionParams{}, true);
  print_confusion(s);
  std::printf("  correct %d/%zu, worst open-direction error %.1f deg\n", s.correct, cases.size(),
              static_cast<double>(s.max_dir_err));
  print_roc(cases, JunctionParams{}.min_prominence);
  EXPECT_EQ(s.correct, static_cast<int>(cases.size()));
  EXPECT_LE(s.max_dir_err, 15.0f);
}

}  // namespace
}  // namespace lrnav
