#pragma once
// Whether the flow stayed steady over the averaging window: the SFD test's size criteria
// (measure/steady_state.hpp, criteria 3 and 4) applied to the whole window [start, end]
// of each SFD signal in thermo.csv, after the fact. The SFD test passes at the first
// window that does (a sequential test: with noisy signals, at the first chance), and a
// flow that changes more slowly than its window, or switches between states, can pass it
// and then drift; the profiles are then an average over states. This says so per run.
//   change: |b| (end - start) of the least-squares line over the window, and
//   spread: the largest deviation of a quarter's mean from the window's mean,
// both relative to max(|mean|, s) as in the SFD test. Stationary when, for every signal,
// the change is at most tolerance (end - start) / sfd_window (the drift rate the SFD test
// allows) and the spread at most tolerance (no quarter of the average further from its
// mean than the test allows over one window). For a linear drift the spread is 3/8 of the
// change, so over an average longer than 8/3 SFD windows the spread decides; the change
// decides for shorter ones. The slope's significance (b / SE_b, autocorrelation-corrected)
// is reported too; over a long window a drift far inside the tolerance is significant, so
// it takes no part in the verdict.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace granflow {

struct SignalDrift {
  std::string name;
  double change = 0;        // relative change of the fitted line over the window
  double spread = 0;        // largest relative quarter-mean deviation
  double slope_sigmas = 0;  // b / SE_b
  std::size_t samples = 0;
  bool stationary = false;
};

struct AveragingStationarity {
  double tolerance = 0;
  double sfd_window = 0;
  std::vector<SignalDrift> signals;
  bool stationary = false;
};

// The SFD signals of a thermo.csv (sfd_signal_names; the top's height when the file has
// it) over [start, end]. Nothing when the file has fewer than
// SteadyStateDetector::min_samples rows in the window; InputError (naming the file and
// line) when it cannot be read or lacks a signal's column.
std::optional<AveragingStationarity> averaging_stationarity(const std::filesystem::path& thermo_csv, double start,
                                                            double end, double sfd_window, double tolerance);

}  // namespace granflow
