#pragma once
// What a kick of the grains saw, for the blow-up guard (solver/soft_sphere/integrator.hpp).
#include <cstdint>

namespace granflow {

// What the second half-kick saw: the fastest grain, for the blow-up guard.
struct KinematicsCheck {
  double max_speed2 = 0;     // (sqrt(g<d>))^2
  std::uint32_t fastest_grain = 0;  // id: the first (lowest index) of the fastest, or of the non-finite when !finite
  std::uint32_t fastest_index = 0;  // that grain's index in the arrays
  double min_radius = 1e300;  // smallest real grain (the overlap limit is a fraction of it)
  bool finite = true;        // false when a velocity or position is NaN/inf
  bool moved_near = false;   // some grain beyond the near list's displacement limit (when tested)
};

// The check of one pass in index order over the grains of two checks of disjoint sets of
// grains, each made by a pass in index order: the split-phase stage kicks a range's waiting
// grains after the others (solver/soft_sphere/force_stage.cpp), and must still name the
// grain a single pass names (the first non-finite, else the first of the fastest).
inline KinematicsCheck merged_in_index_order(const KinematicsCheck& a, const KinematicsCheck& b) {
  KinematicsCheck m = a;
  m.min_radius = a.min_radius < b.min_radius ? a.min_radius : b.min_radius;
  m.moved_near = a.moved_near || b.moved_near;
  m.finite = a.finite && b.finite;
  if (b.max_speed2 > a.max_speed2) m.max_speed2 = b.max_speed2;
  bool take_b = false;
  if (!a.finite || !b.finite) {
    take_b = a.finite || (!b.finite && b.fastest_index < a.fastest_index);
  } else {
    take_b = b.max_speed2 > a.max_speed2 ||
             (b.max_speed2 == a.max_speed2 && b.max_speed2 > 0 && b.fastest_index < a.fastest_index);
  }
  if (take_b) {
    m.fastest_grain = b.fastest_grain;
    m.fastest_index = b.fastest_index;
  }
  return m;
}

}  // namespace granflow
