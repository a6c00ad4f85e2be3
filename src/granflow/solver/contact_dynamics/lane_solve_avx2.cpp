#include "granflow/solver/contact_dynamics/lane_solve_avx2.hpp"

#include <cstdint>

#include <immintrin.h>

#include "granflow/core/avx2_halves.hpp"

namespace granflow {

namespace {

constexpr int kHalf = 4;  // lanes of a 256-bit vector of doubles

struct V3 {
  __m256d x, y, z;
};

[[gnu::target("avx2")]] inline __m256d dot(const V3& a, const V3& b) {
  return _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(a.x, b.x), _mm256_mul_pd(a.y, b.y)), _mm256_mul_pd(a.z, b.z));
}

// a × b, in cross()'s order of operations
[[gnu::target("avx2")]] inline V3 cross(const V3& a, const V3& b) {
  return {_mm256_sub_pd(_mm256_mul_pd(a.y, b.z), _mm256_mul_pd(a.z, b.y)),
          _mm256_sub_pd(_mm256_mul_pd(a.z, b.x), _mm256_mul_pd(a.x, b.z)),
          _mm256_sub_pd(_mm256_mul_pd(a.x, b.y), _mm256_mul_pd(a.y, b.x))};
}

[[gnu::target("avx2")]] inline __m256d negate(__m256d a) { return _mm256_xor_pd(a, _mm256_set1_pd(-0.0)); }

// lane ? b : a
[[gnu::target("avx2")]] inline __m256d select(__m256d mask, __m256d a, __m256d b) { return _mm256_blendv_pd(a, b, mask); }

// The records (v, ω, 1/m, 1/I: eight doubles) of four grains as eight field vectors, and back.
//
// Why 128-bit halves: a record is read as four pairs of fields, the pair of grains A, C in
// one register and that of B, D in another ([A₀ A₁ | C₀ C₁], [B₀ B₁ | D₀ D₁]); an in-lane
// unpack then gives the fields [A₀ B₀ | C₀ D₀] and [A₁ B₁ | C₁ D₁]. A full 4 × 4 transpose
// needs vperm2f128 across the two halves, which AMD's Zen 1 runs as 8 µops at one per
// 3 cycles (Agner Fog's tables), 32 of them per half batch; loads into the upper half
// (vinsertf128 from memory) and stores of it (vextractf128) are cheap everywhere. Measured
// on Zen 1: 4.7 % faster a step, not the ~40 % those shuffles would have cost if they had
// set the pace (docs/performance.md).
struct Fields {
  __m256d f[8];
};

// Fields [first, last) (pairs of them) of four grains' records.
[[gnu::target("avx2")]] inline void load_fields(Fields& g, const SolverGrain* grains, const std::uint32_t* index,
                                                int first, int last) {
  const double* rec[kHalf];
  for (int l = 0; l < kHalf; ++l) rec[l] = reinterpret_cast<const double*>(grains + index[l]);
  for (int p = first; p < last; p += 2) {
    const __m256d ac = load_halves(rec[0] + p, rec[2] + p), bd = load_halves(rec[1] + p, rec[3] + p);
    g.f[p] = _mm256_unpacklo_pd(ac, bd);
    g.f[p + 1] = _mm256_unpackhi_pd(ac, bd);
  }
}

// v and ω (fields 0–5); 1/m and 1/I (6, 7) are loaded only for the update, so that they do
// not hold four of the sixteen registers through the solve.
[[gnu::target("avx2")]] inline Fields load_grains(const SolverGrain* grains, const std::uint32_t* index) {
  Fields g;
  load_fields(g, grains, index, 0, 6);
  return g;
}

// Writes back v and ω (pairs 0–2 of each record; 1/m and 1/I, pair 3, never change) of the
// lanes whose bit is set in `mask`.
[[gnu::target("avx2")]] inline void store_grains(const Fields& g, SolverGrain* grains, const std::uint32_t* index,
                                                 unsigned mask) {
  __m256d ac[3], bd[3];  // pair p of grains A and C, B and D
  for (int p = 0; p < 3; ++p) {
    ac[p] = _mm256_unpacklo_pd(g.f[2 * p], g.f[2 * p + 1]);
    bd[p] = _mm256_unpackhi_pd(g.f[2 * p], g.f[2 * p + 1]);
  }
  for (int l = 0; l < kHalf; ++l) {
    if (((mask >> l) & 1u) == 0) continue;
    auto* rec = reinterpret_cast<double*>(grains + index[l]);
    const __m256d* pairs = (l & 1) ? bd : ac;
    for (int p = 0; p < 3; ++p)
      _mm_store_pd(rec + 2 * p, (l & 2) ? _mm256_extractf128_pd(pairs[p], 1) : _mm256_castpd256_pd128(pairs[p]));
  }
}

// What a half's contacts are, loaded once (lanes at `at` = 0 or 4 of the batch's fields).
struct LaneContacts {
  V3 n, rt;
  __m256d rn, arm_i, arm_j, inv_wnn, inv_wtt, mu, bias;
};

[[gnu::target("avx2")]] inline LaneContacts load(const CdLanes& b, int at) {
  return {{_mm256_load_pd(b.nx + at), _mm256_load_pd(b.ny + at), _mm256_load_pd(b.nz + at)},
          {_mm256_load_pd(b.rtx + at), _mm256_load_pd(b.rty + at), _mm256_load_pd(b.rtz + at)},
          _mm256_load_pd(b.rn + at),
          _mm256_load_pd(b.arm_i + at),
          _mm256_load_pd(b.arm_j + at),
          _mm256_load_pd(b.inv_wnn + at),
          _mm256_load_pd(b.inv_wtt + at),
          _mm256_load_pd(b.mu + at),
          _mm256_load_pd(b.bias + at)};
}

struct LaneImpulse {
  __m256d rn;
  V3 rt;
};

// projected_step() of local_solve.hpp on every lane.
[[gnu::target("avx2")]] inline LaneImpulse projected_step(const LaneContacts& c, __m256d un, const V3& ut, __m256d relax) {
  LaneImpulse r;
  // vmaxpd(x, 0) = x > 0 ? x : 0, as std::max(0.0, x) (NaN and -0 give +0)
  r.rn = _mm256_max_pd(_mm256_sub_pd(c.rn, _mm256_mul_pd(_mm256_mul_pd(relax, _mm256_add_pd(un, c.bias)), c.inv_wnn)),
                       _mm256_setzero_pd());
  const __m256d k = _mm256_mul_pd(relax, c.inv_wtt);
  r.rt = {_mm256_sub_pd(c.rt.x, _mm256_mul_pd(ut.x, k)), _mm256_sub_pd(c.rt.y, _mm256_mul_pd(ut.y, k)),
          _mm256_sub_pd(c.rt.z, _mm256_mul_pd(ut.z, k))};
  const __m256d bound = _mm256_mul_pd(c.mu, r.rn);
  const __m256d rt2 = dot(r.rt, r.rt);
  const __m256d slide = _mm256_cmp_pd(rt2, _mm256_mul_pd(bound, bound), _CMP_GT_OQ);
  if (_mm256_movemask_pd(slide) != 0) {
    // computed on every lane, kept on the sliding ones (elsewhere it may be inf or NaN)
    const __m256d s = _mm256_div_pd(bound, _mm256_sqrt_pd(rt2));
    r.rt = {select(slide, r.rt.x, _mm256_mul_pd(r.rt.x, s)), select(slide, r.rt.y, _mm256_mul_pd(r.rt.y, s)),
            select(slide, r.rt.z, _mm256_mul_pd(r.rt.z, s))};
  }
  return r;
}

// All ones in lane l when bit l of `bits` is set.
[[gnu::target("avx2")]] inline __m256d lane_mask(unsigned bits) {
  const __m256i bit = _mm256_setr_epi64x(1, 2, 4, 8);
  return _mm256_castsi256_pd(_mm256_cmpeq_epi64(_mm256_and_si256(_mm256_set1_epi64x(bits), bit), bit));
}

// check_terms() of convergence_norms.hpp on the lanes of `lanes`, for the update c → g,
// stored into lanes at, …, at + 3 of t (0 in the lanes not counted).
[[gnu::target("avx2")]] inline void store_check(LaneTerms& t, int at, __m256d lanes, const LaneContacts& c,
                                                const LaneImpulse& g) {
  const __m256d one = _mm256_set1_pd(1.0), half = _mm256_set1_pd(0.5);
  const __m256d wnn = _mm256_div_pd(one, c.inv_wnn), wtt = _mm256_div_pd(one, c.inv_wtt);
  const __m256d mrn = _mm256_mul_pd(half, _mm256_add_pd(c.rn, g.rn));
  const V3 mrt{_mm256_mul_pd(_mm256_add_pd(c.rt.x, g.rt.x), half), _mm256_mul_pd(_mm256_add_pd(c.rt.y, g.rt.y), half),
               _mm256_mul_pd(_mm256_add_pd(c.rt.z, g.rt.z), half)};
  const __m256d dvn = _mm256_mul_pd(negate(wnn), _mm256_sub_pd(g.rn, c.rn));
  const __m256d nwtt = negate(wtt);
  const V3 dvt{_mm256_mul_pd(_mm256_sub_pd(g.rt.x, c.rt.x), nwtt), _mm256_mul_pd(_mm256_sub_pd(g.rt.y, c.rt.y), nwtt),
               _mm256_mul_pd(_mm256_sub_pd(g.rt.z, c.rt.z), nwtt)};
  const __m256d rr = _mm256_add_pd(_mm256_mul_pd(mrn, mrn), dot(mrt, mrt));
  const __m256d m = _mm256_and_pd(lanes, _mm256_cmp_pd(rr, _mm256_setzero_pd(), _CMP_NEQ_UQ));  // skip rr == 0
  const __m256d dvdv = _mm256_add_pd(_mm256_mul_pd(dvn, dvn), dot(dvt, dvt));
  const __m256d n2 = _mm256_add_pd(_mm256_mul_pd(c.rn, c.rn), _mm256_mul_pd(g.rn, g.rn));
  const __m256d t2 = _mm256_add_pd(dot(c.rt, c.rt), dot(g.rt, g.rt));
  const __m256d wrr = _mm256_mul_pd(half, _mm256_add_pd(_mm256_mul_pd(wnn, n2), _mm256_mul_pd(wtt, t2)));
  const __m256d wrwr = _mm256_mul_pd(
      half, _mm256_add_pd(_mm256_mul_pd(_mm256_mul_pd(wnn, wnn), n2), _mm256_mul_pd(_mm256_mul_pd(wtt, wtt), t2)));
  _mm256_store_pd(t.dvdv + at, _mm256_and_pd(m, dvdv));
  _mm256_store_pd(t.dvdvrr + at, _mm256_and_pd(m, _mm256_mul_pd(dvdv, rr)));
  _mm256_store_pd(t.dvor + at, _mm256_and_pd(m, _mm256_add_pd(_mm256_mul_pd(mrn, dvn), dot(mrt, dvt))));
  _mm256_store_pd(t.wrr + at, _mm256_and_pd(m, wrr));
  _mm256_store_pd(t.wrwr + at, _mm256_and_pd(m, wrwr));
  _mm256_store_pd(t.counted + at, _mm256_and_pd(m, one));
}

// One side's update in solve_contact(): v ± (1/m) dr (+ for i, − for j), ω − k (n × dr)
// with k = a/I.
template <bool kPlus>
[[gnu::target("avx2")]] inline void kick(Fields& g, const V3& dr, const V3& n_x_dr, __m256d k) {
  const __m256d dv[3] = {_mm256_mul_pd(dr.x, g.f[6]), _mm256_mul_pd(dr.y, g.f[6]), _mm256_mul_pd(dr.z, g.f[6])};
  const __m256d dw[3] = {_mm256_mul_pd(n_x_dr.x, k), _mm256_mul_pd(n_x_dr.y, k), _mm256_mul_pd(n_x_dr.z, k)};
  for (int a = 0; a < 3; ++a) {
    g.f[a] = kPlus ? _mm256_add_pd(g.f[a], dv[a]) : _mm256_sub_pd(g.f[a], dv[a]);
    g.f[3 + a] = _mm256_sub_pd(g.f[3 + a], dw[a]);
  }
}

// solve_contact() of local_solve.hpp on lanes at, …, at + 3 of the batch (`bits`: those of
// them that hold a contact). The batch, its terms and the grain records are distinct
// objects: with __restrict the compiler may move the batch's loads across the records'
// stores (1.9 % a step on Zen 1).
template <bool kCheck>
[[gnu::target("avx2")]] void solve_half(CdLanes& __restrict b, int at, unsigned bits, LaneTerms& __restrict terms,
                                        SolverGrain* __restrict grains,
                                        __m256d relax, bool relaxed) {
  Fields gi = load_grains(grains, b.i + at);
  Fields gj = load_grains(grains, b.j + at);
  const LaneContacts c = load(b, at);
  const V3 arm_w{_mm256_add_pd(_mm256_mul_pd(gi.f[3], c.arm_i), _mm256_mul_pd(gj.f[3], c.arm_j)),
                 _mm256_add_pd(_mm256_mul_pd(gi.f[4], c.arm_i), _mm256_mul_pd(gj.f[4], c.arm_j)),
                 _mm256_add_pd(_mm256_mul_pd(gi.f[5], c.arm_i), _mm256_mul_pd(gj.f[5], c.arm_j))};
  const V3 spin = cross(arm_w, c.n);
  const V3 u{_mm256_sub_pd(_mm256_sub_pd(gi.f[0], gj.f[0]), spin.x), _mm256_sub_pd(_mm256_sub_pd(gi.f[1], gj.f[1]), spin.y),
             _mm256_sub_pd(_mm256_sub_pd(gi.f[2], gj.f[2]), spin.z)};
  const __m256d un = dot(u, c.n);
  const V3 ut{_mm256_sub_pd(u.x, _mm256_mul_pd(c.n.x, un)), _mm256_sub_pd(u.y, _mm256_mul_pd(c.n.y, un)),
              _mm256_sub_pd(u.z, _mm256_mul_pd(c.n.z, un))};
  const LaneImpulse r = projected_step(c, un, ut, relax);
  if constexpr (kCheck) {
    const LaneImpulse g = relaxed ? projected_step(c, un, ut, _mm256_set1_pd(1.0)) : r;
    store_check(terms, at, lane_mask(bits), c, g);
  }
  _mm256_store_pd(b.rn + at, r.rn);
  _mm256_store_pd(b.rtx + at, r.rt.x);
  _mm256_store_pd(b.rty + at, r.rt.y);
  _mm256_store_pd(b.rtz + at, r.rt.z);

  const __m256d drn = _mm256_sub_pd(r.rn, c.rn);
  const V3 dr{_mm256_add_pd(_mm256_mul_pd(c.n.x, drn), _mm256_sub_pd(r.rt.x, c.rt.x)),
              _mm256_add_pd(_mm256_mul_pd(c.n.y, drn), _mm256_sub_pd(r.rt.y, c.rt.y)),
              _mm256_add_pd(_mm256_mul_pd(c.n.z, drn), _mm256_sub_pd(r.rt.z, c.rt.z))};
  const V3 n_x_dr = cross(c.n, dr);
  load_fields(gi, grains, b.i + at, 6, 8);
  kick<true>(gi, dr, n_x_dr, _mm256_mul_pd(c.arm_i, gi.f[7]));
  load_fields(gj, grains, b.j + at, 6, 8);
  kick<false>(gj, dr, n_x_dr, _mm256_mul_pd(c.arm_j, gj.f[7]));
  store_grains(gi, grains, b.i + at, bits);
  store_grains(gj, grains, b.j + at, (static_cast<unsigned>(b.write_j) >> at) & 0xFu);
}

// The halves in order: with groups of four (pack_lanes at width 4) the second may depend on
// the first, whose records it then loads after they were stored.
template <bool kCheck>
[[gnu::target("avx2")]] void sweep(CdLanes* first, CdLanes* last, LaneTerms* terms, SolverVelocities& vel, double relax) {
  const __m256d w = _mm256_set1_pd(relax);
  for (CdLanes* b = first; b != last; ++b, ++terms)
    for (int h = 0; h < 2; ++h) {
      const int at = h * kHalf;
      const unsigned bits = (static_cast<unsigned>(b->active) >> at) & 0xFu;
      if (bits != 0) solve_half<kCheck>(*b, at, bits, *terms, vel.g.data(), w, relax != 1.0);
    }
}

}  // namespace

void sweep_lanes_avx2(CdLanes* first, CdLanes* last, LaneTerms* terms, SolverVelocities& vel, double relax, bool check) {
  if (check) sweep<true>(first, last, terms, vel, relax);
  else sweep<false>(first, last, terms, vel, relax);
}

}  // namespace granflow
