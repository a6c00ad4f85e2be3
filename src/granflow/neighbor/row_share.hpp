#pragma once
// Which rows of the neighbour list (which real grains) each thread takes in a pass.
//
// Every pass over the rows computes each row alone and lays the threads' parts end to end
// in row order, so any partition gives the same list, springs, near entries and damping.
// What the partition decides is which core last wrote a grain's cache lines. On a host
// whose two cores share no cache a line the other core wrote costs a transfer between the
// caches (a round trip of ~350 ns, docs/performance.md), and the neighbour updates with
// even shares, against the force stage's split by cost, moved the lines of the grains in
// between at every list build and near choice. So the passes take the force stage's split
// (ThreadScratch::row_split: the rows each thread sums, the grains it kicks) when it is one
// for this team over these rows, and even shares otherwise.
#include <cstddef>
#include <cstdint>
#include <span>

namespace granflow {

// The rows [begin, end) of one thread.
struct RowShare {
  std::size_t begin = 0;
  std::size_t end = 0;
};

// Whether `split` (team + 1 bounds, thread t taking [split[t], split[t+1])) covers `rows`:
// from 0 to rows, never decreasing.
inline bool split_covers(std::span<const std::uint32_t> split, std::size_t rows, int team) {
  if (split.size() != static_cast<std::size_t>(team) + 1 || split.front() != 0 || split.back() != rows) return false;
  for (std::size_t t = 1; t < split.size(); ++t)
    if (split[t] < split[t - 1]) return false;
  return true;
}

// Thread me's rows of `rows` in a team of `team`: its part of `split` if that covers them,
// else an even share.
inline RowShare row_share(std::span<const std::uint32_t> split, std::size_t rows, int me, int team) {
  const auto t = static_cast<std::size_t>(me);
  if (split_covers(split, rows, team)) return {split[t], split[t + 1]};
  const auto k = static_cast<std::size_t>(team);
  return {rows * t / k, rows * (t + 1) / k};
}

}  // namespace granflow
