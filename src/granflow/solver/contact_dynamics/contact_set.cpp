#include "granflow/solver/contact_dynamics/contact_set.hpp"

#include <algorithm>
#include <cmath>

#include "granflow/solver/contact_dynamics/cd_state.hpp"

namespace granflow {

namespace {

// Gap bias of the penetration policy (docs/contact_dynamics.md, "Penetration"): with
// g_pred = g^n + (1-θ) dt u_n^n, Signorini reads 0 ≤ r_n ⊥ u_n^{n+1} + max(g_pred, 0)/(θ dt) ≥ 0.
double gap_bias(double gap, double un_start, const ContactDynamicsSettings& s) {
  const double g_pred = gap + (1.0 - s.theta) * s.dt * un_start;
  return std::max(g_pred, 0.0) / (s.theta * s.dt);
}

// Warm start: the stored world-frame impulse on i projected onto this step's frame and cone.
void warm_start(CdContact& c, const Vec3* stored, bool flip) {
  if (!stored) return;
  const Vec3 r = flip ? -*stored : *stored;
  const double rn = dot(r, c.n);
  if (rn <= 0.0) return;
  c.rn = rn;
  c.rt = r - rn * c.n;
  const double bound = c.mu * rn;
  const double rt2 = norm2(c.rt);
  if (rt2 > bound * bound) c.rt *= bound / std::sqrt(rt2);
}

// What a contact with LoadedBody b adds to the diagonal Delassus terms (local_solve.hpp):
// W_nn += (a.n)^2 / M and W_tt += (1 - (a.n)^2) / M, a the body's axis; nothing for b < 0.
struct BodyTerms {
  double wnn = 0, wtt = 0;
};

BodyTerms body_terms(const World& w, int b, const Vec3& n) {
  if (b < 0) return {};
  const LoadedBody& body = w.bodies[static_cast<std::size_t>(b)];
  const double an = dot(body.axis, n);
  return {an * an / body.mass, (1.0 - an * an) / body.mass};
}

void add_pair(const World& w, const ContactDynamicsSettings& s, std::uint32_t pi, std::uint32_t pj,
              const std::vector<ImpulseRecord>& stored, ContactSet& out) {
  const Particles& p = w.particles;
  const Vec3 d = p.pos[pi] - p.pos[pj];
  const double dist = std::sqrt(norm2(d));
  const double gap = dist - p.radius[pi] - p.radius[pj];
  if (gap >= s.alert_distance) return;
  const std::uint32_t oj = pj < p.n_real ? pj : p.ghost_owner[pj - p.n_real];
  // i must be the free grain (the list leaves out glued–glued pairs): swap if needed.
  const bool swap = p.glued[pi] != kFreeGrain;
  const std::uint32_t a = swap ? oj : pi;
  const std::uint32_t b = swap ? pi : oj;
  CdContact c;
  c.n = (swap ? -1.0 : 1.0) / dist * d;
  c.i = a;
  c.j = b;
  c.arm_i = p.radius[a] + 0.5 * gap;  // contact point mid-gap: a_i + a_j = |x_i - x_j|
  c.arm_j = p.radius[b] + 0.5 * gap;
  c.mu = w.contact.mu_pp;
  c.body = body_of_flag(p.glued[b]);
  const double un = dot(p.vel[a] - p.vel[b], c.n);
  c.bias = gap_bias(gap, un, s);
  const BodyTerms body = body_terms(w, c.body, c.n);
  const double im = p.inv_mass[a] + p.inv_mass[b];
  c.inv_wnn = 1.0 / (im + body.wnn);
  c.inv_wtt = 1.0 / (im + c.arm_i * c.arm_i * p.inv_inertia[a] + c.arm_j * c.arm_j * p.inv_inertia[b] + body.wtt);
  CdContactInfo info;
  info.key = pair_key(p.id[a], p.id[b]);
  info.gap = gap;
  info.particle_i = pi;
  info.particle_j = pj;
  info.kind = CdContactKind::Pair;
  info.i_is_low_id = p.id[a] < p.id[b];
  warm_start(c, find_impulse(stored, info.key), !info.i_is_low_id);
  out.hot.push_back(c);
  out.cold.push_back(info);
}

void add_walls(const World& w, const ContactDynamicsSettings& s, std::uint32_t i, const std::vector<int>& wall_body,
               const std::vector<ImpulseRecord>& stored, ContactSet& out) {
  const Particles& p = w.particles;
  for (std::size_t q = 0; q < w.walls.size(); ++q) {
    const PlaneWall& wall = w.walls[q];
    const double gap = wall.gap(p.pos[i]) - p.radius[i];
    if (gap >= s.alert_distance) continue;
    CdContact c;
    c.n = wall.normal;
    c.i = i;
    c.j = static_cast<std::uint32_t>(p.n_real + q);
    c.arm_i = p.radius[i] + gap;  // the contact point is on the plane
    c.arm_j = 0.0;
    c.mu = wall.mu;
    // The plane of a loaded body is the body: its contacts share the body's velocity and
    // 1/M, like the member grains'.
    c.body = wall_body[q];
    Vec3 wall_velocity = wall.velocity;
    if (c.body >= 0) {
      const LoadedBody& lb = w.bodies[static_cast<std::size_t>(c.body)];
      wall_velocity = lb.velocity * lb.axis;
    }
    c.bias = gap_bias(gap, dot(p.vel[i] - wall_velocity, c.n), s);
    const BodyTerms body = body_terms(w, c.body, c.n);
    c.inv_wnn = 1.0 / (p.inv_mass[i] + body.wnn);
    c.inv_wtt = 1.0 / (p.inv_mass[i] + c.arm_i * c.arm_i * p.inv_inertia[i] + body.wtt);
    CdContactInfo info;
    info.key = wall_key(p.id[i], static_cast<std::uint32_t>(q));
    info.gap = gap;
    info.particle_i = i;
    info.particle_j = static_cast<std::uint32_t>(q);
    info.kind = CdContactKind::Wall;
    warm_start(c, find_impulse(stored, info.key), false);
    out.hot.push_back(c);
    out.cold.push_back(info);
  }
}

}  // namespace

void build_contacts(const World& w, const ContactDynamicsSettings& s, const std::vector<ImpulseRecord>& pair_impulses,
                    const std::vector<ImpulseRecord>& wall_impulses, ContactSet& out) {
  out.hot.clear();
  out.cold.clear();
  const Particles& p = w.particles;
  const VerletList& list = w.list;
  std::vector<int> wall_body(w.walls.size(), -1);  // the body each wall belongs to, or -1
  for (std::size_t b = 0; b < w.bodies.size(); ++b) {
    const std::size_t q = body_wall(w, b);
    if (q < w.walls.size()) wall_body[q] = static_cast<int>(b);
  }
  for (std::uint32_t i = 0; i < p.n_real; ++i) {
    for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k)
      add_pair(w, s, i, list.neighbor[k], pair_impulses, out);
    if (p.glued[i] == kFreeGrain) add_walls(w, s, i, wall_body, wall_impulses, out);
  }
}

void load_velocities(const World& w, const std::vector<double>& body_free, SolverVelocities& out) {
  const Particles& p = w.particles;
  const std::size_t n = p.n_real;
  const std::size_t nw = w.walls.size();
  out.g.resize(n + nw);
  for (std::size_t i = 0; i < n; ++i) out.g[i] = {p.vel[i], p.omega[i], p.inv_mass[i], p.inv_inertia[i]};
  for (std::size_t q = 0; q < nw; ++q) out.g[n + q] = {w.walls[q].velocity, {}, 0.0, 0.0};
  out.body_v = body_free;
  out.body_im.resize(w.bodies.size());
  out.body_axis.resize(w.bodies.size());
  for (std::size_t b = 0; b < w.bodies.size(); ++b) {
    out.body_im[b] = 1.0 / w.bodies[b].mass;
    out.body_axis[b] = w.bodies[b].axis;
  }
}

}  // namespace granflow
