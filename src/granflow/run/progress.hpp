#pragma once
// Progress of a run: a bar with ETA redrawn in place on a terminal, plain periodic lines
// otherwise (CI logs, files), nothing with ProgressMode::none.
//
// Lines come at each tenth of the run and, in between, at least every `line_interval`
// seconds of wall clock: a paper chute runs for hours towards an upper bound of its
// duration that it never reaches (it stops once its averaging is done), so tenths alone
// would leave its log silent. Once the run knows an earlier end (the averaging's), the
// fraction and the ETA are counted to it, and the stage of the measurement is shown.
#include <chrono>
#include <cstdint>
#include <ostream>
#include <string>

#include "granflow/run/run_spec.hpp"

namespace granflow {

class Progress {
 public:
  using Clock = std::chrono::steady_clock;

  // line_interval: seconds of wall clock between two lines at most (lines mode; 0: tenths only).
  Progress(ProgressMode mode, std::uint64_t first_step, std::uint64_t last_step, std::ostream& lines_out,
           double line_interval = 0.0, Clock::time_point start = Clock::now());
  // The run now stops at `last_step` (an averaging's end before the planned duration's), and
  // what it is doing, shown after each line ("" for nothing).
  void set_end(std::uint64_t last_step);
  void set_stage(std::string stage);
  void update(std::uint64_t step, double time) { update(step, time, Clock::now()); }
  void update(std::uint64_t step, double time, Clock::time_point now);
  void finish(std::uint64_t step, double time);

 private:
  void draw_bar(std::uint64_t step, double time, double elapsed);
  void print_line(std::uint64_t step, double time, double elapsed);
  double fraction(std::uint64_t step) const;

  ProgressMode mode_;
  std::uint64_t first_, last_;
  std::ostream& out_;
  double line_interval_;
  std::string stage_;
  Clock::time_point start_;
  Clock::time_point last_draw_ = start_;
  Clock::time_point last_line_ = start_;
  int next_tenth_ = 1;
};

// ETA formatted as "1h02m", "3m05s" or "12s".
std::string format_duration(double seconds);

}  // namespace granflow
