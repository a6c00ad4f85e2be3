#include "granflow/measure/steady_state.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "granflow/measure/block_average.hpp"

namespace granflow {

namespace {

// Largest deviation of the mean of a quarter of y from the mean of y.
double quarter_spread(std::span<const double> y, double mean) {
  double spread = 0.0;
  const std::size_t n = y.size();
  for (std::size_t q = 0; q < 4; ++q) {
    const std::size_t lo = q * n / 4, hi = (q + 1) * n / 4;
    double sum = 0.0;
    for (std::size_t j = lo; j < hi; ++j) sum += y[j];
    if (hi > lo) spread = std::max(spread, std::abs(sum / static_cast<double>(hi - lo) - mean));
  }
  return spread;
}

}  // namespace

DriftTest drift_test(std::span<const double> t, std::span<const double> y, const SteadyStateSpec& spec) {
  const std::size_t n = t.size();
  DriftTest r;
  if (n < 3) return r;
  double tm = 0.0, ym = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    tm += t[j];
    ym += y[j];
  }
  tm /= static_cast<double>(n);
  ym /= static_cast<double>(n);
  double stt = 0.0, sty = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    stt += (t[j] - tm) * (t[j] - tm);
    sty += (t[j] - tm) * (y[j] - ym);
  }
  r.slope = sty / stt;
  BlockAverage residuals;
  double see = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const double e = y[j] - ym - r.slope * (t[j] - tm);
    see += e * e;
    residuals.add(e);
  }
  const double s2 = see / static_cast<double>(n - 2);
  const double naive = std::sqrt(s2 / static_cast<double>(n));
  const double blocked = residuals.error(0);
  const double inefficiency = naive > 0.0 ? std::max(1.0, (blocked / naive) * (blocked / naive)) : 1.0;
  r.slope_err = std::sqrt(inefficiency * s2 / stt);
  r.change = std::abs(r.slope) * (t[n - 1] - t[0]);
  r.scale = std::max(std::abs(ym), std::sqrt(s2));
  r.spread = quarter_spread(y, ym);
  const double allowed = spec.tolerance * r.scale;
  const double change_bound = (std::abs(r.slope) + spec.change_sigmas * r.slope_err) * (t[n - 1] - t[0]);
  r.steady = std::abs(r.slope) <= spec.sigmas * r.slope_err && change_bound <= allowed && r.spread <= allowed;
  return r;
}

std::vector<std::string> sfd_signal_names(bool with_top) {
  std::vector<std::string> names{"kinetic_translational", "flow_rate"};
  if (with_top) names.emplace_back("top_height");
  return names;
}

SteadyStateDetector::SteadyStateDetector(std::vector<std::string> names, SteadyStateSpec spec)
    : names_(std::move(names)), spec_(spec), values_(names_.size()), last_(names_.size()) {}

bool SteadyStateDetector::add(double time, std::span<const double> values) {
  if (steady_) return false;
  if (!started_) {
    first_time_ = time;
    started_ = true;
  }
  time_.push_back(time);
  for (std::size_t c = 0; c < names_.size(); ++c) values_[c].push_back(values[c]);
  const double slack = 1e-9 * spec_.window;
  while (time - time_.front() > spec_.window + slack) {
    time_.pop_front();
    for (auto& v : values_) v.pop_front();
  }
  if (time - first_time_ < spec_.window - slack || time_.size() < min_samples) return false;
  const std::vector<double> t(time_.begin(), time_.end());
  bool all = true;
  for (std::size_t c = 0; c < names_.size(); ++c) {
    const std::vector<double> y(values_[c].begin(), values_[c].end());
    last_[c] = drift_test(t, y, spec_);
    all = all && last_[c].steady;
  }
  if (!all) return false;
  steady_ = true;
  steady_time_ = time;
  return true;
}

std::string SteadyStateDetector::describe() const {
  std::string out;
  for (std::size_t c = 0; c < names_.size(); ++c) {
    const DriftTest& d = last_[c];
    const double scale = d.scale > 0 ? d.scale : 1.0;
    out += fmt::format("  {}: slope {:.4g} +- {:.3g} per unit time; change over the window {:.3g} and largest "
                       "quarter-mean deviation {:.3g}, relative to {:.4g}\n",
                       names_[c], d.slope, d.slope_err, d.change / scale, d.spread / scale, d.scale);
  }
  return out;
}

void SteadyStateDetector::save(ByteSink& out) const {
  out.u64(names_.size());
  out.u64(started_ ? 1 : 0);
  out.f64(first_time_);
  out.u64(steady_ ? 1 : 0);
  out.f64(steady_time_);
  out.f64s(std::vector<double>(time_.begin(), time_.end()));
  for (const auto& v : values_) out.f64s(std::vector<double>(v.begin(), v.end()));
}

void SteadyStateDetector::load(ByteSource& in) {
  if (in.u64() != names_.size()) throw InputError(in.where(), "run record: steady-state signals differ");
  started_ = in.u64() != 0;
  first_time_ = in.f64();
  steady_ = in.u64() != 0;
  steady_time_ = in.f64();
  const std::vector<double> t = in.f64s();
  time_.assign(t.begin(), t.end());
  for (auto& v : values_) {
    const std::vector<double> y = in.f64s();
    if (y.size() != t.size()) throw InputError(in.where(), "run record: steady-state history malformed");
    v.assign(y.begin(), y.end());
  }
}

}  // namespace granflow
