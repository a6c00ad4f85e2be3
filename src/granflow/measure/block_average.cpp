#include "granflow/measure/block_average.hpp"

#include <algorithm>
#include <cmath>

namespace granflow {

BlockAverage::BlockAverage(std::size_t dim) : dim_(dim), shift_(dim, 0.0) {}

void BlockAverage::add(std::span<const double> x) {
  if (n_ == 0) shift_.assign(x.begin(), x.end());
  std::vector<double> shifted(dim_);
  for (std::size_t a = 0; a < dim_; ++a) shifted[a] = x[a] - shift_[a];
  ++n_;
  push(std::move(shifted));
}

void BlockAverage::add_zeros(std::uint64_t count) {
  const std::vector<double> zero(dim_, 0.0);
  for (std::uint64_t k = 0; k < count; ++k) add(zero);
}

void BlockAverage::accumulate(Level& level, const std::vector<double>& x) const {
  if (level.sum.empty()) {
    level.sum.assign(dim_, 0.0);
    level.sum_sq.assign(dim_ * (dim_ + 1) / 2, 0.0);
  }
  ++level.blocks;
  std::size_t q = 0;
  for (std::size_t a = 0; a < dim_; ++a) {
    level.sum[a] += x[a];
    for (std::size_t b = a; b < dim_; ++b) level.sum_sq[q++] += x[a] * x[b];
  }
}

// A new block mean enters level k; two consecutive ones make a block mean of level k + 1.
void BlockAverage::push(std::vector<double> x) {
  for (std::size_t k = 0;; ++k) {
    if (levels_.size() <= k) levels_.emplace_back();
    Level& level = levels_[k];
    accumulate(level, x);
    if (!level.has_pending) {
      level.pending = std::move(x);
      level.has_pending = true;
      return;
    }
    for (std::size_t a = 0; a < dim_; ++a) x[a] = 0.5 * (level.pending[a] + x[a]);
    level.has_pending = false;
  }
}

std::vector<double> BlockAverage::mean() const {
  std::vector<double> m(dim_, 0.0);
  for (std::size_t a = 0; a < dim_; ++a) m[a] = mean(a);
  return m;
}

double BlockAverage::mean(std::size_t component) const {
  if (n_ == 0) return 0.0;
  return shift_[component] + levels_[0].sum[component] / static_cast<double>(n_);
}

// s_k^2 of g . x at level k (header), needs at least two blocks: the variance of the mean of
// the n_k b_k samples its whole blocks cover, scaled to all n (n_k b_k / n, as a mean's
// variance goes with 1 / n): at 4 blocks up to a fifth of the samples are left out
// (n < 5 b_k), which would make s_k^2 up to 25 % too large. NaN when the sums are not finite.
double BlockAverage::variance_of_mean(std::size_t k, std::span<const double> g) const {
  const Level& level = levels_[k];
  double y = 0.0, y2 = 0.0;
  std::size_t q = 0;
  for (std::size_t a = 0; a < dim_; ++a) {
    y += g[a] * level.sum[a];
    for (std::size_t b = a; b < dim_; ++b) y2 += (a == b ? 1.0 : 2.0) * g[a] * g[b] * level.sum_sq[q++];
  }
  const double n = static_cast<double>(level.blocks);
  const double covered = std::ldexp(n, static_cast<int>(k)) / static_cast<double>(n_);
  const double var = (y2 - y * y / n) / (n - 1.0) / n * covered;
  return std::isfinite(var) ? std::max(0.0, var) : NAN;
}

// The weighted fit s_k^2 = alpha + beta / b_k of the header, by its normal equations.
double BlockAverage::error(std::span<const double> g) const {
  if (levels_.empty() || levels_[0].blocks < 2) return 0.0;
  double sw = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
  std::size_t fitted = 0;
  for (std::size_t k = 0; k < levels_.size(); ++k) {
    const std::uint64_t nb = levels_[k].blocks;
    if (nb < fit_min_blocks || nb > fit_max_blocks) continue;
    const double w = static_cast<double>(nb - 1);
    const double x = 1.0 / std::ldexp(1.0, static_cast<int>(k));  // 1 / b_k
    const double y = variance_of_mean(k, g);
    sw += w;
    sx += w * x;
    sy += w * y;
    sxx += w * x * x;
    sxy += w * x * y;
    ++fitted;
  }
  if (fitted < 2) return std::sqrt(variance_of_mean(0, g));
  const double det = sw * sxx - sx * sx;
  const double beta = (sw * sxy - sx * sy) / det;
  const double mean = sy / sw;
  if (!(beta < 0.0)) return std::sqrt(mean);
  return std::sqrt((sy - beta * sx) / sw);  // alpha
}

double BlockAverage::error(std::size_t component) const {
  std::vector<double> g(dim_, 0.0);
  g[component] = 1.0;
  return error(g);
}

double BlockAverage::variance_level0(std::size_t a) const {
  if (n_ < 2) return 0.0;
  const Level& l = levels_[0];
  const std::size_t diag = a * (2 * dim_ - a + 1) / 2;  // index of (a, a) in the packed upper triangle
  const double n = static_cast<double>(n_);
  return std::max(0.0, (l.sum_sq[diag] - l.sum[a] * l.sum[a] / n) / (n - 1.0));
}

// Delta method: var f(m) = g^T Cov(m) g with g_a = df/dm_a by a central difference of
// step h_a = 1e-6 (|m_a| + sd_a); a component with no spread gets g_a = 0.
double BlockAverage::error_of(const std::function<double(std::span<const double>)>& f) const {
  std::vector<double> m = mean();
  std::vector<double> g(dim_, 0.0);
  for (std::size_t a = 0; a < dim_; ++a) {
    const double sd = std::sqrt(variance_level0(a));
    if (sd == 0.0) continue;
    const double h = 1e-6 * (std::abs(m[a]) + sd);
    const double keep = m[a];
    m[a] = keep + h;
    const double up = f(m);
    m[a] = keep - h;
    const double down = f(m);
    m[a] = keep;
    g[a] = (up - down) / (2.0 * h);
    if (!std::isfinite(g[a])) g[a] = 0.0;
  }
  return error(g);
}

void BlockAverage::save(ByteSink& out) const {
  out.u64(dim_);
  out.u64(n_);
  out.f64s(shift_);
  out.u64(levels_.size());
  for (const Level& l : levels_) {
    out.u64(l.blocks);
    out.f64s(l.sum);
    out.f64s(l.sum_sq);
    out.f64s(l.pending);
    out.u64(l.has_pending ? 1 : 0);
  }
}

void BlockAverage::load(ByteSource& in) {
  dim_ = in.u64();
  n_ = in.u64();
  shift_ = in.f64s();
  const std::uint64_t nl = in.u64();
  if (shift_.size() != dim_ || nl > 64) throw InputError(in.where(), "run record: malformed block average");
  levels_.assign(nl, Level{});
  for (Level& l : levels_) {
    l.blocks = in.u64();
    l.sum = in.f64s();
    l.sum_sq = in.f64s();
    l.pending = in.f64s();
    l.has_pending = in.u64() != 0;
  }
}

}  // namespace granflow
