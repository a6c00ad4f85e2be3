#pragma once
// A uniform index in [0, n) from the project's generator, for the tests that mutate input at
// random: uniform() is at most 1 - 2^-53, so u n rounds below n for every n < 2^53.
#include <cstddef>

#include "granflow/core/rng.hpp"

namespace granflow::test {

inline std::size_t random_index(Rng& rng, std::size_t n) {
  return static_cast<std::size_t>(rng.uniform() * static_cast<double>(n));
}

}  // namespace granflow::test
