#pragma once
// Small helpers on a binned profile shared by the zone detectors.
#include <cstddef>
#include <span>
#include <vector>

namespace granflow {

// Bin width h: the median spacing of consecutive bin centres (robust to a missing bin).
double median_spacing(std::span<const double> z);

// The entries of v at the given indices (compaction of a profile onto its usable bins).
std::vector<double> gather(std::span<const double> v, std::span<const std::size_t> idx);

// Indices i with v_i > min_signal * sigma_i (and v_i > 0): bins where ln v is meaningful,
// its first-order error sigma/v staying below 1/min_signal.
std::vector<std::size_t> significant_positive(std::span<const double> v, std::span<const double> sigma,
                                              double min_signal);

// Index of the largest v among the bins with z in [lo, hi] (the first of equals); z.size()
// when no bin lies there.
std::size_t index_of_max(std::span<const double> z, std::span<const double> v, double lo, double hi);

// The first (last) unbroken run of consecutive indices in the ascending idx: the signal
// that carries on from a wall. Past a bin without signal, the bins that pass
// significant_positive are the noise's upward fluctuations.
std::vector<std::size_t> first_unbroken_run(std::vector<std::size_t> idx);
std::vector<std::size_t> last_unbroken_run(std::vector<std::size_t> idx);

}  // namespace granflow
