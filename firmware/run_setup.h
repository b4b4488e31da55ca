// SPDX-License-Identifier: MIT
// From a validated configuration (firmware/config.h) to what `lrnav run` builds: the
// controller's rates, budgets, timeouts and limits, the perception configuration and
// calibration, and the camera (V4L2 or replay:DIR). Errors name the configuration key.
#pragma once

#include <string>

#include "core/calibration.h"
#include "core/perception.h"
#include "drivers/v4l2/v4l2_camera.h"
#include "firmware/config.h"
#include "firmware/controller.h"

namespace lrnav::fw {

enum class CameraKind { v4l2, replay };

struct RunSetup {
  ControllerConfig controller{};
  ::lrnav::PerceptionConfig perception{};
  Calibration calibration = default_calibration();
  CameraKind camera = CameraKind::v4l2;
  v4l2::V4l2Config v4l2{};
  std::string replay_dir;     // CameraKind::replay
  double camera_fps = 30.0;
  std::string flight_recorder;  // resolved path, "" = none
};

// config_path: the file the configuration came from (relative paths in it are taken from its
// folder). False with "key: message" in err.
bool make_run_setup(const Config& cfg, const std::string& config_path, RunSetup& out, std::string& err);

}  // namespace lrnav::fw
