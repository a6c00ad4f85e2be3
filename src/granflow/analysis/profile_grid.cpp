#include "granflow/analysis/profile_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granflow {

double median_spacing(std::span<const double> z) {
  if (z.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> dz;
  for (std::size_t i = 1; i < z.size(); ++i) dz.push_back(z[i] - z[i - 1]);
  std::nth_element(dz.begin(), dz.begin() + static_cast<std::ptrdiff_t>(dz.size() / 2), dz.end());
  return dz[dz.size() / 2];
}

std::vector<double> gather(std::span<const double> v, std::span<const std::size_t> idx) {
  std::vector<double> out;
  out.reserve(idx.size());
  for (std::size_t i : idx) out.push_back(v[i]);
  return out;
}

std::vector<std::size_t> significant_positive(std::span<const double> v, std::span<const double> sigma,
                                              double min_signal) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (std::isfinite(v[i]) && std::isfinite(sigma[i]) && v[i] > 0.0 && v[i] > min_signal * sigma[i])
      out.push_back(i);
  return out;
}

std::size_t index_of_max(std::span<const double> z, std::span<const double> v, double lo, double hi) {
  std::size_t best = z.size();
  for (std::size_t i = 0; i < z.size(); ++i)
    if (z[i] >= lo && z[i] <= hi && (best == z.size() || v[i] > v[best])) best = i;
  return best;
}

std::vector<std::size_t> first_unbroken_run(std::vector<std::size_t> idx) {
  std::size_t end = idx.empty() ? 0 : 1;
  while (end < idx.size() && idx[end - 1] + 1 == idx[end]) ++end;
  idx.resize(end);
  return idx;
}

std::vector<std::size_t> last_unbroken_run(std::vector<std::size_t> idx) {
  std::size_t begin = idx.empty() ? 0 : idx.size() - 1;
  while (begin > 0 && idx[begin - 1] + 1 == idx[begin]) --begin;
  idx.erase(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(begin));
  return idx;
}

}  // namespace granflow
