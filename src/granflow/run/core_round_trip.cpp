#include "granflow/run/core_round_trip.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>

#include <omp.h>

namespace granflow {

namespace {

using Clock = std::chrono::steady_clock;

constexpr std::int64_t kStop = -1;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Thread 0: sends 2k + 1, waits for 2k + 2. The first kWarmUp round trips are not timed
// (the other thread may still be waking up); the clock is then read every 64, so that it
// costs little against the trips. Returns the trips timed (at least 64) and their time.
constexpr std::int64_t kWarmUp = 4096;

void serve(std::atomic<std::int64_t>& flag, double seconds, std::int64_t& trips, double& elapsed) {
  Clock::time_point t0 = Clock::now();
  std::int64_t first = -1;  // the first timed round trip
  for (std::int64_t k = 0;; ++k) {
    // warmed up after kWarmUp trips, or after a tenth of the time on a crowded machine
    if (first < 0 && (k == kWarmUp || ((k & 63) == 0 && since(t0) > 0.1 * seconds))) {
      first = k;
      t0 = Clock::now();
    }
    flag.store(2 * k + 1, std::memory_order_release);
    while (flag.load(std::memory_order_acquire) != 2 * k + 2) {
    }
    if (first >= 0 && k > first && ((k - first) & 63) == 63 && since(t0) > seconds) {
      trips = k + 1 - first;
      break;
    }
  }
  elapsed = since(t0);
  flag.store(kStop, std::memory_order_release);
}

// Thread 1: answers each 2k + 1 with 2k + 2 until told to stop.
void answer(std::atomic<std::int64_t>& flag) {
  for (std::int64_t k = 0;; ++k) {
    std::int64_t f = 0;
    while ((f = flag.load(std::memory_order_acquire)) != 2 * k + 1 && f != kStop) {
    }
    if (f == kStop) return;
    flag.store(2 * k + 2, std::memory_order_release);
  }
}

}  // namespace

double core_round_trip_ns(double seconds) {
  alignas(64) std::atomic<std::int64_t> flag{0};
  std::int64_t trips = 0;
  double elapsed = 0.0;
#pragma omp parallel num_threads(2)
  {
    if (omp_get_num_threads() == 2) {
      if (omp_get_thread_num() == 0) serve(flag, seconds, trips, elapsed);
      else answer(flag);
    }
  }
  return trips > 0 ? elapsed / static_cast<double>(trips) * 1e9 : NAN;
}

}  // namespace granflow
