#include "granflow/solver/soft_sphere/overlap_check.hpp"

#include <cassert>
#include <cstring>

#include <immintrin.h>

#include "granflow/core/avx2_compress.hpp"
#include "granflow/core/avx2_halves.hpp"

namespace granflow {

namespace {

// Entry by entry: d, |d|², the radii and the indices of each touching entry.
void check_scalar(PairBatch& b, const Particles& p, ListColumns list, std::uint32_t k, std::uint32_t n) {
  for (std::uint32_t q = k; q < k + n; ++q) {
    const std::uint32_t i = list.first[q];
    const std::uint32_t j = list.neighbor[q];
    const Vec3 d = p.pos[i] - p.pos[j];
    const double r_i = p.radius[i];
    const double r_j = p.radius[j];
    const double rsum = r_i + r_j;
    const double dist2 = norm2(d);
    if (dist2 >= rsum * rsum) {
      if (list.touched[q] != 0) list.shear[q] = {};
      list.touched[q] = 0;
      continue;
    }
    list.touched[q] = 1;
    const std::size_t m = b.count++;
    b.dx[m] = d.x; b.dy[m] = d.y; b.dz[m] = d.z;
    b.dist2[m] = dist2;
    b.ri[m] = r_i; b.rj[m] = r_j;
    b.i[m] = i; b.j[m] = j; b.entry[m] = q;
  }
}

[[gnu::target("avx512f,avx512vl")]] inline void put(double* slots, __mmask8 touch, __m512d v) {
  _mm512_storeu_pd(slots, _mm512_maskz_compress_pd(touch, v));
}

// The flags of entries [k, k + n) as bits 0..n-1, then `touch` written in their place, one
// byte at a time.
unsigned swap_flags_bytewise(std::uint8_t* flags, std::uint32_t n, unsigned touch) {
  unsigned was = 0;
  for (std::uint32_t l = 0; l < n; ++l) {
    was |= static_cast<unsigned>(flags[l] & 1u) << l;
    flags[l] = static_cast<std::uint8_t>((touch >> l) & 1u);
  }
  return was;
}

// The same; a full chunk reads and writes its 8 flag bytes at once (bit 0 of each byte).
[[gnu::target("bmi2")]] unsigned swap_flags(std::uint8_t* flags, std::uint32_t n, unsigned touch) {
  constexpr std::uint64_t kLow = 0x0101010101010101ULL;
  if (n != kCheckChunk) return swap_flags_bytewise(flags, n, touch);
  std::uint64_t bytes = 0;
  std::memcpy(&bytes, flags, sizeof bytes);
  const auto was = static_cast<unsigned>(_pext_u64(bytes, kLow));
  bytes = _pdep_u64(touch, kLow);
  std::memcpy(flags, &bytes, sizeof bytes);
  return was;
}

// Zeroes the springs of the lanes that were flagged and no longer touch (few in a step).
void zero_broken(ListColumns list, std::uint32_t k, unsigned was, unsigned touch, unsigned valid) {
  for (unsigned broke = was & ~touch & valid; broke != 0; broke &= broke - 1)
    list.shear[k + static_cast<unsigned>(__builtin_ctz(broke))] = {};
}

// ---- AVX2: the chunk as two halves of four entries -------------------------------------
//
// The same compare as check_avx512, four lanes at a time, on positions and radii loaded
// without gathers. AVX2 has no compress: the touching lanes are moved to the front by
// permutations looked up from the lane mask, then stored whole; the caller's 8 free slots
// take the overhang. The flags go without BMI2: its pext and pdep are microcode on the
// AMD CPUs before Zen 3, which are the AVX2-only ones this level is for.

// The touching uint32 lanes (i, j, entry) go to the front by core/avx2_compress.hpp; the
// double lanes by the overload below.
using granflow::put4;

// The touching lanes of v to the front of slots, one 128-bit half at a time: the low
// half's at slots[0, …), the high half's right after them. Why halves: a permutation
// across the halves (vpermd) is 3 µops at one per 4 cycles on Zen 1 (Agner Fog's tables),
// an in-half one (vpermilpd) a single µop. Control bit 1 of each element picks its lane:
// the first element takes lane 0 if it touches, else lane 1; the second takes lane 1.
[[gnu::target("avx2,popcnt")]] inline void put4(double* slots, unsigned touch, __m256d v) {
  const auto pick = [](unsigned two) { return _mm_set_epi64x(2, (two & 1u) != 0 ? 0 : 2); };
  _mm_storeu_pd(slots, _mm_permutevar_pd(_mm256_castpd256_pd128(v), pick(touch & 3u)));
  _mm_storeu_pd(slots + _mm_popcnt_u32(touch & 3u), _mm_permutevar_pd(_mm256_extractf128_pd(v, 1), pick(touch >> 2)));
}

// Four grains' position and radius as vectors, lane l = grain g[l]. Loads, not gathers
// (Zen 1 runs vgatherdpd as microcode): x and y of two grains as 128-bit pairs in one
// register, unpacked within each half into [x_A x_B | x_C x_D] and the same for y; z and
// r as scalar halves.
struct Grains4 {
  __m256d x, y, z, r;
};

[[gnu::target("avx2")]] inline __m256d scalars4(const double* a, const double* b, const double* c, const double* d) {
  return _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadh_pd(_mm_load_sd(a), b)), _mm_loadh_pd(_mm_load_sd(c), d), 1);
}

[[gnu::target("avx2")]] inline Grains4 load_grains4(const Particles& p, const std::uint32_t (&g)[4]) {
  const auto* xyz = reinterpret_cast<const double*>(p.pos.data());
  const double* a = xyz + 3 * std::size_t{g[0]};
  const double* b = xyz + 3 * std::size_t{g[1]};
  const double* c = xyz + 3 * std::size_t{g[2]};
  const double* d = xyz + 3 * std::size_t{g[3]};
  const __m256d ac = load_halves(a, c), bd = load_halves(b, d);
  const double* r = p.radius.data();
  return {_mm256_unpacklo_pd(ac, bd), _mm256_unpackhi_pd(ac, bd), scalars4(a + 2, b + 2, c + 2, d + 2),
          scalars4(r + g[0], r + g[1], r + g[2], r + g[3])};
}

// Four list indices from `at`; past n (< 4) masked, so that the load stays in bounds. A full
// half is a plain load: the masked one is the slower on Zen 1.
[[gnu::target("avx2")]] inline __m128i load_indices(const std::uint32_t* at, std::uint32_t n, __m128i valid32) {
  if (n == 4) return _mm_loadu_si128(reinterpret_cast<const __m128i*>(at));
  return _mm_maskload_epi32(reinterpret_cast<const int*>(at), valid32);
}

// Entries [k, k + n) with n <= 4 into the slots from b.count; returns their touch bits.
// Lanes past n repeat entry k (their loads stay in bounds) and never touch.
[[gnu::target("avx2,popcnt")]] unsigned check_half_avx2(PairBatch& b, const Particles& p, ListColumns list,
                                                         std::uint32_t k, std::uint32_t n) {
  const __m128i lane = _mm_setr_epi32(0, 1, 2, 3);
  const __m128i valid32 = _mm_cmpgt_epi32(_mm_set1_epi32(static_cast<int>(n)), lane);
  const __m256d valid = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(valid32));
  const __m128i i = load_indices(list.first + k, n, valid32);
  const __m128i j = load_indices(list.neighbor + k, n, valid32);
  // The same indices read again as scalars for the loads below: reading them back from i
  // and j (a store and four reloads) was 3 % slower a step on Zen 1, since these loads
  // run beside the vector ones while the reload waits for them.
  std::uint32_t gi[4], gj[4];
  for (std::uint32_t l = 0; l < 4; ++l) {
    const std::uint32_t q = k + (l < n ? l : 0);
    gi[l] = list.first[q];
    gj[l] = list.neighbor[q];
  }
  const Grains4 a = load_grains4(p, gi), c = load_grains4(p, gj);
  const __m256d dx = _mm256_sub_pd(a.x, c.x);
  const __m256d dy = _mm256_sub_pd(a.y, c.y);
  const __m256d dz = _mm256_sub_pd(a.z, c.z);
  const __m256d r_i = a.r;
  const __m256d r_j = c.r;
  const __m256d rsum = _mm256_add_pd(r_i, r_j);
  const __m256d dist2 =
      _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)), _mm256_mul_pd(dz, dz));
  // Not (|d|² >= rsum²), unordered true: the scalar test's complement, NaN included.
  const __m256d hit = _mm256_and_pd(valid, _mm256_cmp_pd(dist2, _mm256_mul_pd(rsum, rsum), _CMP_NGE_UQ));
  const auto touch = static_cast<unsigned>(_mm256_movemask_pd(hit));

  const std::size_t m = b.count;
  put4(b.dx + m, touch, dx);
  put4(b.dy + m, touch, dy);
  put4(b.dz + m, touch, dz);
  put4(b.dist2 + m, touch, dist2);
  put4(b.ri + m, touch, r_i);
  put4(b.rj + m, touch, r_j);
  put4(b.i + m, touch, i);
  put4(b.j + m, touch, j);
  put4(b.entry + m, touch, _mm_add_epi32(_mm_set1_epi32(static_cast<int>(k)), lane));
  b.count = m + static_cast<std::size_t>(_mm_popcnt_u32(touch));
  return touch;
}

// The flag bytes (0 or 1) of touch masks of eight lanes: byte l of kFlagBytes[mask] is bit l.
struct FlagBytes {
  std::uint64_t of[256];
};

constexpr FlagBytes make_flag_bytes() {
  FlagBytes t{};
  for (unsigned mask = 0; mask < 256; ++mask)
    for (unsigned l = 0; l < 8; ++l) t.of[mask] |= static_cast<std::uint64_t>((mask >> l) & 1u) << (8 * l);
  return t;
}

constexpr FlagBytes kFlagBytes = make_flag_bytes();

// swap_flags for AVX2-only CPUs, whose pext and pdep are microcode: a full chunk's 8 flag
// bytes read as one vector (bit l of the mask: byte l nonzero) and written from a table.
[[gnu::target("avx2")]] unsigned swap_flags_avx2(std::uint8_t* flags, std::uint32_t n, unsigned touch) {
  if (n != kCheckChunk) return swap_flags_bytewise(flags, n, touch);
  const __m128i bytes = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(flags));
  const auto was = static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpgt_epi8(bytes, _mm_setzero_si128()))) & 0xFFu;
  std::memcpy(flags, &kFlagBytes.of[touch], sizeof(std::uint64_t));
  return was;
}

// The same for the chunk's 8 entries at once. Lane l is near entry k + l. The positions
// and radii are loaded as the AVX2 level loads them, four grains at a time (load_grains4),
// and joined into 8-lane vectors: on Zen 5 that check ran 4-7 % faster a step than one
// with eight gathers (vgatherdpd) of x, y, z and r for i and for j (docs/performance.md,
// "On Zen 5, twelfth session"). Lanes past n repeat entry k (in bounds) and are
// masked. The touching lanes go to slots [count, count + 8) by a register compress and a
// plain store (the memory form of compress is slow on some CPUs); only the first
// popcount(touch) of them are kept.
[[gnu::target("avx512f,avx512vl,avx2,bmi2,popcnt")]] inline __m512d join(__m256d lo, __m256d hi) {
  // the masked form: the plain one's undefined source trips g++ 12's -Wuninitialized
  const __m512d wide = _mm512_castpd256_pd512(lo);
  return _mm512_mask_insertf64x4(wide, 0xFF, wide, hi, 1);
}

[[gnu::target("avx512f,avx512vl,avx2,bmi2,popcnt")]] void check_avx512(PairBatch& b, const Particles& p, ListColumns list,
                                                                        std::uint32_t k, std::uint32_t n) {
  const auto valid = static_cast<__mmask8>((1u << n) - 1u);
  const __m256i i = _mm256_maskz_loadu_epi32(valid, list.first + k);
  const __m256i j = _mm256_maskz_loadu_epi32(valid, list.neighbor + k);
  // The indices again as scalars for the loads (as check_half_avx2 reads them).
  std::uint32_t gi[2][4], gj[2][4];
  for (std::uint32_t l = 0; l < 8; ++l) {
    const std::uint32_t q = k + (l < n ? l : 0);
    gi[l / 4][l % 4] = list.first[q];
    gj[l / 4][l % 4] = list.neighbor[q];
  }
  const Grains4 a0 = load_grains4(p, gi[0]), a1 = load_grains4(p, gi[1]);
  const Grains4 c0 = load_grains4(p, gj[0]), c1 = load_grains4(p, gj[1]);
  const __m512d dx = _mm512_sub_pd(join(a0.x, a1.x), join(c0.x, c1.x));
  const __m512d dy = _mm512_sub_pd(join(a0.y, a1.y), join(c0.y, c1.y));
  const __m512d dz = _mm512_sub_pd(join(a0.z, a1.z), join(c0.z, c1.z));
  const __m512d r_i = join(a0.r, a1.r);
  const __m512d r_j = join(c0.r, c1.r);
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
  const __m256i entry = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(k)), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.i + m), _mm256_maskz_compress_epi32(touch, i));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.j + m), _mm256_maskz_compress_epi32(touch, j));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.entry + m), _mm256_maskz_compress_epi32(touch, entry));
  b.count = m + static_cast<std::size_t>(_mm_popcnt_u32(touch));

  zero_broken(list, k, swap_flags(list.touched + k, n, touch), touch, valid);
}

void check_avx2(PairBatch& b, const Particles& p, ListColumns list, std::uint32_t k, std::uint32_t n) {
  const std::uint32_t low = n < 4 ? n : 4;
  unsigned touch = check_half_avx2(b, p, list, k, low);
  if (n > 4) touch |= check_half_avx2(b, p, list, k + 4, n - 4) << 4;
  const unsigned valid = (1u << n) - 1u;
  zero_broken(list, k, swap_flags_avx2(list.touched + k, n, touch), touch, valid);
}

// The rest of slots [first, count): velocities, spins, springs and dashpot coefficients.
// Scalar on every level: gathering these too (11 more gathers a chunk for ~1.5 contacts)
// was slower.
void fill_motion(PairBatch& b, const Particles& p, const Vec3* shear, const double* damping, std::size_t first) {
  for (std::size_t m = first; m < b.count; ++m) {
    const std::uint32_t i = b.i[m];
    const std::uint32_t j = b.j[m];
    const Vec3 dv = p.vel[i] - p.vel[j];
    const std::uint32_t e = b.entry[m];
    const Vec3& xi = shear[e];
    b.dvx[m] = dv.x; b.dvy[m] = dv.y; b.dvz[m] = dv.z;
    b.wix[m] = p.omega[i].x; b.wiy[m] = p.omega[i].y; b.wiz[m] = p.omega[i].z;
    b.wjx[m] = p.omega[j].x; b.wjy[m] = p.omega[j].y; b.wjz[m] = p.omega[j].z;
    b.gamma_n[m] = damping[e];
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
  else if (level == SimdLevel::avx2) check_avx2(b, p, list, k, n);
  else check_scalar(b, p, list, k, n);
  fill_motion(b, p, list.shear, list.damping, first);
}

}  // namespace granflow
