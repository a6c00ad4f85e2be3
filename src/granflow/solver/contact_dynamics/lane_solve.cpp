#include "granflow/solver/contact_dynamics/lane_solve.hpp"

#include <cstddef>
#include <cstdint>

#include <immintrin.h>

#include "granflow/solver/contact_dynamics/lane_solve_avx2.hpp"
#include "granflow/solver/contact_dynamics/local_solve.hpp"

namespace granflow {

// The vector code reads a record as the eight doubles v.x v.y v.z ω.x ω.y ω.z 1/m 1/I.
static_assert(sizeof(Vec3) == 3 * sizeof(double));
static_assert(offsetof(SolverGrain, w) == 3 * sizeof(double) && offsetof(SolverGrain, im) == 6 * sizeof(double) &&
              offsetof(SolverGrain, ii) == 7 * sizeof(double) && sizeof(SolverGrain) == 8 * sizeof(double));

namespace {

// ---- lane by lane: solve_contact on each lane's contact --------------------------------

template <bool kCheck>
void sweep_scalar(CdLanes* first, CdLanes* last, LaneTerms* terms, SolverVelocities& vel, double relax) {
  for (CdLanes* b = first; b != last; ++b, ++terms)
    for_each_lane(*b, [&](int l) {
      CdContact c = lane_contact(*b, l);
      CheckTerms t;
      solve_contact<kCheck>(c, vel, relax, t);
      if constexpr (kCheck) store_terms(*terms, l, t);
      store_impulse(*b, l, c);
    });
}

// ---- AVX-512: one contact per lane ------------------------------------------------------

struct V3 {
  __m512d x, y, z;
};

[[gnu::target("avx512f")]] inline __m512d dot(const V3& a, const V3& b) {
  return _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(a.x, b.x), _mm512_mul_pd(a.y, b.y)), _mm512_mul_pd(a.z, b.z));
}

// a × b, in cross()'s order of operations
[[gnu::target("avx512f")]] inline V3 cross(const V3& a, const V3& b) {
  return {_mm512_sub_pd(_mm512_mul_pd(a.y, b.z), _mm512_mul_pd(a.z, b.y)),
          _mm512_sub_pd(_mm512_mul_pd(a.z, b.x), _mm512_mul_pd(a.x, b.z)),
          _mm512_sub_pd(_mm512_mul_pd(a.x, b.y), _mm512_mul_pd(a.y, b.x))};
}

[[gnu::target("avx512f")]] inline __m512d negate(__m512d a) {
  return _mm512_castsi512_pd(_mm512_xor_si512(_mm512_castpd_si512(a), _mm512_set1_epi64(INT64_MIN)));
}

// Eight rows of eight doubles into eight columns, in place (its own inverse): three rounds
// of two-source shuffles, 24 in all.
[[gnu::target("avx512f")]] inline void transpose8(__m512d (&r)[kLanes]) {
  const __m512d t0 = _mm512_maskz_unpacklo_pd(0xFF, r[0], r[1]), t1 = _mm512_maskz_unpackhi_pd(0xFF, r[0], r[1]);
  const __m512d t2 = _mm512_maskz_unpacklo_pd(0xFF, r[2], r[3]), t3 = _mm512_maskz_unpackhi_pd(0xFF, r[2], r[3]);
  const __m512d t4 = _mm512_maskz_unpacklo_pd(0xFF, r[4], r[5]), t5 = _mm512_maskz_unpackhi_pd(0xFF, r[4], r[5]);
  const __m512d t6 = _mm512_maskz_unpacklo_pd(0xFF, r[6], r[7]), t7 = _mm512_maskz_unpackhi_pd(0xFF, r[6], r[7]);
  const __m512i lo2 = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
  const __m512i hi2 = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  // u0: element 0 of rows 0–3, then element 4 of rows 0–3; u1: elements 1 and 5; …
  const __m512d u0 = _mm512_permutex2var_pd(t0, lo2, t2), u2 = _mm512_permutex2var_pd(t0, hi2, t2);
  const __m512d u1 = _mm512_permutex2var_pd(t1, lo2, t3), u3 = _mm512_permutex2var_pd(t1, hi2, t3);
  const __m512d u4 = _mm512_permutex2var_pd(t4, lo2, t6), u6 = _mm512_permutex2var_pd(t4, hi2, t6);
  const __m512d u5 = _mm512_permutex2var_pd(t5, lo2, t7), u7 = _mm512_permutex2var_pd(t5, hi2, t7);
  const __m512i lo4 = _mm512_setr_epi64(0, 1, 2, 3, 8, 9, 10, 11);
  const __m512i hi4 = _mm512_setr_epi64(4, 5, 6, 7, 12, 13, 14, 15);
  r[0] = _mm512_permutex2var_pd(u0, lo4, u4);
  r[4] = _mm512_permutex2var_pd(u0, hi4, u4);
  r[1] = _mm512_permutex2var_pd(u1, lo4, u5);
  r[5] = _mm512_permutex2var_pd(u1, hi4, u5);
  r[2] = _mm512_permutex2var_pd(u2, lo4, u6);
  r[6] = _mm512_permutex2var_pd(u2, hi4, u6);
  r[3] = _mm512_permutex2var_pd(u3, lo4, u7);
  r[7] = _mm512_permutex2var_pd(u3, hi4, u7);
}

// What a batch's contacts are, loaded once.
struct LaneContacts {
  V3 n, rt;
  __m512d rn, arm_i, arm_j, inv_wnn, inv_wtt, mu, bias;
};

[[gnu::target("avx512f")]] inline LaneContacts load(const CdLanes& b) {
  return {{_mm512_load_pd(b.nx), _mm512_load_pd(b.ny), _mm512_load_pd(b.nz)},
          {_mm512_load_pd(b.rtx), _mm512_load_pd(b.rty), _mm512_load_pd(b.rtz)},
          _mm512_load_pd(b.rn),
          _mm512_load_pd(b.arm_i),
          _mm512_load_pd(b.arm_j),
          _mm512_load_pd(b.inv_wnn),
          _mm512_load_pd(b.inv_wtt),
          _mm512_load_pd(b.mu),
          _mm512_load_pd(b.bias)};
}

struct LaneImpulse {
  __m512d rn;
  V3 rt;
};

// projected_step() of local_solve.hpp on every lane.
[[gnu::target("avx512f")]] inline LaneImpulse projected_step(const LaneContacts& c, __m512d un, const V3& ut,
                                                             __m512d relax) {
  LaneImpulse r;
  r.rn = _mm512_maskz_max_pd(0xFF, _mm512_sub_pd(c.rn, _mm512_mul_pd(_mm512_mul_pd(relax, _mm512_add_pd(un, c.bias)), c.inv_wnn)),
                       _mm512_setzero_pd());  // max(x, 0) = x > 0 ? x : 0, as std::max(0.0, x)
  const __m512d k = _mm512_mul_pd(relax, c.inv_wtt);
  r.rt = {_mm512_sub_pd(c.rt.x, _mm512_mul_pd(ut.x, k)), _mm512_sub_pd(c.rt.y, _mm512_mul_pd(ut.y, k)),
          _mm512_sub_pd(c.rt.z, _mm512_mul_pd(ut.z, k))};
  const __m512d bound = _mm512_mul_pd(c.mu, r.rn);
  const __mmask8 slide = _mm512_cmp_pd_mask(dot(r.rt, r.rt), _mm512_mul_pd(bound, bound), _CMP_GT_OQ);
  if (slide != 0) {
    const __m512d s = _mm512_maskz_div_pd(slide, bound, _mm512_maskz_sqrt_pd(slide, dot(r.rt, r.rt)));
    r.rt = {_mm512_mask_mul_pd(r.rt.x, slide, r.rt.x, s), _mm512_mask_mul_pd(r.rt.y, slide, r.rt.y, s),
            _mm512_mask_mul_pd(r.rt.z, slide, r.rt.z, s)};
  }
  return r;
}

// check_terms() of convergence_norms.hpp on the lanes in `lanes`, for the update c → g,
// stored into t (0 in the lanes not counted).
[[gnu::target("avx512f")]] inline void store_check(LaneTerms& t, __mmask8 lanes, const LaneContacts& c,
                                                   const LaneImpulse& g) {
  const __m512d one = _mm512_set1_pd(1.0), half = _mm512_set1_pd(0.5);
  const __m512d wnn = _mm512_div_pd(one, c.inv_wnn), wtt = _mm512_div_pd(one, c.inv_wtt);
  const __m512d mrn = _mm512_mul_pd(half, _mm512_add_pd(c.rn, g.rn));
  const V3 mrt{_mm512_mul_pd(_mm512_add_pd(c.rt.x, g.rt.x), half), _mm512_mul_pd(_mm512_add_pd(c.rt.y, g.rt.y), half),
               _mm512_mul_pd(_mm512_add_pd(c.rt.z, g.rt.z), half)};
  const __m512d dvn = _mm512_mul_pd(negate(wnn), _mm512_sub_pd(g.rn, c.rn));
  const __m512d nwtt = negate(wtt);
  const V3 dvt{_mm512_mul_pd(_mm512_sub_pd(g.rt.x, c.rt.x), nwtt), _mm512_mul_pd(_mm512_sub_pd(g.rt.y, c.rt.y), nwtt),
               _mm512_mul_pd(_mm512_sub_pd(g.rt.z, c.rt.z), nwtt)};
  const __m512d rr = _mm512_add_pd(_mm512_mul_pd(mrn, mrn), dot(mrt, mrt));
  const __mmask8 m = _mm512_mask_cmp_pd_mask(lanes, rr, _mm512_setzero_pd(), _CMP_NEQ_UQ);  // skip rr == 0
  const __m512d dvdv = _mm512_add_pd(_mm512_mul_pd(dvn, dvn), dot(dvt, dvt));
  const __m512d n2 = _mm512_add_pd(_mm512_mul_pd(c.rn, c.rn), _mm512_mul_pd(g.rn, g.rn));
  const __m512d t2 = _mm512_add_pd(dot(c.rt, c.rt), dot(g.rt, g.rt));
  const __m512d wrr = _mm512_mul_pd(half, _mm512_add_pd(_mm512_mul_pd(wnn, n2), _mm512_mul_pd(wtt, t2)));
  const __m512d wrwr = _mm512_mul_pd(
      half, _mm512_add_pd(_mm512_mul_pd(_mm512_mul_pd(wnn, wnn), n2), _mm512_mul_pd(_mm512_mul_pd(wtt, wtt), t2)));
  _mm512_store_pd(t.dvdv, _mm512_maskz_mov_pd(m, dvdv));
  _mm512_store_pd(t.dvdvrr, _mm512_maskz_mov_pd(m, _mm512_mul_pd(dvdv, rr)));
  _mm512_store_pd(t.dvor, _mm512_maskz_mov_pd(m, _mm512_add_pd(_mm512_mul_pd(mrn, dvn), dot(mrt, dvt))));
  _mm512_store_pd(t.wrr, _mm512_maskz_mov_pd(m, wrr));
  _mm512_store_pd(t.wrwr, _mm512_maskz_mov_pd(m, wrwr));
  _mm512_store_pd(t.counted, _mm512_maskz_mov_pd(m, one));
}

// One side's update in solve_contact(): v ± (1/m) dr (+ for i, − for j), ω − k (n × dr)
// with k = a/I. g holds the side's field vectors (v, ω, 1/m, 1/I).
template <bool kPlus>
[[gnu::target("avx512f")]] inline void kick(__m512d (&g)[kLanes], const V3& dr, const V3& n_x_dr, __m512d k) {
  const __m512d dv[3] = {_mm512_mul_pd(dr.x, g[6]), _mm512_mul_pd(dr.y, g[6]), _mm512_mul_pd(dr.z, g[6])};
  const __m512d dw[3] = {_mm512_mul_pd(n_x_dr.x, k), _mm512_mul_pd(n_x_dr.y, k), _mm512_mul_pd(n_x_dr.z, k)};
  for (int a = 0; a < 3; ++a) {
    g[a] = kPlus ? _mm512_add_pd(g[a], dv[a]) : _mm512_sub_pd(g[a], dv[a]);
    g[3 + a] = _mm512_sub_pd(g[3 + a], dw[a]);
  }
}

// solve_contact() of local_solve.hpp on the batch's lanes (no LoadedBody contact here).
template <bool kCheck>
[[gnu::target("avx512f")]] void solve_batch(CdLanes& b, LaneTerms& terms, SolverGrain* grains, __m512d relax,
                                            bool relaxed) {
  __m512d gi[kLanes], gj[kLanes];
  for (int l = 0; l < kLanes; ++l) {
    gi[l] = _mm512_load_pd(reinterpret_cast<const double*>(grains + b.i[l]));
    gj[l] = _mm512_load_pd(reinterpret_cast<const double*>(grains + b.j[l]));
  }
  transpose8(gi);  // gi[0..2] = v, gi[3..5] = ω, gi[6] = 1/m, gi[7] = 1/I of each lane's i
  transpose8(gj);
  const LaneContacts c = load(b);
  const V3 arm_w{_mm512_add_pd(_mm512_mul_pd(gi[3], c.arm_i), _mm512_mul_pd(gj[3], c.arm_j)),
                 _mm512_add_pd(_mm512_mul_pd(gi[4], c.arm_i), _mm512_mul_pd(gj[4], c.arm_j)),
                 _mm512_add_pd(_mm512_mul_pd(gi[5], c.arm_i), _mm512_mul_pd(gj[5], c.arm_j))};
  const V3 spin = cross(arm_w, c.n);
  const V3 u{_mm512_sub_pd(_mm512_sub_pd(gi[0], gj[0]), spin.x), _mm512_sub_pd(_mm512_sub_pd(gi[1], gj[1]), spin.y),
             _mm512_sub_pd(_mm512_sub_pd(gi[2], gj[2]), spin.z)};
  const __m512d un = dot(u, c.n);
  const V3 ut{_mm512_sub_pd(u.x, _mm512_mul_pd(c.n.x, un)), _mm512_sub_pd(u.y, _mm512_mul_pd(c.n.y, un)),
              _mm512_sub_pd(u.z, _mm512_mul_pd(c.n.z, un))};
  const LaneImpulse r = projected_step(c, un, ut, relax);
  if constexpr (kCheck) {
    const LaneImpulse g = relaxed ? projected_step(c, un, ut, _mm512_set1_pd(1.0)) : r;
    store_check(terms, b.active, c, g);
  }
  _mm512_store_pd(b.rn, r.rn);
  _mm512_store_pd(b.rtx, r.rt.x);
  _mm512_store_pd(b.rty, r.rt.y);
  _mm512_store_pd(b.rtz, r.rt.z);

  const __m512d drn = _mm512_sub_pd(r.rn, c.rn);
  const V3 dr{_mm512_add_pd(_mm512_mul_pd(c.n.x, drn), _mm512_sub_pd(r.rt.x, c.rt.x)),
              _mm512_add_pd(_mm512_mul_pd(c.n.y, drn), _mm512_sub_pd(r.rt.y, c.rt.y)),
              _mm512_add_pd(_mm512_mul_pd(c.n.z, drn), _mm512_sub_pd(r.rt.z, c.rt.z))};
  const V3 n_x_dr = cross(c.n, dr);
  kick<true>(gi, dr, n_x_dr, _mm512_mul_pd(c.arm_i, gi[7]));
  kick<false>(gj, dr, n_x_dr, _mm512_mul_pd(c.arm_j, gj[7]));
  transpose8(gi);
  transpose8(gj);
  for (int l = 0; l < kLanes; ++l) {
    if ((b.active >> l) & 1u) _mm512_store_pd(reinterpret_cast<double*>(grains + b.i[l]), gi[l]);
    if ((b.write_j >> l) & 1u) _mm512_store_pd(reinterpret_cast<double*>(grains + b.j[l]), gj[l]);
  }
}

template <bool kCheck>
[[gnu::target("avx512f")]] void sweep_avx512(CdLanes* first, CdLanes* last, LaneTerms* terms, SolverVelocities& vel,
                                             double relax) {
  const __m512d w = _mm512_set1_pd(relax);
  for (CdLanes* b = first; b != last; ++b, ++terms) solve_batch<kCheck>(*b, *terms, vel.g.data(), w, relax != 1.0);
}

}  // namespace

void sweep_lanes(SimdLevel level, ContactLanes& lanes, std::size_t block, SolverVelocities& vel, double relax,
                 bool check) {
  // Groups of four hold dependent halves, which one eight-lane step would solve at once:
  // an AVX-512 CPU sweeps them with the AVX2 code, which goes half after half.
  if (level == SimdLevel::avx512 && lanes.width != kLanes) level = SimdLevel::avx2;
  CdLanes* first = lanes.batch.data() + lanes.batch_start[block];
  CdLanes* last = lanes.batch.data() + lanes.batch_start[block + 1];
  LaneTerms* terms = lanes.terms.data() + lanes.batch_start[block];
  if (level == SimdLevel::avx512) {
    if (check) sweep_avx512<true>(first, last, terms, vel, relax);
    else sweep_avx512<false>(first, last, terms, vel, relax);
  } else if (level == SimdLevel::avx2) {
    sweep_lanes_avx2(first, last, terms, vel, relax, check);
  } else {
    if (check) sweep_scalar<true>(first, last, terms, vel, relax);
    else sweep_scalar<false>(first, last, terms, vel, relax);
  }
}

}  // namespace granflow
