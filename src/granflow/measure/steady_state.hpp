#pragma once
// Detection of the steady and fully developed (SFD) state from global signals (kinetic
// energy, flow rate, later the top-wall height: any list of named signals).
//
// Test, applied at every sample once the history spans `window`, to the samples of the
// trailing window [t - window, t], for each signal y:
//   1. least-squares line y = a + b t over the window; residual variance s^2 = sum e^2 / (n - 2);
//      standard error of the slope SE_b = sqrt(g s^2 / sum (t - <t>)^2), where
//      g = (blocked error of the residuals' mean / (s / sqrt n))^2 >= 1 is the statistical
//      inefficiency (block_average.hpp), which corrects SE_b for autocorrelation;
//   2. no significant drift: |b| <= sigmas * SE_b;
//   3. small drift: (|b| + change_sigmas SE_b) * span <= tolerance * max(|<y>|, s), the
//      change over the window relative to the signal's level (or to its noise for a signal
//      near zero); with change_sigmas = 0 the estimated change itself, with k > 0 its upper
//      confidence bound, so that the drift is shown small rather than not shown large;
//   4. no hump: the means of the four quarters of the window each lie within
//      tolerance * max(|<y>|, s) of the window mean (a rise and fall inside the window,
//      which a straight line misses, is not a steady state).
// Steady when 2, 3 and 4 hold for every signal; the SFD time is the end of the first
// window that passes (the flow has then been steady over the whole window), and averaging
// starts there. A linear drift that is significant, or larger than the tolerance, never passes
// on its expected values; but the test is applied at every sample, so with noisy signals it
// passes at the first window whose estimates happen to (a sequential test): a drift of 3x
// the tolerance under 8 % correlated noise passes within a few windows at change_sigmas = 0,
// never at 2 (test_steady_state). analysis/averaging_stationarity judges the averaging
// window after the fact.
#include <deque>
#include <span>
#include <string>
#include <vector>

#include "granflow/measure/state_bytes.hpp"

namespace granflow {

struct SteadyStateSpec {
  double window = 10.0;     // sqrt(<d>/g)
  double tolerance = 0.05;  // relative change allowed over the window
  double sigmas = 3.0;      // significance of the slope, standard errors
  double change_sigmas = 0; // criterion 3 on |b| + change_sigmas SE_b, standard errors
};

struct DriftTest {
  double slope = 0;      // b, signal units per time
  double slope_err = 0;  // SE_b, autocorrelation-corrected
  double change = 0;     // |b| * span
  double scale = 0;      // max(|<y>|, s)
  double spread = 0;     // largest |quarter mean - window mean|
  bool steady = false;
};

DriftTest drift_test(std::span<const double> t, std::span<const double> y, const SteadyStateSpec& spec);

// The signals a run's SFD test watches, by their thermo.csv names: the kinetic energy and
// the flow rate, and the top wall's height when there is one (shear cell).
std::vector<std::string> sfd_signal_names(bool with_top);

class SteadyStateDetector {
 public:
  static constexpr std::size_t min_samples = 16;

  SteadyStateDetector(std::vector<std::string> names, SteadyStateSpec spec);

  // Adds one sample of every signal; true at the sample where the steady state is declared.
  bool add(double time, std::span<const double> values);
  bool steady() const { return steady_; }
  double steady_time() const { return steady_time_; }
  // One line per signal of the last test, for the log.
  std::string describe() const;

  void save(ByteSink& out) const;
  void load(ByteSource& in);

 private:
  std::vector<std::string> names_;
  SteadyStateSpec spec_;
  double first_time_ = 0;
  bool started_ = false;
  std::deque<double> time_;
  std::vector<std::deque<double>> values_;  // per signal
  std::vector<DriftTest> last_;
  bool steady_ = false;
  double steady_time_ = 0;
};

}  // namespace granflow
