#include "granflow/run/progress.hpp"

#include <cstdio>
#include <string>
#include <utility>

#include <fmt/format.h>
#include <unistd.h>

namespace granflow {

std::string format_duration(double seconds) {
  const auto s = static_cast<long long>(seconds + 0.5);
  if (s >= 3600) return fmt::format("{}h{:02}m", s / 3600, (s % 3600) / 60);
  if (s >= 60) return fmt::format("{}m{:02}s", s / 60, s % 60);
  return fmt::format("{}s", s);
}

Progress::Progress(ProgressMode mode, std::uint64_t first_step, std::uint64_t last_step, std::ostream& lines_out,
                   double line_interval, Clock::time_point start)
    : mode_(mode), first_(first_step), last_(last_step), out_(lines_out), line_interval_(line_interval), start_(start) {
  if (mode_ == ProgressMode::automatic) mode_ = ::isatty(fileno(stderr)) ? ProgressMode::bar : ProgressMode::lines;
}

void Progress::set_end(std::uint64_t last_step) { last_ = last_step; }

void Progress::set_stage(std::string stage) { stage_ = std::move(stage); }

// In [0, 1]; 1 for a run with nothing left (a restart at its end: first = last).
double Progress::fraction(std::uint64_t step) const {
  if (last_ <= first_ || step >= last_) return 1.0;
  return step <= first_ ? 0.0 : static_cast<double>(step - first_) / static_cast<double>(last_ - first_);
}

void Progress::update(std::uint64_t step, double time, Clock::time_point now) {
  if (mode_ == ProgressMode::none || last_ <= first_) return;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (mode_ == ProgressMode::bar) {
    if (now - last_draw_ < std::chrono::milliseconds(250)) return;
    last_draw_ = now;
    draw_bar(step, time, elapsed);
    return;
  }
  const bool tenth = fraction(step) * 10.0 >= next_tenth_;
  const bool due = line_interval_ > 0.0 && std::chrono::duration<double>(now - last_line_).count() >= line_interval_;
  if (!tenth && !due) return;
  next_tenth_ = static_cast<int>(fraction(step) * 10.0) + 1;
  last_line_ = now;
  print_line(step, time, elapsed);
}

void Progress::finish(std::uint64_t step, double time) {
  if (mode_ == ProgressMode::none || last_ <= first_) return;
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  if (mode_ == ProgressMode::bar) {
    draw_bar(step, time, elapsed);
    std::fputc('\n', stderr);
  }
}

void Progress::draw_bar(std::uint64_t step, double time, double elapsed) {
  const double f = fraction(step);
  const int width = 30;
  const int filled = static_cast<int>(f * width);
  const double eta = f > 0.0 ? elapsed * (1.0 - f) / f : 0.0;
  const std::string bar = std::string(static_cast<std::size_t>(filled), '#') +
                          std::string(static_cast<std::size_t>(width - filled), '.');
  std::fprintf(stderr, "\r[%s] %5.1f%%  step %llu/%llu  t = %.4g  ETA %s  %s   ", bar.c_str(), 100.0 * f,
               static_cast<unsigned long long>(step), static_cast<unsigned long long>(last_), time,
               format_duration(eta).c_str(), stage_.c_str());
  std::fflush(stderr);
}

void Progress::print_line(std::uint64_t step, double time, double elapsed) {
  const double f = fraction(step);
  const double eta = f > 0.0 ? elapsed * (1.0 - f) / f : 0.0;
  out_ << fmt::format("  {:3.0f}%  step {}/{}  t = {:.4g}  elapsed {}  ETA {}{}{}\n", 100.0 * f, step, last_, time,
                      format_duration(elapsed), format_duration(eta), stage_.empty() ? "" : "  ", stage_)
       << std::flush;
}

}  // namespace granflow
