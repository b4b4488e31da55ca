// SPDX-License-Identifier: MIT
// Error statistics of `lrnav eval`: mean absolute error, 95th percentile of the absolute
// error, sign correctness and median relative error, over pooled samples.
#pragma once

#include <string>
#include <vector>

namespace lrnav::fw {

struct ErrorStats {
  std::vector<double> abs_err;   // |estimate - truth|
  std::vector<double> rel_err;   // |estimate - truth| / truth (distance)
  size_t sign_n = 0, sign_ok = 0;
  size_t frames = 0;             // frames that had a truth value (coverage denominator)

  void add(double est, double truth) { abs_err.push_back(est > truth ? est - truth : truth - est); }
  void add_rel(double est, double truth) {
    const double e = est > truth ? est - truth : truth - est;
    abs_err.push_back(e);
    rel_err.push_back(e / truth);
  }
  void add_sign(double est, double truth) {
    ++sign_n;
    if ((est > 0) == (truth > 0)) ++sign_ok;
  }
  void merge(const ErrorStats& o);
  double mae() const;
  double p95() const;
  double median_rel() const;
  double sign_pct() const { return sign_n ? 100.0 * static_cast<double>(sign_ok) / static_cast<double>(sign_n) : 0.0; }
};

double percentile(std::vector<double> v, double q);  // linear interpolation; 0 for empty

}  // namespace lrnav::fw
