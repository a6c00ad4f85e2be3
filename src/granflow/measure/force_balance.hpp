#pragma once
// The streamwise momentum balance of the mobile grains (SPEC.md §5 momentum check):
// per sample, the x-forces on the mobile grains from
//   base:      the wall named "base" plus the grains glued to a wall (flag 1). The force
//              stage accumulates on a glued grain f_i = m_i g + (contacts on it); contacts
//              among glued grains cancel in the sum (action-reaction), so the mobile grains
//              receive -sum_glued (f_i - m_i g) from them;
//   sidewalls: the walls named "sidewall_*", sum of wall_contact_force over mobile grains;
//   gravity:   sum of m_i g_x over mobile grains = N m g sin(theta) on average (0 in a shear cell);
//   top:       a shear cell's top wall: its member grains (as for the base) and every other
//              flat wall (the top's own plane).
// In a steady state the time averages balance: base + sidewalls + gravity + top = 0 within
// the statistical error of their sum. Beside it, the grains' vertical force on the top
// wall (LoadedBody::contact_force), which balances its weight M g on average.
#include <array>

#include "granflow/measure/block_average.hpp"
#include "granflow/state/world.hpp"

namespace granflow {

struct ForceSample {
  double base_x = 0;       // m g
  double sidewalls_x = 0;  // m g
  double gravity_x = 0;    // m g
  double top_x = 0;        // m g
  double top_contact = 0;  // grains' force on the top wall along its axis, m g
};

ForceSample sample_forces(const World& w);

class ForceBalance {
 public:
  enum Component : std::size_t { base = 0, sidewalls = 1, gravity = 2, top = 3, top_contact = 4 };
  void add(const ForceSample& s) {
    series_.add(std::array<double, 5>{s.base_x, s.sidewalls_x, s.gravity_x, s.top_x, s.top_contact});
  }
  std::uint64_t samples() const { return series_.count(); }
  double mean(std::size_t c) const { return series_.mean(c); }  // a Component
  double error(std::size_t c) const { return series_.error(c); }
  double net() const { return mean(base) + mean(sidewalls) + mean(gravity) + mean(top); }
  double net_error() const { return series_.error(std::array<double, 5>{1.0, 1.0, 1.0, 1.0, 0.0}); }
  void save(ByteSink& out) const { series_.save(out); }
  void load(ByteSource& in) { series_.load(in); }

 private:
  BlockAverage series_{5};
};

}  // namespace granflow
