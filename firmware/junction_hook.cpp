// SPDX-License-Identifier: MIT
#include "firmware/junction_hook.h"

#include <cstddef>

#if __has_include("core/junction_classifier.h")
#include "core/junction_classifier.h"
#define LRNAV_HAVE_JUNCTION_CLASSIFIER 1
#else
#define LRNAV_HAVE_JUNCTION_CLASSIFIER 0
#endif

namespace lrnav::fw {

#if LRNAV_HAVE_JUNCTION_CLASSIFIER
namespace {
bool classify(void*, const float* entropy, int n, float step_deg, std::array<float, 4>& open_deg, int& n_open) {
  JunctionResult r;
  if (!classify_junction(entropy, n, step_deg, JunctionParams{}, r).ok() || !r.valid) return false;
  n_open = r.n_open < 0 ? 0 : (r.n_open > 4 ? 4 : r.n_open);
  for (int i = 0; i < n_open; ++i) open_deg[static_cast<size_t>(i)] = r.open_deg[static_cast<size_t>(i)];
  return true;
}
}  // namespace

bool junction_classifier_available() { return true; }

bool attach_junction_classifier(explore::ExplorerConfig& cfg) {
  cfg.classify = &classify;
  cfg.classify_ctx = nullptr;
  cfg.scan_at_junction = true;
  return true;
}
#else
bool junction_classifier_available() { return false; }
bool attach_junction_classifier(explore::ExplorerConfig&) { return false; }
#endif

}  // namespace lrnav::fw
