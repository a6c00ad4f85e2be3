#pragma once
// The measurement of a run (SPEC.md §5): SFD detection, then time-averaged profiles,
// sidewall stresses and the momentum balance, written to <output.dir>/profiles/:
//   profile_z.csv   profile_z.hpp      profile_yz.csv   profile_yz.hpp
//   wall_z.csv      wall_stress.hpp    measure.json     geometry, SFD time, window, forces
// Every sample_interval: before the SFD time the global signals (translational kinetic
// energy and flow rate of thermo.hpp, and in a shear cell the top wall's height) go to the detector (steady_state.hpp); after it,
// every observer samples. The run ends at t_SFD + averaging_duration (finished()), or at
// run.duration, whichever comes first. If unsteady_averaging_start is set and the SFD state
// has not come by then, the averaging starts there instead, and every output says unsteady. The whole state (detector and accumulators) is
// saved in the checkpoint's run record, so a restarted run gives the same profiles.
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>

#include "granflow/measure/binned_series.hpp"
#include "granflow/measure/force_balance.hpp"
#include "granflow/measure/measure_spec.hpp"
#include "granflow/measure/profile_yz.hpp"
#include "granflow/measure/steady_state.hpp"
#include "granflow/measure/trigger.hpp"
#include "granflow/measure/wall_stress.hpp"
#include "granflow/state/world.hpp"

namespace granflow {

// What measure.json records about the run besides the measurement.
struct MeasureContext {
  std::string geometry = "chute";  // "chute" or "shear_cell" (a top wall: its height is an SFD signal)
  std::string method = "soft_sphere";  // the solver: "soft_sphere" or "contact_dynamics"
  double theta_deg = 0, mu_pw = 0, mu_pp = 0;
  double wall_velocity = 0, top_mass = 0;  // shear cell: V~ and M~
  double top_load = 0;                     // shear cell: the top wall's weight M g, m g
  double lx = 0, width = 0;  // <d>
  std::size_t n_grains = 0;  // mobile grains
};

class Measurement {
 public:
  Measurement(const MeasureSpec& spec, const MeasureContext& context, double dt);

  void observe(const World& w, std::ostream& log);
  bool finished(std::uint64_t step) const { return averaging() && step >= end_step_; }
  // The first step after `step` at which observe or finished has something to do.
  std::uint64_t next_event_after(std::uint64_t step) const {
    const std::uint64_t sample = trigger_.next_after(step);
    return averaging() && end_step_ > step && end_step_ < sample ? end_step_ : sample;
  }
  bool sfd_reached() const { return detector_.steady(); }
  double sfd_time() const { return detector_.steady_time(); }
  // Averaging has begun: at the SFD time, or unsteady at unsteady_averaging_start.
  bool averaging() const { return sfd_reached() || unsteady_; }
  bool unsteady() const { return unsteady_; }
  // The step the averaging ends at (the run's last); meaningful once averaging() is true.
  std::uint64_t end_step() const { return end_step_; }
  // Averaging has begun and taken at least one sample: there are profiles to write.
  bool has_profiles() const { return averaging() && samples() > 0; }
  double averaging_start() const { return sfd_reached() ? sfd_time() : unsteady_start_time_; }
  std::uint64_t samples() const { return forces_.samples(); }
  const ForceBalance& forces() const { return forces_; }

  // Writes the files of profiles/ under dir (only measure.json if no averaging took place).
  void write(const std::filesystem::path& dir) const;

  std::string save() const;
  void load(std::string_view bytes, const std::string& where);

 private:
  void average(const World& w);
  void begin_averaging(const World& w);
  bool with_top() const { return context_.geometry == "shear_cell"; }
  std::string comments(const char* what, double bin) const;
  std::string json() const;

  MeasureSpec spec_;
  MeasureContext context_;
  double dt_;
  PeriodicTrigger trigger_;
  SteadyStateDetector detector_;
  std::uint64_t sfd_step_ = 0, end_step_ = 0;  // averaging runs over (sfd_step_, end_step_]
  bool unsteady_ = false;
  double unsteady_start_time_ = 0;
  double last_sample_time_ = 0;
  BinGrid z_grid_, wall_grid_;
  YzGrid yz_grid_;
  BinnedSeries z_;
  BinnedSeries yz_, yz_rows_;
  WallSeries walls_;
  ForceBalance forces_;
};

}  // namespace granflow
