// SPDX-License-Identifier: MIT
// Hooks the chapter-6 junction classifier (core/junction_classifier.h, when this build has it)
// into the explorer's full-turn junction scans (ExplorerConfig::classify).
#pragma once

#include "core/explorer.h"

namespace lrnav::fw {

// True when core/junction_classifier.h is part of this build.
bool junction_classifier_available();

// Points cfg.classify at the classifier (default parameters) and turns on scan_at_junction.
// false (cfg untouched) when the classifier is not in this build.
bool attach_junction_classifier(explore::ExplorerConfig& cfg);

}  // namespace lrnav::fw
