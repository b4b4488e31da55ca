// SPDX-License-Identifier: MIT
#include "firmware/eval_metrics.h"

#include <algorithm>

namespace lrnav::fw {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  if (i + 1 >= v.size()) return v.back();
  const double f = pos - static_cast<double>(i);
  return v[i] * (1.0 - f) + v[i + 1] * f;
}

void ErrorStats::merge(const ErrorStats& o) {
  abs_err.insert(abs_err.end(), o.abs_err.begin(), o.abs_err.end());
  rel_err.insert(rel_err.end(), o.rel_err.begin(), o.rel_err.end());
  sign_n += o.sign_n;
  sign_ok += o.sign_ok;
  frames += o.frames;
}

double ErrorStats::mae() const {
  if (abs_err.empty()) return 0.0;
  double s = 0;
  for (double e : abs_err) s += e;
  return s / static_cast<double>(abs_err.size());
}

double ErrorStats::p95() const { return percentile(abs_err, 0.95); }
double ErrorStats::median_rel() const { return percentile(rel_err, 0.5); }

}  // namespace lrnav::fw
