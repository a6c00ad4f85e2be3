#pragma once
// Detects a simulation leaving the physical regime: a non-finite position or velocity,
// an overlap beyond a fraction of the smallest grain diameter (the soft-sphere model
// assumes delta << d; paper §2.1 has delta ~ 1e-5 d), or a speed no granular flow of
// this size reaches (a grain shot out by an explosion of overlap energy).
#include <optional>
#include <string>

#include "granflow/solver/soft_sphere/integrator.hpp"
#include "granflow/state/world.hpp"

namespace granflow {

struct SafetyLimits {
  double max_overlap_fraction = 0.1;  // of the smallest grain diameter
  double max_speed = 1.0e3;           // sqrt(g<d>)
};

// The largest overlap the guard allows, <d>: max_overlap_fraction of the smallest diameter.
inline double overlap_limit(const SafetyLimits& limits, double min_radius) {
  return limits.max_overlap_fraction * 2.0 * min_radius;
}

// The problem found in the step just taken, as a message naming step, grain and quantity.
std::optional<std::string> find_blowup(const World& w, const KinematicsCheck& kin, const SafetyLimits& limits);

}  // namespace granflow
