#include "granflow/solver/contact_dynamics/cd_step.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "granflow/core/error.hpp"
#include "granflow/neighbor/ghosts.hpp"
#include "granflow/solver/contact_dynamics/colouring.hpp"
#include "granflow/solver/contact_dynamics/lane_solve.hpp"
#include "granflow/solver/contact_dynamics/nlgs.hpp"
#include "granflow/solver/contact_dynamics/slab_order.hpp"
#include "granflow/solver/soft_sphere/neighbor_update.hpp"

namespace granflow {

namespace {

void check_fit(const World& w, const ContactDynamicsSettings& s) {
  if (!(s.alert_distance < w.skin))
    throw InputError("contact_dynamics.alert_distance",
                     fmt::format("must be below the neighbour skin ({}), else the list misses candidates", w.skin));
  // A grain touching its own periodic image would be both sides of one contact, which the
  // batched sweep (contact_lanes.hpp) cannot hold: such a period is refused.
  double r_max = 0.0;
  for (std::size_t i = 0; i < w.particles.n_real; ++i) r_max = std::max(r_max, w.particles.radius[i]);
  if (!(w.domain.lx > 2.0 * (r_max + s.alert_distance)))
    throw InputError("domain.lx", fmt::format("the period {} is too short for contact dynamics: a grain of radius {} "
                                              "would touch its own image (needs > {})",
                                              w.domain.lx, r_max, 2.0 * (r_max + s.alert_distance)));
  for (const LoadedBody& b : w.bodies) {
    if (!(b.mass > 0.0) || !std::isfinite(b.mass))
      throw InputError("bodies." + b.name + ".mass", "a loaded body needs a positive finite mass");
    if (std::abs(norm2(b.axis) - 1.0) > 1e-12) throw InputError("bodies." + b.name + ".axis", "must be a unit vector");
  }
}

// Seed of the step's shuffles: from the settings' seed and the world's step counter only.
std::uint64_t step_seed(const ContactDynamicsSettings& s, const World& w) {
  const std::uint64_t seed = s.seed ^ (0xd1b54a32d192ed03ULL * (w.step + 1));
  return seed == 0 ? 1 : seed;
}

// v_free = v^n + dt g for the free grains, V_free = V^n + dt F_applied / M for the bodies.
void free_velocities(const World& w, const ContactDynamicsSettings& s, ContactDynamicsState& st) {
  std::vector<double> body_free(w.bodies.size());
  for (std::size_t b = 0; b < w.bodies.size(); ++b)
    body_free[b] = w.bodies[b].velocity + s.dt * w.bodies[b].applied_force / w.bodies[b].mass;
  load_velocities(w, body_free, st.velocities);
  const Particles& p = w.particles;
  const Vec3 dv = s.dt * w.gravity;
  for (std::size_t i = 0; i < p.n_real; ++i)
    if (p.glued[i] == kFreeGrain) st.velocities.g[i].v += dv;
}

// x^{n+1} = x^n + dt((1-θ) v^n + θ v^{n+1}) and the new velocities into the world; a
// LoadedBody's plane moves with the body.
void integrate(World& w, const ContactDynamicsSettings& s, const ContactDynamicsState& st) {
  Particles& p = w.particles;
  const SolverVelocities& vel = st.velocities;
  const double a = s.dt * (1.0 - s.theta);
  const double b = s.dt * s.theta;
  for (std::size_t i = 0; i < p.n_real; ++i) {
    const std::uint8_t flag = p.glued[i];
    if (flag == kFreeGrain) {
      p.pos[i] += a * st.v_start[i] + b * vel.g[i].v;
      p.vel[i] = vel.g[i].v;
      p.omega[i] = vel.g[i].w;
    } else if (flag == kGluedGrain) {
      p.pos[i] += s.dt * p.vel[i];  // imposed velocity, kept
    } else {
      const auto body = static_cast<std::size_t>(body_of_flag(flag));
      const LoadedBody& lb = w.bodies[body];
      p.pos[i] += (a * lb.velocity + b * vel.body_v[body]) * lb.axis;
      p.vel[i] = vel.body_v[body] * lb.axis;
    }
  }
  for (std::size_t k = 0; k < w.bodies.size(); ++k) {
    displace_body(w, k, a * w.bodies[k].velocity + b * vel.body_v[k]);
    set_body_velocity(w, k, vel.body_v[k]);
  }
}

// Contact forces over the step (r/dt) into the world: bodies, walls, statistics, and every
// real grain's force, m g plus its contacts' r/dt, as the soft-sphere step leaves it (the
// force balance reads the glued grains' share of the base's load from it).
void record_forces(World& w, const ContactSet& set, CdStepReport& report) {
  Particles& p = w.particles;
  const std::size_t nw = w.walls.size();
  w.wall_force.assign(nw, Vec3{});
  w.wall_contact_force.assign(p.n_real * nw, Vec3{});
  for (std::size_t i = 0; i < p.n_real; ++i) p.force[i] = p.mass[i] * w.gravity;
  for (LoadedBody& b : w.bodies) b.contact_force = 0.0;
  const double inv_dt = 1.0 / w.dt;
  for (std::size_t k = 0; k < set.size(); ++k) {
    const CdContact& c = set.hot[k];
    if (c.rn > 0.0) ++report.active;
    const Vec3 f = inv_dt * (c.rn * c.n + c.rt);
    p.force[c.i] += f;
    if (c.body >= 0) {
      LoadedBody& b = w.bodies[static_cast<std::size_t>(c.body)];
      b.contact_force -= dot(b.axis, f);
    }
    if (set.cold[k].kind == CdContactKind::Wall) {
      const std::size_t q = set.cold[k].particle_j;
      w.wall_force[q] -= f;
      w.wall_contact_force[c.i * nw + q] = f;
    } else {
      p.force[c.j] -= f;  // Newton's third law on j (a real grain: images are solved as their owners)
    }
  }
}

// The impulses of this step, as warm-start records keyed by ids.
void store_impulses(const ContactSet& set, ContactDynamicsState& st) {
  st.pair_impulses.clear();
  st.wall_impulses.clear();
  for (std::size_t k = 0; k < set.size(); ++k) {
    const CdContact& c = set.hot[k];
    if (c.rn <= 0.0) continue;
    const Vec3 r = c.rn * c.n + c.rt;
    const CdContactInfo& info = set.cold[k];
    if (info.kind == CdContactKind::Wall) st.wall_impulses.push_back({info.key, r});
    else st.pair_impulses.push_back({info.key, info.i_is_low_id ? r : -r});
  }
  const auto by_key = [](const ImpulseRecord& a, const ImpulseRecord& b) { return a.key < b.key; };
  const auto same = [](const ImpulseRecord& a, const ImpulseRecord& b) { return a.key == b.key; };
  for (auto* v : {&st.pair_impulses, &st.wall_impulses}) {
    // A pair seen twice (two periodic images in a very short cell) keeps its first image.
    std::stable_sort(v->begin(), v->end(), by_key);
    v->erase(std::unique(v->begin(), v->end(), same), v->end());
  }
}

// Largest interpenetration of the step's contacts at the new positions (ghosts are
// stale until the detect stage, so images are taken from their owners).
double max_penetration(World& w, const ContactSet& set, std::uint32_t& grain_id) {
  const Particles& p = w.particles;
  const Vec3 shift{w.domain.lx, 0.0, 0.0};
  const auto position = [&](std::uint32_t k) { return k < p.n_real ? p.pos[k] : p.pos[p.ghost_owner[k - p.n_real]] - shift; };
  double worst = 0.0;
  for (const CdContactInfo& info : set.cold) {
    const double r_i = p.radius[info.particle_i];
    const double gap = info.kind == CdContactKind::Wall
                           ? w.walls[info.particle_j].gap(p.pos[info.particle_i]) - r_i
                           : std::sqrt(norm2(position(info.particle_i) - position(info.particle_j))) - r_i -
                                 p.radius[info.particle_j];
    if (-gap > worst) {
      worst = -gap;
      grain_id = p.id[info.particle_i];
    }
  }
  return worst;
}

void detect(World& w, const ContactDynamicsSettings& s) {
  if (cd_needs_rebuild(w, s.alert_distance)) rebuild_neighbors(w);
  else refresh_ghosts(w.particles, w.domain);
}

void check_blowup(const World& w, const CdStepReport& report, std::uint32_t worst_grain, const ContactDynamicsSettings& s) {
  const Particles& p = w.particles;
  for (std::size_t i = 0; i < p.n_real; ++i)
    if (!is_finite(p.vel[i]) || !is_finite(p.omega[i]) || !is_finite(p.pos[i]))
      throw BlowUpError(fmt::format("contact dynamics, step {}: grain {} has a non-finite position or velocity", w.step,
                                    p.id[i]));
  for (const LoadedBody& b : w.bodies)
    if (!std::isfinite(b.velocity))
      throw BlowUpError(fmt::format("contact dynamics, step {}: body '{}' has a non-finite velocity", w.step, b.name));
  if (report.max_penetration > s.max_penetration)
    throw BlowUpError(fmt::format("contact dynamics, step {}: grain {} interpenetrates by {} <d> (limit "
                                  "contact_dynamics.max_penetration = {})",
                                  w.step, worst_grain, report.max_penetration, s.max_penetration));
}

void count(ContactDynamicsState& st, const CdStepReport& report) {
  CdRunCounters& c = st.counters;
  ++c.steps;
  if (!report.converged) ++c.capped_steps;
  c.total_iterations += static_cast<std::uint64_t>(report.iterations);
  ++c.iteration_histogram[sweep_bin(report.iterations)];
  c.max_penetration = std::max(c.max_penetration, report.max_penetration);
}

// The shadow solve's copies of the step's problem as it stands before the sweeps: what
// run_nlgs reads and writes of the contact set (the records and the group and block
// bounds, not the colouring's scratch), the lanes and the warm-started velocities.
void copy_for_shadow(ContactDynamicsState& st) {
  st.shadow_contacts.hot = st.contacts.hot;
  st.shadow_contacts.group_start = st.contacts.group_start;
  st.shadow_contacts.block_start = st.contacts.block_start;
  st.shadow_contacts.group_block = st.contacts.group_block;
  st.shadow_lanes = st.lanes;
  st.shadow_velocities = st.velocities;
}

// The solve of the step (into `solved`) and, when enabled, the shadow's on the copies (into
// `shadow`), each timed (two clock reads a solve). Nothing of the shadow flows back into the step. The two run in
// turn first by step parity, so that what the first leaves in the caches falls on both
// alike in a run's mean.
void solve(ContactDynamicsState& st, const ContactDynamicsSettings& s, std::uint64_t seed, SimdLevel level,
           std::uint64_t step, NlgsResult& solved, NlgsResult& shadow, CdStepReport& report) {
  using Clock = std::chrono::steady_clock;
  const auto run_own = [&] {
    const auto t0 = Clock::now();
    solved = run_nlgs(st.contacts, st.lanes, st.velocities, s, seed, level, st.focus);
    report.solve_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  };
  if (!s.shadow.enabled) {
    run_own();
    return;
  }
  const auto t0 = Clock::now();
  copy_for_shadow(st);
  const auto run_shadow = [&] {
    const auto t1 = Clock::now();
    shadow = run_nlgs(st.shadow_contacts, st.shadow_lanes, st.shadow_velocities, shadow_settings(s), seed, level,
                      st.shadow_focus);
    report.shadow_seconds += std::chrono::duration<double>(Clock::now() - t1).count();
  };
  report.shadow_seconds = std::chrono::duration<double>(Clock::now() - t0).count();  // the copies
  if (step % 2 == 0) {
    run_shadow();
    run_own();
  } else {
    run_own();
    run_shadow();
  }
}

}  // namespace

bool cd_needs_rebuild(const World& w, double alert_distance) {
  const Particles& p = w.particles;
  if (w.ref_pos.size() != p.n_real) return true;
  const double half = 0.5 * (w.skin - alert_distance);
  const double limit2 = half * half;
  for (std::size_t i = 0; i < p.n_real; ++i)
    if (norm2(p.pos[i] - w.ref_pos[i]) > limit2) return true;
  return false;
}

// The state needs nothing here (a fresh run starts with no impulses); it is in the
// signature so that a later preparation of the solver's scratch has its place.
void cd_prepare(World& w, ContactDynamicsState& /*state*/) {
  w.wall_shear.assign(w.particles.n_real * w.walls.size(), Vec3{});
  Particles& p = w.particles;
  for (std::size_t i = 0; i < p.n_real; ++i) {
    const int b = body_of_flag(p.glued[i]);
    if (b >= 0) p.vel[i] = w.bodies.at(static_cast<std::size_t>(b)).velocity * w.bodies[static_cast<std::size_t>(b)].axis;
  }
  rebuild_neighbors(w);
}

CdStepReport cd_step(World& w, ContactDynamicsState& st, const ContactDynamicsSettings& s) {
  check_fit(w, s);
  w.dt = s.dt;
  Particles& p = w.particles;
  if (w.wall_shear.size() != p.n_real * w.walls.size()) w.wall_shear.assign(p.n_real * w.walls.size(), Vec3{});
  const std::uint64_t seed = step_seed(s, w);
  st.v_start.assign(p.vel.begin(), p.vel.begin() + static_cast<std::ptrdiff_t>(p.n_real));

  ContactSet& set = st.contacts;
  build_contacts(w, s, st.pair_impulses, st.wall_impulses, set);
  free_velocities(w, s, st);
  if (s.order == CdOrder::Slabs) order_in_slabs(set, w, s.alert_distance);
  else colour_contacts(set, st.velocities, s.order == CdOrder::RandomColours ? seed : 0);
  apply_impulses(set, st.velocities);
  pack_lanes(set, st.velocities, st.lanes, pack_width(w.simd));
  CdStepReport report;
  NlgsResult solved, shadow;
  solve(st, s, seed, w.simd, w.step, solved, shadow, report);
  unpack_impulses(st.lanes, set);
  integrate(w, s, st);

  report.iterations = solved.iterations;
  report.error = solved.norms.error;
  report.converged = solved.converged;
  report.shadow_iterations = shadow.iterations;
  report.shadow_error = shadow.norms.error;
  report.shadow_converged = shadow.converged;
  report.contacts = set.size();
  report.colours = set.groups() > 0 ? set.groups() - 1 : 0;
  report.serial = set.groups() > 0 ? set.group_start.back() - set.group_start[set.groups() - 1] : 0;
  record_forces(w, set, report);
  store_impulses(set, st);
  std::uint32_t worst_grain = 0;
  report.max_penetration = max_penetration(w, set, worst_grain);
  w.stats = {report.active, report.max_penetration, worst_grain};
  count(st, report);
  ++w.step;
  w.time += s.dt;
  detect(w, s);
  check_blowup(w, report, worst_grain, s);
  return report;
}

}  // namespace granflow
