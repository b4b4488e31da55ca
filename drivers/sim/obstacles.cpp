// SPDX-License-Identifier: MIT
#include "drivers/sim/obstacles.h"

#include <algorithm>
#include <cmath>

namespace lrnav::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Frame2 {
  double cx, cz, fx, fz, rx, rz, hu, hw;
};

Frame2 frame_of(const Footprint& f) {
  const double yaw = f.yaw_deg * kPi / 180.0;
  return {f.x_m, f.z_m, std::sin(yaw), std::cos(yaw), std::cos(yaw), -std::sin(yaw), 0.5 * f.length_m, 0.5 * f.width_m};
}

// Point in the footprint frame (u forward, w right).
void to_local(const Frame2& F, double x, double z, double& u, double& w) {
  const double px = x - F.cx, pz = z - F.cz;
  u = px * F.fx + pz * F.fz;
  w = px * F.rx + pz * F.rz;
}

double point_box_local(double u, double w, double hu, double hw) {
  const double du = std::max(0.0, std::fabs(u) - hu), dw = std::max(0.0, std::fabs(w) - hw);
  return std::hypot(du, dw);
}

double point_segment(double px, double pz, double ax, double az, double bx, double bz) {
  const double vx = bx - ax, vz = bz - az;
  const double l2 = vx * vx + vz * vz;
  double t = l2 > 0 ? ((px - ax) * vx + (pz - az) * vz) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(px - (ax + t * vx), pz - (az + t * vz));
}

// Separating axis test of the footprint against an axis-aligned box.
bool overlaps(const Frame2& F, const Box& b, const double (&corner)[4][2]) {
  double mnx = 1e18, mxx = -1e18, mnz = 1e18, mxz = -1e18;
  for (const auto& c : corner) {
    mnx = std::min(mnx, c[0]); mxx = std::max(mxx, c[0]);
    mnz = std::min(mnz, c[1]); mxz = std::max(mxz, c[1]);
  }
  if (mxx < b.x0 || mnx > b.x1 || mxz < b.z0 || mnz > b.z1) return false;
  // Axes of the footprint: project the box's corners.
  const double bc[4][2] = {{b.x0, b.z0}, {b.x1, b.z0}, {b.x0, b.z1}, {b.x1, b.z1}};
  double mnu = 1e18, mxu = -1e18, mnw = 1e18, mxw = -1e18;
  for (const auto& c : bc) {
    double u, w;
    to_local(F, c[0], c[1], u, w);
    mnu = std::min(mnu, u); mxu = std::max(mxu, u);
    mnw = std::min(mnw, w); mxw = std::max(mxw, w);
  }
  return !(mxu < -F.hu || mnu > F.hu || mxw < -F.hw || mnw > F.hw);
}

double box_clearance(const Footprint& f, const Box& b) {
  const Frame2 F = frame_of(f);
  double corner[4][2];
  for (int i = 0; i < 4; ++i) {
    const double su = (i & 1) ? F.hu : -F.hu, sw = (i & 2) ? F.hw : -F.hw;
    corner[i][0] = F.cx + su * F.fx + sw * F.rx;
    corner[i][1] = F.cz + su * F.fz + sw * F.rz;
  }
  if (overlaps(F, b, corner)) return 0.0;
  double d = 1e18;
  const double bc[4][2] = {{b.x0, b.z0}, {b.x1, b.z0}, {b.x1, b.z1}, {b.x0, b.z1}};
  for (const auto& c : bc) {
    double u, w;
    to_local(F, c[0], c[1], u, w);
    d = std::min(d, point_box_local(u, w, F.hu, F.hw));
  }
  for (const auto& c : corner) {
    for (int k = 0; k < 4; ++k) {
      const auto& a = bc[k];
      const auto& e = bc[(k + 1) % 4];
      d = std::min(d, point_segment(c[0], c[1], a[0], a[1], e[0], e[1]));
    }
  }
  return d;
}

double circle_clearance(const Footprint& f, double x, double z, double r) {
  const Frame2 F = frame_of(f);
  double u, w;
  to_local(F, x, z, u, w);
  return std::max(0.0, point_box_local(u, w, F.hu, F.hw) - r);
}

}  // namespace

void Obstacles::init(const World& world) {
  boxes_ = world.obstacles;
  people_.clear();
  for (const Person& p : world.people) {
    Walker w;
    w.spec = p;
    for (size_t i = 0; i < p.path.size(); ++i) {
      const PathPoint& a = p.path[i];
      const PathPoint& b = p.path[(i + 1) % p.path.size()];
      w.length += std::hypot(b.x - a.x, b.z - a.z);
    }
    locate(w, 0.0, w.x, w.z);
    people_.push_back(w);
  }
}

void Obstacles::locate(Walker& w, double s, double& x, double& z) {
  const auto& path = w.spec.path;
  if (w.length <= 0.0) {
    x = path[0].x;
    z = path[0].z;
    return;
  }
  s = std::fmod(s, w.length);
  if (s < 0) s += w.length;
  for (size_t i = 0; i < path.size(); ++i) {
    const PathPoint& a = path[i];
    const PathPoint& b = path[(i + 1) % path.size()];
    const double l = std::hypot(b.x - a.x, b.z - a.z);
    if (s <= l || i + 1 == path.size()) {
      const double t = l > 0 ? std::min(1.0, s / l) : 0.0;
      x = a.x + t * (b.x - a.x);
      z = a.z + t * (b.z - a.z);
      return;
    }
    s -= l;
  }
}

void Obstacles::advance(double dt_s, const Footprint& robot) {
  for (Walker& w : people_) {
    const double s = w.s + w.dir * w.spec.speed_mps * dt_s;
    double x, z;
    locate(w, s, x, z);
    const double now = circle_clearance(robot, w.x, w.z, w.spec.radius_m);
    const double next = circle_clearance(robot, x, z, w.spec.radius_m);
    if (next < kPersonalDistanceM && next <= now) {  // wait for the robot
      w.waited_s += dt_s;
      if (w.waited_s >= kPatienceS) {  // it does not move: go back the way they came
        w.dir = -w.dir;
        w.waited_s = 0.0;
      }
      continue;
    }
    w.waited_s = 0.0;
    w.s = w.length > 0.0 ? std::fmod(s, w.length) : 0.0;
    if (w.s < 0.0) w.s += w.length;
    w.x = x;
    w.z = z;
  }
}

void Obstacles::person_position(int i, double& x, double& z) const {
  const Walker& w = people_[static_cast<size_t>(i)];
  x = w.x;
  z = w.z;
}

ObstacleHit Obstacles::cast(float ox, float oz, float dx, float dz) const {
  ObstacleHit best;
  best.t = 1e30f;
  constexpr float kEps = 1e-3f;
  for (size_t i = 0; i < boxes_.size(); ++i) {
    const Box& b = boxes_[i];
    // Slab method.
    float t0 = -1e30f, t1 = 1e30f;
    bool xf = false;
    const float lo[2] = {static_cast<float>(b.x0), static_cast<float>(b.z0)};
    const float hi[2] = {static_cast<float>(b.x1), static_cast<float>(b.z1)};
    const float o[2] = {ox, oz}, d[2] = {dx, dz};
    bool miss = false;
    for (int a = 0; a < 2 && !miss; ++a) {
      if (std::fabs(d[a]) < 1e-9f) {
        if (o[a] < lo[a] || o[a] > hi[a]) miss = true;
        continue;
      }
      float ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      if (ta > t0) {
        t0 = ta;
        xf = a == 0;
      }
      t1 = std::min(t1, tb);
      if (t0 > t1) miss = true;
    }
    if (miss || t1 < kEps) continue;
    const float t = t0 > kEps ? t0 : kEps;  // inside the box: hit at once
    if (t < best.t) best = {t, ObstacleKind::box, static_cast<int>(i), static_cast<float>(b.height), xf};
  }
  for (size_t i = 0; i < people_.size(); ++i) {
    const Walker& w = people_[i];
    const float px = static_cast<float>(w.x) - ox, pz = static_cast<float>(w.z) - oz;
    const float r = static_cast<float>(w.spec.radius_m);
    const float along = px * dx + pz * dz;
    const float d2 = px * px + pz * pz - along * along;
    if (d2 > r * r) continue;
    const float h = std::sqrt(r * r - d2);
    float t = along - h;
    if (along + h < kEps) continue;
    if (t < kEps) t = kEps;
    if (t < best.t) best = {t, ObstacleKind::person, static_cast<int>(i), static_cast<float>(w.spec.height_m), false};
  }
  if (best.kind == ObstacleKind::none) best.t = 0.0f;
  return best;
}

double Obstacles::clearance(const Footprint& f) const {
  double d = kNone;
  for (const Box& b : boxes_) d = std::min(d, box_clearance(f, b));
  for (const Walker& w : people_) d = std::min(d, circle_clearance(f, w.x, w.z, w.spec.radius_m));
  return d;
}

}  // namespace lrnav::sim
