#include "granflow/neighbor/row_finder.hpp"

#include <algorithm>
#include <array>
#include <cassert>

#include <immintrin.h>

#include "granflow/core/avx2_compress.hpp"

namespace granflow {

namespace {

// The most grains a row can meet: 27 cells of the fullest cell's count.
std::size_t row_bound(const CellGrid& grid) {
  std::uint32_t fullest = 0;
  for (std::size_t c = 0; c < grid.num_cells(); ++c) fullest = std::max(fullest, grid.start(c + 1) - grid.start(c));
  return 27 * std::size_t{fullest};
}

// Lanes of the avx512 compare, and the slack a row keeps after its last kept lane: both
// versions store whole vectors of indices (8 lanes, or 4 for avx2), the kept ones first.
constexpr std::uint32_t kLanes = 8;

// The runs of members [first, last) of the 27 cells around a cell, 9 rows of the grid along x.
struct CellRuns {
  std::uint32_t first[9];
  std::uint32_t last[9];
  int count = 0;
  std::uint32_t members = 0;  // their total length
};

// `c`: the cell's coordinates (RowFinder::cell_coords).
CellRuns runs_around(const CellGrid& grid, const std::array<int, 3>& c) {
  const auto dims = grid.dims();
  const int x_lo = std::max(c[0] - 1, 0);
  const int x_hi = std::min(c[0] + 1, dims[0] - 1);
  CellRuns r;
  for (int cz = std::max(c[2] - 1, 0); cz <= std::min(c[2] + 1, dims[2] - 1); ++cz)
    for (int cy = std::max(c[1] - 1, 0); cy <= std::min(c[1] + 1, dims[1] - 1); ++cy) {
      r.first[r.count] = grid.start(grid.linear(x_lo, cy, cz));
      r.last[r.count] = grid.start(grid.linear(x_hi, cy, cz) + 1);
      r.members += r.last[r.count] - r.first[r.count];
      ++r.count;
    }
  return r;
}

// Row i's kept grains, unsorted, written from `out` (which has runs.members + kLanes slots);
// returns how many. The lanes past a run's end are masked off (their loads read nothing).
[[gnu::target("avx512f,avx512vl,bmi2,popcnt")]] std::size_t find_row_avx512(std::uint32_t i, const Vec3& x_i,
                                                                          double r_i, bool glued_i, double skin,
                                                                          const CellRuns& runs,
                                                                          const std::uint32_t* members,
                                                                          const MemberColumns& c, std::uint32_t* out) {
  const __m512d xi = _mm512_set1_pd(x_i.x);
  const __m512d yi = _mm512_set1_pd(x_i.y);
  const __m512d zi = _mm512_set1_pd(x_i.z);
  const __m512d ri = _mm512_set1_pd(r_i);
  const __m512d sk = _mm512_set1_pd(skin);
  const __m256i iv = _mm256_set1_epi32(static_cast<int>(i));
  const __m512i sign = _mm512_set1_epi64(static_cast<long long>(0x8000000000000000ULL));
  const __mmask8 both_glued_possible = glued_i ? 0xff : 0x00;
  std::size_t n = 0;
  for (int q = 0; q < runs.count; ++q) {
    for (std::uint32_t m = runs.first[q]; m < runs.last[q]; m += kLanes) {
      const auto valid = static_cast<__mmask8>(_bzhi_u32(0xffu, std::min(runs.last[q] - m, kLanes)));
      const __m256i j = _mm256_maskz_loadu_epi32(valid, members + m);
      const __m512d dx = _mm512_sub_pd(xi, _mm512_maskz_loadu_pd(valid, c.x.data() + m));
      const __m512d dy = _mm512_sub_pd(yi, _mm512_maskz_loadu_pd(valid, c.y.data() + m));
      const __m512d dz = _mm512_sub_pd(zi, _mm512_maskz_loadu_pd(valid, c.z.data() + m));
      const __m512d d2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
      const __m512d signed_rj = _mm512_maskz_loadu_pd(valid, c.signed_radius.data() + m);
      const __mmask8 glued_j = _mm512_test_epi64_mask(_mm512_castpd_si512(signed_rj), sign);
      const __m512d rj = _mm512_abs_pd(signed_rj);
      const __m512d reach = _mm512_add_pd(_mm512_add_pd(ri, rj), sk);
      const __mmask8 close = _mm512_cmp_pd_mask(d2, _mm512_mul_pd(reach, reach), _CMP_LT_OQ);
      const __mmask8 after = _mm256_cmpgt_epu32_mask(j, iv);
      const auto keep = static_cast<__mmask8>(valid & close & after & ~(glued_j & both_glued_possible));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + n), _mm256_maskz_compress_epi32(keep, j));
      n += static_cast<std::size_t>(_mm_popcnt_u32(keep));
    }
  }
  return n;
}

// The same in 4 lanes (AVX2): masked loads, the unsigned j > i as a signed compare of both
// sides with the sign bit flipped (AVX2 has no unsigned compare), the glued flag as the
// lanes' sign bits, and the kept lanes moved to the front by a shuffle from a table
// (core/avx2_compress.hpp) and stored whole (up to 3 slots past the kept ones).
[[gnu::target("avx2,popcnt")]] std::size_t find_row_avx2(std::uint32_t i, const Vec3& x_i, double r_i, bool glued_i,
                                                         double skin, const CellRuns& runs,
                                                         const std::uint32_t* members, const MemberColumns& c,
                                                         std::uint32_t* out) {
  constexpr std::uint32_t kLanes4 = 4;
  const __m256d xi = _mm256_set1_pd(x_i.x);
  const __m256d yi = _mm256_set1_pd(x_i.y);
  const __m256d zi = _mm256_set1_pd(x_i.z);
  const __m256d ri = _mm256_set1_pd(r_i);
  const __m256d sk = _mm256_set1_pd(skin);
  const __m256d sign = _mm256_set1_pd(-0.0);
  const __m128i flip = _mm_set1_epi32(static_cast<int>(0x80000000u));
  const __m128i iv = _mm_xor_si128(_mm_set1_epi32(static_cast<int>(i)), flip);
  const __m128i lane = _mm_setr_epi32(0, 1, 2, 3);
  const unsigned both_glued_possible = glued_i ? 0xfu : 0x0u;
  std::size_t n = 0;
  for (int q = 0; q < runs.count; ++q) {
    for (std::uint32_t m = runs.first[q]; m < runs.last[q]; m += kLanes4) {
      const auto left = static_cast<int>(std::min(runs.last[q] - m, kLanes4));
      const __m128i valid32 = _mm_cmpgt_epi32(_mm_set1_epi32(left), lane);
      const __m256i valid64 = _mm256_cvtepi32_epi64(valid32);
      const __m128i j = _mm_maskload_epi32(reinterpret_cast<const int*>(members + m), valid32);
      const __m256d dx = _mm256_sub_pd(xi, _mm256_maskload_pd(c.x.data() + m, valid64));
      const __m256d dy = _mm256_sub_pd(yi, _mm256_maskload_pd(c.y.data() + m, valid64));
      const __m256d dz = _mm256_sub_pd(zi, _mm256_maskload_pd(c.z.data() + m, valid64));
      const __m256d d2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)), _mm256_mul_pd(dz, dz));
      const __m256d signed_rj = _mm256_maskload_pd(c.signed_radius.data() + m, valid64);
      const auto glued_j = static_cast<unsigned>(_mm256_movemask_pd(signed_rj));
      const __m256d reach = _mm256_add_pd(_mm256_add_pd(ri, _mm256_andnot_pd(sign, signed_rj)), sk);
      const auto close = static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(d2, _mm256_mul_pd(reach, reach), _CMP_LT_OQ)));
      const auto after = static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpgt_epi32(_mm_xor_si128(j, flip), iv))));
      const auto valid = static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(valid32)));
      const unsigned keep = valid & close & after & ~(glued_j & both_glued_possible);
      put4(out + n, keep, j);
      n += static_cast<std::size_t>(_mm_popcnt_u32(keep));
    }
  }
  return n;
}

// Sorts a row in place: by insertion when it is short, as rows hold 2-8 entries at the
// usual skins and std::sort's setup cost more than the sort; a large grain among small ones
// can have hundreds, for std::sort.
void sort_short(std::uint32_t* row, std::size_t n) {
  if (n > 32) {
    std::sort(row, row + n);
    return;
  }
  for (std::size_t k = 1; k < n; ++k) {
    const std::uint32_t v = row[k];
    std::size_t m = k;
    for (; m > 0 && row[m - 1] > v; --m) row[m] = row[m - 1];
    row[m] = v;
  }
}

}  // namespace

void MemberColumns::resize(const CellGrid& grid) {
  const std::size_t n = grid.members().size();
  for (auto* v : {&x, &y, &z, &signed_radius}) {
    if (v->capacity() < n) v->reserve(n + n / 16);  // a resize past the capacity doubles it
    v->resize(n);
  }
}

void MemberColumns::fill_part(const Particles& p, const CellGrid& grid, std::size_t begin, std::size_t end) {
  const std::uint32_t* members = grid.members().data();
  for (std::size_t m = begin; m < end; ++m) {
    const std::uint32_t j = members[m];
    assert(p.radius[j] > 0.0);  // the sign is the glued flag
    x[m] = p.pos[j].x;
    y[m] = p.pos[j].y;
    z[m] = p.pos[j].z;
    signed_radius[m] = p.glued[j] != 0 ? -p.radius[j] : p.radius[j];
  }
}

bool row_finder_vectorised(SimdLevel level) { return level != SimdLevel::scalar && cpu_runs(level); }

RowFinder::RowFinder(const Particles& p, double skin, const CellGrid& grid, const MemberColumns& columns,
                     SimdLevel level)
    : p_(p),
      skin_(skin),
      grid_(grid),
      columns_(columns),
      vector_(row_finder_vectorised(level) ? level : SimdLevel::scalar),
      candidate_(vector_ != SimdLevel::scalar ? 0 : row_bound(grid)),
      keep_(candidate_.size()) {}

void RowFinder::append(std::uint32_t i, RowBuffer& out) {
  if (vector_ == SimdLevel::scalar) {
    append_scalar(i, out);
    return;
  }
  const CellRuns runs = runs_around(grid_, cell_coords(i));
  std::uint32_t* row = out.room(runs.members + kLanes);
  const Vec3& x_i = p_.pos[i];
  const bool glued_i = p_.glued[i] != 0;
  const std::uint32_t* members = grid_.members().data();
  const std::size_t n = vector_ == SimdLevel::avx512
                            ? find_row_avx512(i, x_i, p_.radius[i], glued_i, skin_, runs, members, columns_, row)
                            : find_row_avx2(i, x_i, p_.radius[i], glued_i, skin_, runs, members, columns_, row);
  sort_short(row, n);
  out.size += n;
}

void RowFinder::append_scalar(std::uint32_t i, RowBuffer& out) {
  const std::size_t n = gather(i);
  const bool glued_i = p_.glued[i] != 0;
  const Vec3 x_i = p_.pos[i];
  const double r_i = p_.radius[i];
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t j = candidate_[k];
    const double reach = r_i + p_.radius[j] + skin_;
    keep_[k] = static_cast<std::uint8_t>((norm2(x_i - p_.pos[j]) < reach * reach) & !(glued_i && p_.glued[j] != 0));
  }
  std::uint32_t* row = out.room(n);
  std::size_t count = 0;
  for (std::size_t k = 0; k < n; ++k) {
    row[count] = candidate_[k];
    count += keep_[k];
  }
  sort_short(row, count);
  out.size += count;
}

// Row i's cell as coordinates: CellGrid::cell_of of the position it was built from (three
// products, where taking them from its linear index took three integer divisions a row).
std::array<int, 3> RowFinder::cell_coords(std::uint32_t i) const {
  const std::array<int, 3> c = grid_.cell_of(p_.pos[i]);
  assert(grid_.linear(c[0], c[1], c[2]) == grid_.point_cell()[i]);
  return c;
}

// The grains j > i of the 27 cells around i's, into candidate_; returns how many.
std::size_t RowFinder::gather(std::uint32_t i) {
  const auto dims = grid_.dims();
  const std::uint32_t* members = grid_.members().data();
  const std::array<int, 3> c = cell_coords(i);
  std::size_t n = 0;
  for (int dz = -1; dz <= 1; ++dz) {
    const int cz = c[2] + dz;
    if (cz < 0 || cz >= dims[2]) continue;
    for (int dy = -1; dy <= 1; ++dy) {
      const int cy = c[1] + dy;
      if (cy < 0 || cy >= dims[1]) continue;
      for (int dx = -1; dx <= 1; ++dx) {
        const int cx = c[0] + dx;
        if (cx < 0 || cx >= dims[0]) continue;
        const std::size_t cell = grid_.linear(cx, cy, cz);
        const std::uint32_t* first = members + grid_.start(cell);
        const std::uint32_t* last = members + grid_.start(cell + 1);
        if (first == last || last[-1] <= i) continue;
        if (*first <= i) first = std::upper_bound(first, last, i);  // the partners j > i start here
        n = static_cast<std::size_t>(std::copy(first, last, candidate_.data() + n) - candidate_.data());
      }
    }
  }
  return n;
}

}  // namespace granflow
