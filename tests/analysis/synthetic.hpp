#pragma once
// Synthetic noisy profiles for the analysis tests: Gaussian noise of a known sigma on a
// known curve, reproducible from a seed; independent per bin, or correlated between bins
// as the profiles' sphere kernel correlates them.
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

namespace granflow::test {

struct Noisy {
  std::vector<double> x, y, sigma;
};

// y_i = f(x_i) + N(0, sigma_i), sigma_i = rel |f(x_i)| + abs_floor.
inline Noisy noisy(const std::vector<double>& x, const std::function<double(double)>& f, double rel,
                   double abs_floor, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  Noisy out;
  out.x = x;
  for (double xi : x) {
    const double s = rel * std::abs(f(xi)) + abs_floor;
    out.y.push_back(f(xi) + s * n01(rng));
    out.sigma.push_back(s);
  }
  return out;
}

// Unit-variance noise on bins of width h correlated as the sphere kernel correlates them
// (bin_correlation.hpp): white noise on a grid 16 times finer, smoothed per bin by the slab
// profile of a grain of diameter 1, A(s) = 1 - (2s)^2 for |s| < 1/2 around the bin centre.
inline std::vector<double> kernel_noise(std::size_t bins, double h, std::mt19937_64& rng) {
  constexpr long per_bin = 16;  // fine grid points per bin
  std::normal_distribution<double> n01(0.0, 1.0);
  const double step = h / static_cast<double>(per_bin);
  const auto reach = static_cast<long>(std::ceil(0.5 / step));
  const auto fine = static_cast<long>(bins) * per_bin + 2 * reach;
  std::vector<double> xi(static_cast<std::size_t>(fine));
  for (double& v : xi) v = n01(rng);
  std::vector<double> out(bins);
  for (std::size_t i = 0; i < bins; ++i) {
    const long centre = reach + static_cast<long>(i) * per_bin + per_bin / 2;
    double sum = 0.0, norm = 0.0;
    for (long k = -reach; k <= reach; ++k) {
      const double s = static_cast<double>(k) * step;
      const double w = std::max(0.0, 1.0 - 4.0 * s * s);
      sum += w * xi[static_cast<std::size_t>(centre + k)];
      norm += w * w;
    }
    out[i] = sum / std::sqrt(norm);
  }
  return out;
}

// As noisy(), with the noise of kernel_noise on the bins of width h.
inline Noisy kernel_noisy(const std::vector<double>& x, double h, const std::function<double(double)>& f, double rel,
                          double abs_floor, unsigned seed) {
  std::mt19937_64 rng(seed);
  const std::vector<double> e = kernel_noise(x.size(), h, rng);
  Noisy out;
  out.x = x;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double s = rel * std::abs(f(x[i])) + abs_floor;
    out.y.push_back(f(x[i]) + s * e[i]);
    out.sigma.push_back(s);
  }
  return out;
}

// Bin centres (i + 1/2) h on [0, height).
inline std::vector<double> bin_centres(double height, double h) {
  std::vector<double> z;
  for (int i = 0; (i + 0.5) * h < height; ++i) z.push_back((i + 0.5) * h);
  return z;
}

// Mean and standard deviation of a sample.
inline std::pair<double, double> mean_std(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  double s2 = 0.0;
  for (double x : v) s2 += (x - m) * (x - m);
  return {m, std::sqrt(s2 / static_cast<double>(v.size() - 1))};
}

}  // namespace granflow::test
