#include "granflow/solver/soft_sphere/overlap_check.hpp"

#include <cassert>
#include <cstring>

#include <immintrin.h>

namespace granflow {

namespace {

// Entry by entry: d, |d|², the radii and the indices of each touching entry.
void check_scalar(PairBatch& b, const Particles& p, ListColumns list, std::uint32_t k, std::uint32_t n) {
  for (std::uint32_t q = k; q < k + n; ++q) {
    const std::uint32_t i = list.first[q];
    const std::uint32_t j = list.neighbor[q];
    const std::uint32_t e = list.entry[q];
    const Vec3 d = p.pos[i] - p.pos[j];
    const double r_i = p.radius[i];
    const double r_j = p.radius[j];
    const double rsum = r_i + r_j;
    const double dist2 = norm2(d);
    if (dist2 >= rsum * rsum) {
      if (list.touched[q] != 0) list.shear[e] = {};
      list.touched[q] = 0;
      continue;
    }
    list.touched[q] = 1;
    const std::size_t m = b.count++;
    b.dx[m] = d.x; b.dy[m] = d.y; b.dz[m] = d.z;
    b.dist2[m] = dist2;
    b.ri[m] = r_i; b.rj[m] = r_j;
    b.i[m] = i; b.j[m] = j; b.entry[m] = e;
  }
}

[[gnu::target("avx512f,avx512vl")]] inline void put(double* slots, __mmask8 touch, __m512d v) {
  _mm512_storeu_pd(slots, _mm512_maskz_compress_pd(touch, v));
}

[[gnu::target("avx512f,avx512vl")]] inline __m512d gather(__mmask8 valid, __m256i index, const double* base) {
  return _mm512_mask_i32gather_pd(_mm512_setzero_pd(), valid, index, base, 8);
}

// The flags of entries [k, k + n) as bits 0..n-1, then `touch` written in their place. A
// full chunk reads and writes its 8 flag bytes at once (bit 0 of each byte).
[[gnu::target("bmi2")]] unsigned swap_flags(std::uint8_t* flags, std::uint32_t n, unsigned touch) {
  constexpr std::uint64_t kLow = 0x0101010101010101ULL;
  if (n == kCheckChunk) {
    std::uint64_t bytes = 0;
    std::memcpy(&bytes, flags, sizeof bytes);
    const auto was = static_cast<unsigned>(_pext_u64(bytes, kLow));
    bytes = _pdep_u64(touch, kLow);
    std::memcpy(flags, &bytes, sizeof bytes);
    return was;
  }
  unsigned was = 0;
  for (std::uint32_t l = 0; l < n; ++l) {
    was |= static_cast<unsigned>(flags[l] & 1u) << l;
    flags[l] = static_cast<std::uint8_t>((touch >> l) & 1u);
  }
  return was;
}

// The same for the chunk's 8 entries at once. Lane l is near entry k + l; the positions are
// gathered as doubles 3 i, 3 i + 1, 3 i + 2 (and the same for j) of the Vec3 array. The
// touching lanes go to slots [count, count + 8) by a register compress and a plain store
// (the memory form of compress is slow on some CPUs); only the first popcount(touch) of
// them are kept.
[[gnu::target("avx512f,avx512vl,bmi2,popcnt")]] void check_avx512(PairBatch& b, const Particles& p, ListColumns list,
                                                                   std::uint32_t k, std::uint32_t n) {
  const auto valid = static_cast<__mmask8>((1u << n) - 1u);
  const __m256i i = _mm256_maskz_loadu_epi32(valid, list.first + k);
  const __m256i j = _mm256_maskz_loadu_epi32(valid, list.neighbor + k);
  const __m256i i3 = _mm256_add_epi32(i, _mm256_add_epi32(i, i));
  const __m256i j3 = _mm256_add_epi32(j, _mm256_add_epi32(j, j));
  const auto* xyz = reinterpret_cast<const double*>(p.pos.data());
  const __m512d dx = _mm512_sub_pd(gather(valid, i3, xyz), gather(valid, j3, xyz));
  const __m512d dy = _mm512_sub_pd(gather(valid, i3, xyz + 1), gather(valid, j3, xyz + 1));
  const __m512d dz = _mm512_sub_pd(gather(valid, i3, xyz + 2), gather(valid, j3, xyz + 2));
  const __m512d r_i = gather(valid, i, p.radius.data());
  const __m512d r_j = gather(valid, j, p.radius.data());
  const __m512d rsum = _mm512_add_pd(r_i, r_j);
  const __m512d dist2 =
      _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
  // Not (|d|² >= rsum²), unordered true: the scalar test's complement, NaN included.
  const __mmask8 touch = _mm512_mask_cmp_pd_mask(valid, dist2, _mm512_mul_pd(rsum, rsum), _CMP_NGE_UQ);

  const std::size_t m = b.count;
  put(b.dx + m, touch, dx);
  put(b.dy + m, touch, dy);
  put(b.dz + m, touch, dz);
  put(b.dist2 + m, touch, dist2);
  put(b.ri + m, touch, r_i);
  put(b.rj + m, touch, r_j);
  const __m256i entry = _mm256_maskz_loadu_epi32(valid, list.entry + k);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.i + m), _mm256_maskz_compress_epi32(touch, i));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.j + m), _mm256_maskz_compress_epi32(touch, j));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.entry + m), _mm256_maskz_compress_epi32(touch, entry));
  b.count = m + static_cast<std::size_t>(_mm_popcnt_u32(touch));

  // Springs of the lanes that broke since the last check, one by one.
  const unsigned was = swap_flags(list.touched + k, n, touch);
  for (unsigned broke = was & ~static_cast<unsigned>(touch) & valid; broke != 0; broke &= broke - 1)
    list.shear[list.entry[k + static_cast<unsigned>(__builtin_ctz(broke))]] = {};
}

// The rest of slots [first, count): velocities, spins, masses and springs. Scalar on every
// level: gathering these too (11 more gathers a chunk for ~1.5 contacts) was slower.
void fill_motion(PairBatch& b, const Particles& p, const Vec3* shear, std::size_t first) {
  for (std::size_t m = first; m < b.count; ++m) {
    const std::uint32_t i = b.i[m];
    const std::uint32_t j = b.j[m];
    const Vec3 dv = p.vel[i] - p.vel[j];
    const Vec3& xi = shear[b.entry[m]];
    b.dvx[m] = dv.x; b.dvy[m] = dv.y; b.dvz[m] = dv.z;
    b.wix[m] = p.omega[i].x; b.wiy[m] = p.omega[i].y; b.wiz[m] = p.omega[i].z;
    b.wjx[m] = p.omega[j].x; b.wjy[m] = p.omega[j].y; b.wjz[m] = p.omega[j].z;
    b.im_sum[m] = p.inv_mass[i] + p.inv_mass[j];
    b.xix[m] = xi.x; b.xiy[m] = xi.y; b.xiz[m] = xi.z;
  }
}

}  // namespace

void check_chunk(SimdLevel level, PairBatch& b, const Particles& p, ListColumns list, std::uint32_t k,
                 std::uint32_t n) {
  assert(n >= 1 && n <= kCheckChunk);
  // The vector version writes 8 slots; an overrun would land in the batch's next array,
  // where ASan cannot see it.
  assert(b.count + kCheckChunk <= PairBatch::kSlots);
  const std::size_t first = b.count;
  if (level == SimdLevel::avx512) check_avx512(b, p, list, k, n);
  else check_scalar(b, p, list, k, n);
  fill_motion(b, p, list.shear, first);
}

}  // namespace granflow
