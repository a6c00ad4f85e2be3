#pragma once
// Mean and statistical error of a correlated time series, by blocking (Flyvbjerg &
// Petersen, J. Chem. Phys. 91, 461 (1989)), done on the fly for a vector of p quantities
// sampled together.
//
// Level k holds the means of consecutive blocks of b_k = 2^k samples. For a linear
// combination y = g . x of the components, the n_k blocks of level k give the estimate of
// the variance of the mean
//     s_k^2 = [sum_b y_b^2 - (sum_b y_b)^2 / n_k] / (n_k (n_k - 1)).
// Correlations make s_k^2 grow with b_k and level off once blocks are much longer than the
// correlation time.
//
// Error rule: s_k^2 extrapolated to infinitely long blocks. For a stationary series of n
// samples whose correlations decay faster than 1/t^2, b Var(block mean) = A (1 - c / b) up
// to terms that vanish once b is several correlation times (A = sigma^2 (1 + 2 sum rho(t)),
// c = 2 sigma^2 sum t rho(t) / A), and then, the blocks' own mean subtracted (with s_k^2
// scaled to all n samples where the whole blocks cover fewer: variance_of_mean),
//     E[s_k^2] = (A / n) (1 - c / b_k - c / n),   Var(mean) = (A / n) (1 - c / n):
// s_k^2 is linear in 1 / b_k and its intercept is the variance of the mean itself. So
// s_k^2 = alpha + beta / b_k is fitted over the levels with 4 to 64 blocks (the longest
// blocks: 4-5 levels from n = 64 on, 2 at n = 8), by least squares weighted by n_k - 1
// (s_k^2 has a relative variance of 2 / (n_k - 1)), and the error is sqrt(alpha). A fitted beta > 0
// (s_k^2 falling with b: no positive correlation at those scales) gives the weighted mean
// of the s_k^2 instead. With fewer than two such levels (n < 8), level 0.
// Why not the plateau of Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989), the rule
// until 2026-12-25: it reads s_k at blocks a few correlation times long, where s_k^2 is
// still a fraction c / b below its limit. On AR(1) series of 1 200 samples with integrated
// correlation times (1 + a) / (1 - a) of 9-79 samples (2 000 series each) it gave
// 0.87-0.60 of the true error (1.96 sigma coverage 90-72 %); this rule gives 1.04-0.89
// (94-88 %), and 1.07 on independent samples (docs/config.md).
//
// Each level keeps the sum of the block means and of their outer products (upper
// triangle), so the error of any smooth function f of the means follows from the delta
// method, g = grad f at the mean: error_of(f). Samples are shifted by the first one before
// accumulation, which keeps the sums of squares free of cancellation.
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "granflow/measure/state_bytes.hpp"

namespace granflow {

class BlockAverage {
 public:
  // The levels fitted: those with fit_min_blocks to fit_max_blocks blocks.
  static constexpr std::uint64_t fit_min_blocks = 4;
  static constexpr std::uint64_t fit_max_blocks = 64;

  explicit BlockAverage(std::size_t dim = 1);

  void add(std::span<const double> x);
  void add(double x) { add(std::span<const double>(&x, 1)); }
  // Adds `count` all-zero samples (a bin that appears late saw nothing before).
  void add_zeros(std::uint64_t count);

  std::size_t dim() const { return dim_; }
  std::uint64_t count() const { return n_; }
  std::vector<double> mean() const;
  double mean(std::size_t component) const;

  // Standard error of g . mean, by the error rule above.
  double error(std::span<const double> gradient) const;
  double error(std::size_t component) const;
  // Standard error of f(mean) by the delta method, grad f by central differences.
  double error_of(const std::function<double(std::span<const double>)>& f) const;

  void save(ByteSink& out) const;
  void load(ByteSource& in);

 private:
  struct Level {
    std::uint64_t blocks = 0;
    std::vector<double> sum;      // sum of block means, dim
    std::vector<double> sum_sq;   // sum of outer products, upper triangle, dim (dim + 1) / 2
    std::vector<double> pending;  // a block waiting for its partner
    bool has_pending = false;
  };
  void push(std::vector<double> x);
  void accumulate(Level& level, const std::vector<double>& x) const;
  double variance_level0(std::size_t component) const;
  double variance_of_mean(std::size_t k, std::span<const double> g) const;

  std::size_t dim_;
  std::uint64_t n_ = 0;
  std::vector<double> shift_;
  std::vector<Level> levels_;
};

}  // namespace granflow
