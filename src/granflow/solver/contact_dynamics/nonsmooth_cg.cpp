#include "granflow/solver/contact_dynamics/nonsmooth_cg.hpp"

#include <cstdlib>
#include <limits>

namespace granflow {

namespace {

constexpr std::size_t kLaneValues = 4 * kLanes;  // rtx, rty, rtz, rn of each lane
constexpr std::size_t kSerialValues = 4;         // rt (3), rn
constexpr std::size_t kGrainValues = 6;          // v (3), ω (3)

// The impulse fields of a batch, in a fixed order: field f of lane l is value f * 8 + l.
double* lane_field(CdLanes& b, std::size_t f) {
  double* fields[] = {b.rtx, b.rty, b.rtz, b.rn};
  return fields[f];
}
const double* lane_field(const CdLanes& b, std::size_t f) {
  const double* fields[] = {b.rtx, b.rty, b.rtz, b.rn};
  return fields[f];
}

double* serial_field(CdContact& c, std::size_t f) {
  double* fields[] = {&c.rt.x, &c.rt.y, &c.rt.z, &c.rn};
  return fields[f];
}

double* grain_field(SolverGrain& g, std::size_t f) {
  double* fields[] = {&g.v.x, &g.v.y, &g.v.z, &g.w.x, &g.w.y, &g.w.z};
  return fields[f];
}

std::size_t serial_begin(const ContactSet& set) { return set.groups() == 0 ? 0 : set.group_start[set.groups() - 1]; }
std::size_t serial_count(const ContactSet& set) { return set.size() - serial_begin(set); }

// One value's update once β is known: prev holds Δ_k on entry and x_k (after the
// extrapolation) on exit; dir goes from p_{k−1} to p_k.
void extrapolate(double& x, double& prev, double& dir, bool use, double beta) {
  const double delta = prev;
  if (use) {
    const double push = beta * dir;
    x += push;
    dir = delta + push;
  } else {
    dir = delta;
  }
  prev = x;
}

// Pass 1 over the serial contacts and the bodies (one thread): Δ into prev; returns Σ Δ²
// of the serial impulses.
double serial_steps(NonsmoothCg& cg, ContactSet& set, SolverVelocities& vel) {
  double norm = 0;
  const std::size_t first = serial_begin(set);
  for (std::size_t k = 0; k < serial_count(set); ++k) {
    for (std::size_t f = 0; f < kSerialValues; ++f) {
      double& prev = cg.serial_prev[k * kSerialValues + f];
      prev = *serial_field(set.hot[first + k], f) - prev;
      norm += prev * prev;
    }
  }
  for (std::size_t b = 0; b < vel.body_v.size(); ++b) cg.body_prev[b] = vel.body_v[b] - cg.body_prev[b];
  return norm;
}

void serial_extrapolate(NonsmoothCg& cg, ContactSet& set, SolverVelocities& vel, bool use, double beta) {
  const std::size_t first = serial_begin(set);
  for (std::size_t k = 0; k < serial_count(set); ++k) {
    for (std::size_t f = 0; f < kSerialValues; ++f) {
      const std::size_t v = k * kSerialValues + f;
      extrapolate(*serial_field(set.hot[first + k], f), cg.serial_prev[v], cg.serial_dir[v], use, beta);
    }
  }
  for (std::size_t b = 0; b < vel.body_v.size(); ++b)
    extrapolate(vel.body_v[b], cg.body_prev[b], cg.body_dir[b], use, beta);
}

}  // namespace

void cg_begin(NonsmoothCg& cg, const ContactLanes& lanes, const ContactSet& set, const SolverVelocities& vel) {
  const auto batches = static_cast<std::ptrdiff_t>(lanes.batch.size());
  const auto grains = static_cast<std::ptrdiff_t>(vel.g.size());
#pragma omp single
  {
    cg.lane_prev.resize(lanes.batch.size() * kLaneValues);
    cg.lane_dir.resize(cg.lane_prev.size());
    cg.batch_norm.resize(lanes.batch.size());
    cg.serial_prev.resize(serial_count(set) * kSerialValues);
    cg.serial_dir.resize(cg.serial_prev.size());
    cg.grain_prev.resize(vel.g.size() * kGrainValues);
    cg.grain_dir.resize(cg.grain_prev.size());
    cg.body_prev.assign(vel.body_v.begin(), vel.body_v.end());
    cg.body_dir.resize(vel.body_v.size());
    const std::size_t first = serial_begin(set);
    for (std::size_t k = 0; k < serial_count(set); ++k) {
      CdContact c = set.hot[first + k];
      for (std::size_t f = 0; f < kSerialValues; ++f) cg.serial_prev[k * kSerialValues + f] = *serial_field(c, f);
    }
    cg.last_norm = std::numeric_limits<double>::infinity();
    cg.have_dir = false;
    cg.restarts = 0;
  }
#pragma omp for schedule(static)
  for (std::ptrdiff_t b = 0; b < batches; ++b) {
    const CdLanes& batch = lanes.batch[static_cast<std::size_t>(b)];
    double* prev = cg.lane_prev.data() + static_cast<std::size_t>(b) * kLaneValues;
    for (std::size_t f = 0; f < 4; ++f) {
      const double* x = lane_field(batch, f);
      for (int l = 0; l < kLanes; ++l) prev[f * kLanes + static_cast<std::size_t>(l)] = x[l];
    }
  }
#pragma omp for schedule(static)
  for (std::ptrdiff_t g = 0; g < grains; ++g) {
    SolverGrain grain = vel.g[static_cast<std::size_t>(g)];
    double* prev = cg.grain_prev.data() + static_cast<std::size_t>(g) * kGrainValues;
    for (std::size_t f = 0; f < kGrainValues; ++f) prev[f] = *grain_field(grain, f);
  }
}

void cg_extrapolate(NonsmoothCg& cg, ContactLanes& lanes, ContactSet& set, SolverVelocities& vel) {
  const auto batches = static_cast<std::ptrdiff_t>(lanes.batch.size());
  const auto grains = static_cast<std::ptrdiff_t>(vel.g.size());
  // pass 1: Δ_k into prev, and the batches' |Δ|² over their contacts (not the padding lanes)
#pragma omp for schedule(static) nowait
  for (std::ptrdiff_t b = 0; b < batches; ++b) {
    const CdLanes& batch = lanes.batch[static_cast<std::size_t>(b)];
    double* prev = cg.lane_prev.data() + static_cast<std::size_t>(b) * kLaneValues;
    double norm = 0;
    for (std::size_t f = 0; f < 4; ++f) {
      const double* x = lane_field(batch, f);
      for (int l = 0; l < kLanes; ++l) {
        double& d = prev[f * kLanes + static_cast<std::size_t>(l)];
        d = x[l] - d;
        if ((batch.active >> l) & 1u) norm += d * d;
      }
    }
    cg.batch_norm[static_cast<std::size_t>(b)] = norm;
  }
#pragma omp for schedule(static)
  for (std::ptrdiff_t g = 0; g < grains; ++g) {
    SolverGrain& grain = vel.g[static_cast<std::size_t>(g)];
    if (grain.im == 0.0) continue;  // glued, body member or wall: never moved by a sweep
    double* prev = cg.grain_prev.data() + static_cast<std::size_t>(g) * kGrainValues;
    for (std::size_t f = 0; f < kGrainValues; ++f) prev[f] = *grain_field(grain, f) - prev[f];
  }
  // β from the sums in batch order, then the serial group and the bodies (one thread)
  bool use = false;
  double beta = 0;
#pragma omp single copyprivate(use, beta)
  {
    double norm = serial_steps(cg, set, vel);
    for (const double n : cg.batch_norm) norm += n;
    beta = norm / cg.last_norm;
    use = cg.have_dir && beta <= 1.0;
    static const int variant = std::getenv("GF_CG_VAR") ? std::atoi(std::getenv("GF_CG_VAR")) : 0;
    if (variant == 1 && cg.have_dir) { use = true; beta = beta > 0.95 ? 0.95 : beta; }
    if (variant == 2 && cg.have_dir) { use = true; beta = 0.5; }
    if (variant == 3 && cg.have_dir) { use = true; beta = 0.8; }
    if (variant == 4 && cg.have_dir) { use = true; beta = std::atof(std::getenv("GF_CG_BETA")); }
    if (cg.have_dir && !use) ++cg.restarts;
    cg.last_norm = norm;
    cg.have_dir = true;
    serial_extrapolate(cg, set, vel, use, beta);
  }
  // pass 2: extrapolate, new directions, x_k as the next step's reference
#pragma omp for schedule(static) nowait
  for (std::ptrdiff_t b = 0; b < batches; ++b) {
    CdLanes& batch = lanes.batch[static_cast<std::size_t>(b)];
    double* prev = cg.lane_prev.data() + static_cast<std::size_t>(b) * kLaneValues;
    double* dir = cg.lane_dir.data() + static_cast<std::size_t>(b) * kLaneValues;
    for (std::size_t f = 0; f < 4; ++f) {
      double* x = lane_field(batch, f);
      for (int l = 0; l < kLanes; ++l) {
        const std::size_t v = f * kLanes + static_cast<std::size_t>(l);
        extrapolate(x[l], prev[v], dir[v], use, beta);
      }
    }
  }
#pragma omp for schedule(static)
  for (std::ptrdiff_t g = 0; g < grains; ++g) {
    SolverGrain& grain = vel.g[static_cast<std::size_t>(g)];
    if (grain.im == 0.0) continue;
    const std::size_t first = static_cast<std::size_t>(g) * kGrainValues;
    for (std::size_t f = 0; f < kGrainValues; ++f)
      extrapolate(*grain_field(grain, f), cg.grain_prev[first + f], cg.grain_dir[first + f], use, beta);
  }
}

}  // namespace granflow
