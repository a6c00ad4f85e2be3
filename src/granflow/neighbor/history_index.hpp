#pragma once
// The contact-history records of a rebuild (verlet_list.hpp), looked up by pair key: an
// open-addressed table (linear probing, at most half full), so that restoring the springs
// costs one lookup per list entry instead of a binary search over every record. A fast
// flow rebuilds every few steps, and the binary search was 18 % of its step.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "granflow/neighbor/verlet_list.hpp"

namespace granflow {

class HistoryIndex {
 public:
  static constexpr std::size_t kNotFound = ~std::size_t{0};

  // Indexes the records in their order. A key seen before keeps its first record; no list
  // holds a pair twice, since a domain must be longer than two neighbour reaches
  // (run/validate_spec.cpp), or a grain would meet another directly and through a ghost.
  explicit HistoryIndex(const std::vector<HistoryRecord>& records);

  // The index of key's record, or kNotFound.
  std::size_t find(std::uint64_t key) const {
    for (std::size_t s = slot(key); keys_[s] != kEmpty; s = (s + 1) & mask_)
      if (keys_[s] == key) return record_[s];
    return kNotFound;
  }

 private:
  // No pair has this key: its two ids would be equal, a grain paired with itself.
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  // Fibonacci hashing: the top bits of key × 2^64/φ.
  std::size_t slot(std::uint64_t key) const {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ULL) >> shift_);
  }

  int shift_ = 60;
  std::size_t mask_ = 15;
  std::vector<std::uint64_t> keys_;
  std::vector<std::size_t> record_;
};

}  // namespace granflow
