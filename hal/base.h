// SPDX-License-Identifier: MIT
// The mobile base as the controller sees it.
// Body frame (REP-103): x forward, y left, theta counter-clockwise, angular velocity
// positive counter-clockwise. (The perception side speaks "positive = turned right";
// the controller converts at this boundary.)
#pragma once

#include <array>
#include <cstdint>

#include "core/status.h"

namespace lrnav::hal {

enum class BaseState : uint8_t {
  disconnected,
  connecting,   // handshake in progress
  connected,    // link up, motors disabled
  enabled,      // link up, motors enabled: velocity commands are obeyed
  fault,        // link up but the base reports a fault (drive fault, e-stop)
  lost,         // link lost; the driver reconnects by itself
};

const char* base_state_name(BaseState s);

struct Odometry {
  double x_m = 0.0;      // integrated pose since connect (or the last reset)
  double y_m = 0.0;
  double theta_rad = 0.0;
  float v_mps = 0.0f;    // measured translational velocity
  float w_radps = 0.0f;  // measured rotational velocity (CCW positive)
  int64_t t_us = 0;      // controller clock time of the reading
};

inline constexpr int kMaxSonars = 16;

struct SonarReading {
  float range_m = 0.0f;
  int64_t t_us = 0;      // when this transducer last reported; 0 = never
  bool valid = false;
};

// Transducer pose on the body (x forward, y left, heading CCW from forward).
struct SonarPose {
  float x_m = 0.0f;
  float y_m = 0.0f;
  float heading_deg = 0.0f;
};

struct BaseStatus {
  BaseState state = BaseState::disconnected;
  bool motors_enabled = false;
  float battery_v = 0.0f;
  bool stall_left = false;
  bool stall_right = false;
  uint8_t bumpers = 0;          // bit per bumper segment, 0 = none pressed
  uint32_t failures = 0;        // link or protocol failures so far
  uint32_t resyncs = 0;         // times the parser had to resynchronise
  int64_t last_rx_us = 0;       // controller clock time of the last valid packet
};

// What the base says it is (Pioneer: the SYNC2 reply's name, class and subclass strings).
struct BaseInfo {
  std::array<char, 32> name{};
  std::array<char, 32> robot_class{};
  std::array<char, 32> subclass{};
};

class Base {
 public:
  virtual ~Base() = default;
  virtual Status open() = 0;                 // connect and handshake
  virtual void close() = 0;                  // stop, disable motors, disconnect
  virtual Status enable_motors(bool on) = 0;
  // Velocity command; the driver clamps to its limits. Motion only once motors are enabled.
  virtual Status command_velocity(float v_mps, float w_radps) = 0;
  // Does the I/O: reads what arrived, sends keep-alives. Call every control tick.
  virtual Status update(int64_t now_us) = 0;
  virtual Odometry odometry() const = 0;
  virtual BaseStatus status() const = 0;
  // Sonar ring; a base without sonars returns 0 from sonar_count().
  virtual int sonar_count() const { return 0; }
  virtual SonarReading sonar(int /*index*/) const { return {}; }
  virtual SonarPose sonar_pose(int /*index*/) const { return {}; }
  // Identity reported by the base once connected; empty strings when it reports none.
  virtual BaseInfo info() const { return {}; }
};

}  // namespace lrnav::hal
