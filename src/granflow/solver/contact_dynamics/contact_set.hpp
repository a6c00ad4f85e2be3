#pragma once
// The candidate contacts of one contact-dynamics step and the velocities the sweep works on.
//
// Layout: one compact record per contact (CdContact, 120 bytes) rather than one array per
// field. The local solve reads and writes every field of its contact together, so a record
// is two cache lines where fourteen separate arrays would be fourteen streams; contacts are
// stored group by group (colouring.hpp, slab_order.hpp), so a group is swept in memory order. What only
// the bookkeeping reads (keys, gaps, particle indices) is kept apart in CdContactInfo.
#include <cstdint>
#include <vector>

#include "granflow/core/vec3.hpp"
#include "granflow/solver/contact_dynamics/cd_settings.hpp"
#include "granflow/state/world.hpp"

namespace granflow {

struct ImpulseRecord;

// Grain i (always a free grain) touches j: a grain (free, glued or a LoadedBody member)
// or a wall. n points from j to i; the impulse r = rn n + rt acts on i, -r on j.
struct CdContact {
  Vec3 n;                 // unit normal, from j to i
  Vec3 rt;                // tangential impulse (in the plane normal to n), m sqrt(g<d>)
  double rn = 0;          // normal impulse, m sqrt(g<d>)
  double arm_i = 0;       // lever arm of the contact point from i's centre, <d>
  double arm_j = 0;       // from j's centre (0 for a wall), <d>
  double inv_wnn = 0;     // 1 / W_nn, m
  double inv_wtt = 0;     // 1 / W_tt, m
  double mu = 0;          // Coulomb coefficient
  double bias = 0;        // max(g_pred, 0) / (θ dt), sqrt(g<d>) (local_solve.hpp)
  std::uint32_t i = 0;    // index into SolverVelocities (a real grain)
  std::uint32_t j = 0;    // index into SolverVelocities (a real grain, or n_real + wall)
  std::int32_t body = -1; // LoadedBody index when j is a member grain or its plane, else -1
  std::uint32_t unused = 0;
};

enum class CdContactKind : std::uint8_t { Pair, Wall };

struct CdContactInfo {
  std::uint64_t key = 0;        // pair_key(id_i, id_j) or wall_key(id_i, wall)
  double gap = 0;               // g^n at the start of the step, <d>
  // the list pair as found (row grain, neighbour: may be a ghost; either may be i), or
  // (grain, wall index) for a wall contact: what the gap is measured between
  std::uint32_t particle_i = 0;
  std::uint32_t particle_j = 0;
  CdContactKind kind = CdContactKind::Pair;
  bool i_is_low_id = true;      // id_i < id_j: the stored pair impulse is the one on i
};

struct ContactSet {
  std::vector<CdContact> hot;
  std::vector<CdContactInfo> cold;
  // group g holds contacts [group_start[g], group_start[g+1]); the last group is the
  // serial one (contacts of a LoadedBody and colour overflow), swept by one thread
  std::vector<std::uint32_t> group_start;
  // The other groups are cut into blocks, the work items of the threads: block b holds
  // contacts [block_start[b], block_start[b+1]), group g blocks [group_block[g],
  // group_block[g+1]). Two blocks of one group share no mobile grain.
  std::vector<std::uint32_t> block_start;
  std::vector<std::uint32_t> group_block;
  // scratch of the colouring, kept so that a step allocates only when the set grows
  std::vector<CdContact> hot_tmp;
  std::vector<CdContactInfo> cold_tmp;
  std::vector<std::uint32_t> order, colour;
  std::vector<double> height;  // of the slab order (slab_order.hpp)
  std::vector<std::uint64_t> used;

  std::size_t size() const { return hot.size(); }
  std::size_t groups() const { return group_start.empty() ? 0 : group_start.size() - 1; }
};

// What a local solve reads and writes of one body: one 64-byte record, a single cache line
// (separate v, ω, 1/m, 1/I arrays would be four lines per grain and contact side).
struct alignas(64) SolverGrain {
  Vec3 v;          // sqrt(g<d>)
  Vec3 w;          // sqrt(g/<d>)
  double im = 0;   // 1/m (0: glued, body member or wall)
  double ii = 0;   // 1/I
};

// What the sweep updates: the real grains, then one entry per wall (its imposed velocity,
// zero inverse mass), and the LoadedBodies' axis velocities.
struct SolverVelocities {
  std::vector<SolverGrain> g;
  std::vector<double> body_v;   // along the axis
  std::vector<double> body_im;  // 1/M
  std::vector<Vec3> body_axis;  // unit
};

// Fills `out` (in list order, not yet coloured) from the current positions x^n and
// velocities v^n: every grain pair of the Verlet list and every free grain–wall pair whose
// gap is below the alert distance, with its Delassus diagonal, bias and warm-start impulse.
void build_contacts(const World& w, const ContactDynamicsSettings& s, const std::vector<ImpulseRecord>& pair_impulses,
                    const std::vector<ImpulseRecord>& wall_impulses, ContactSet& out);

// Loads the velocities the sweep starts from: the particles' (already free) velocities,
// the walls' imposed ones, and `body_free` for the bodies.
void load_velocities(const World& w, const std::vector<double>& body_free, SolverVelocities& out);

}  // namespace granflow
