// SPDX-License-Identifier: MIT
#include "core/calibration.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <string_view>

namespace lrnav {

namespace {

constexpr float kPi = 3.14159265358979f;

enum class Field : uint8_t { gain, offset, variance };

struct FilterKey {
  const char* name;
  float FilterNoise::*member;
  bool positive;
};

constexpr FilterKey kFilterKeys[] = {
    {"filter.sigma_u_theta", &FilterNoise::sigma_u_theta, true},
    {"filter.sigma_u_d", &FilterNoise::sigma_u_d, true},
    {"filter.sigma_w_theta", &FilterNoise::sigma_w_theta, false},
    {"filter.sigma_w_d", &FilterNoise::sigma_w_d, false},
    {"filter.d0_m", &FilterNoise::d0_m, true},
    {"filter.sd_theta0", &FilterNoise::sd_theta0, true},
    {"filter.sd_d0", &FilterNoise::sd_d0, true},
    {"filter.sd_d_dot0", &FilterNoise::sd_d_dot0, true},
    {"filter.speed_sd", &FilterNoise::speed_sd, true},
    {"filter.gate_sigma", &FilterNoise::gate_sigma, false},
    {"filter.huber_k", &FilterNoise::huber_k, false},
    {"filter.outlier_sigma", &FilterNoise::outlier_sigma, true},
    {"filter.outlier_floor_deg", &FilterNoise::outlier_floor_deg, true},
};
constexpr int kFilterKeyCount = static_cast<int>(sizeof(kFilterKeys) / sizeof(kFilterKeys[0]));
// Key slots: 0 = hfov_deg, 1 + 4m + field for the measures, then the filter keys.
constexpr int kKeySlots = 1 + 4 * kMeasures + kFilterKeyCount;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

bool parse_float(std::string_view s, float& out) {
  if (s.empty()) return false;
  if (s.front() == '+') s.remove_prefix(1);
  const char* end = s.data() + s.size();
  auto [p, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && p == end && std::isfinite(out);
}

// Resolves a key to its slot and target; returns -1 for an unknown key.
int resolve(std::string_view key, Calibration& c, float*& target, bool& positive, bool& is_hfov) {
  is_hfov = false;
  positive = false;
  if (key == "hfov_deg") { target = &c.hfov_deg; positive = true; is_hfov = true; return 0; }
  for (int i = 0; i < kFilterKeyCount; ++i) {
    if (key == kFilterKeys[i].name) {
      target = &(c.filter.*kFilterKeys[i].member);
      positive = kFilterKeys[i].positive;
      return 1 + 4 * kMeasures + i;
    }
  }
  const size_t dot = key.rfind('.');
  if (dot == std::string_view::npos) return -1;
  const std::string_view name = key.substr(0, dot), field = key.substr(dot + 1);
  for (int m = 0; m < kMeasures; ++m) {
    if (name != measure_name(static_cast<MeasureId>(m))) continue;
    LinearModel& lm = c.model[static_cast<size_t>(m)];
    if (field == "gain") { target = &lm.gain; return 1 + 4 * m + 0; }
    if (field == "offset") { target = &lm.offset; return 1 + 4 * m + 1; }
    if (field == "variance") { target = &lm.variance; positive = true; return 1 + 4 * m + 2; }
    if (field == "rel_sd") { target = &c.rel_sd[static_cast<size_t>(m)]; return 1 + 4 * m + 3; }
    return -1;
  }
  return -1;
}

// Appends text; returns false when out of room.
struct Writer {
  char* buf;
  size_t cap;
  size_t n = 0;
  bool ok = true;
  void put(std::string_view s) {
    if (!ok || n + s.size() >= cap) { ok = false; return; }
    std::memcpy(buf + n, s.data(), s.size());
    n += s.size();
  }
  void num(float v) {
    char tmp[32];
    auto [p, ec] = std::to_chars(tmp, tmp + sizeof(tmp), v);  // shortest round-trip form
    if (ec != std::errc()) { ok = false; return; }
    put(std::string_view(tmp, static_cast<size_t>(p - tmp)));
  }
  void kv(std::string_view k, float v) { put(k); put(" = "); num(v); put("\n"); }
};

}  // namespace

float pinhole_heading_deg(float col32, float hfov_deg) {
  const float f = 16.0f / std::tan(0.5f * hfov_deg * kPi / 180.0f);
  return std::atan((15.5f - col32) / f) * 180.0f / kPi;
}

Calibration default_calibration() {
  // Generated from firmware/calibration/default-56deg.cal (tests/core/test_calibration.cpp
  // checks that the two agree).
  Calibration c;
  c.hfov_deg = 56.0f;
  c[MeasureId::col_entropy] = {-8.884221f, 14.265431f, 25747.914f};
  c.rel_sd[index_of(MeasureId::col_entropy)] = 0.0f;
  c[MeasureId::col_symmetry] = {-4.86229f, 2.3602812f, 3873.7585f};
  c.rel_sd[index_of(MeasureId::col_symmetry)] = 0.0f;
  c[MeasureId::col_phase] = {0.9094432f, 0.058461495f, 2.3069956f};
  c.rel_sd[index_of(MeasureId::col_phase)] = 0.0f;
  c[MeasureId::col_vp] = {1.7730832f, -2.1989152f, 212.68474f};
  c.rel_sd[index_of(MeasureId::col_vp)] = 0.0f;
  c[MeasureId::col_lights] = {1.0023063f, 0.048238166f, 10.700972f};
  c.rel_sd[index_of(MeasureId::col_lights)] = 0.0f;
  c[MeasureId::dist_ttc] = {1.0f, 0.0f, 0.1f};
  c.rel_sd[index_of(MeasureId::dist_ttc)] = 0.3f;
  c[MeasureId::dist_jeffrey] = {-608.9665f, 28.457518f, 8350.0f};
  c.rel_sd[index_of(MeasureId::dist_jeffrey)] = 0.0f;
  c[MeasureId::dist_entropy] = {-161.11823f, 9.936236f, 8350.0f};
  c.rel_sd[index_of(MeasureId::dist_entropy)] = 0.0f;
  c.filter.sigma_u_theta = 0.2f;
  c.filter.sigma_u_d = 0.005f;
  c.filter.sigma_w_theta = 2.0f;
  c.filter.sigma_w_d = 0.1f;
  c.filter.d0_m = 30.0f;
  c.filter.sd_theta0 = 10.0f;
  c.filter.sd_d0 = 10.0f;
  c.filter.gate_sigma = 0.0f;
  c.filter.outlier_sigma = 0.5f;
  c.filter.outlier_floor_deg = 4.0f;
  return c;
}

Status parse_calibration(const char* text, size_t len, Calibration& out, CalibrationError& err) {
  err = {};
  if (text == nullptr && len > 0) { err.what = "no text"; return Errc::invalid_argument; }
  std::array<bool, kKeySlots> seen{};
  const std::string_view all(text ? text : "", text ? len : 0);
  size_t pos = 0;
  int line = 0;
  while (pos < all.size()) {
    ++line;
    size_t eol = all.find('\n', pos);
    if (eol == std::string_view::npos) eol = all.size();
    std::string_view l = all.substr(pos, eol - pos);
    pos = eol + 1;
    if (const size_t hash = l.find('#'); hash != std::string_view::npos) l = l.substr(0, hash);
    l = trim(l);
    if (l.empty()) continue;
    err.line = line;
    if (l.find('\0') != std::string_view::npos) { err.what = "NUL byte in line"; return Errc::invalid_argument; }
    const size_t eq = l.find('=');
    if (eq == std::string_view::npos) { err.what = "expected 'key = value'"; return Errc::invalid_argument; }
    const std::string_view key = trim(l.substr(0, eq)), val = trim(l.substr(eq + 1));
    if (key.empty()) { err.what = "missing key before '='"; return Errc::invalid_argument; }
    float* target = nullptr;
    bool positive = false, is_hfov = false;
    const int slot = resolve(key, out, target, positive, is_hfov);
    if (slot < 0) { err.what = "unknown key"; return Errc::invalid_argument; }
    if (seen[static_cast<size_t>(slot)]) { err.what = "duplicate key"; return Errc::invalid_argument; }
    seen[static_cast<size_t>(slot)] = true;
    float v = 0.0f;
    if (!parse_float(val, v)) { err.what = "value is not a finite number"; return Errc::invalid_argument; }
    if (positive && !(v > 0.0f)) { err.what = "value must be positive"; return Errc::invalid_argument; }
    if ((key.starts_with("filter.") || key.ends_with(".rel_sd")) && v < 0.0f) { err.what = "value must not be negative"; return Errc::invalid_argument; }
    if (is_hfov && !(v > 10.0f && v < 170.0f)) { err.what = "hfov_deg must be in (10, 170)"; return Errc::invalid_argument; }
    *target = v;
  }
  err.line = 0;
  return {};
}

size_t write_calibration(const Calibration& c, char* buf, size_t cap) {
  if (buf == nullptr || cap == 0) return 0;
  Writer w{buf, cap};
  w.put("# lrnav calibration (core/calibration.h, docs/algorithms/calibration.md)\n");
  w.put("# heading measures: heading_deg = gain * pinhole_deg(column) + offset\n");
  w.put("# distance measures: metres = gain * raw + offset; variance = residual variance\n");
  w.kv("hfov_deg", c.hfov_deg);
  for (int m = 0; m < kMeasures; ++m) {
    const std::string_view name = measure_name(static_cast<MeasureId>(m));
    const LinearModel& lm = c.model[static_cast<size_t>(m)];
    w.put(name); w.put(".gain = "); w.num(lm.gain); w.put("\n");
    w.put(name); w.put(".offset = "); w.num(lm.offset); w.put("\n");
    w.put(name); w.put(".variance = "); w.num(lm.variance); w.put("\n");
    w.put(name); w.put(".rel_sd = "); w.num(c.rel_sd[static_cast<size_t>(m)]); w.put("\n");
  }
  for (const FilterKey& k : kFilterKeys) w.kv(k.name, c.filter.*k.member);
  if (!w.ok) return 0;
  buf[w.n] = '\0';
  return w.n;
}

}  // namespace lrnav
