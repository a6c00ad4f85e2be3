// `granflow bench`: grain-steps per second of the soft-sphere step on a dense flowing
// chute at the paper's stiffness (docs/performance.md records the results).
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>
#include <omp.h>

#include "commands.hpp"
#include "granflow/io/checkpoint.hpp"
#include "granflow/run/contact_steadiness.hpp"
#include "granflow/run/dense_chute_state.hpp"
#include "granflow/run/core_round_trip.hpp"
#include "granflow/run/run_record.hpp"
#include "granflow/core/error.hpp"
#include "granflow/core/simd_level.hpp"
#include "granflow/scene/tile_along_x.hpp"
#include "granflow/state/memory_footprint.hpp"
#include "granflow/solver/soft_sphere/neighbor_update.hpp"
#include "granflow/solver/soft_sphere/step.hpp"

namespace granflow::cli {

namespace {
struct BenchArgs {
  DenseChuteRecipe recipe;
  std::uint64_t steps = 2000;
  std::string state_file = "results/bench/dense_chute_steady.gfc";
  int threads = 0;
  double skin = 0;  // 0: the state's own
  double skin_max = 0;  // > 0: the skin of fast flows' lists grows up to this (state/world.hpp)
  int rebuild_steps = 10;
  double near_skin = -1;  // < 0: World's default (neighbor/near_list.hpp)
  int tile = 1;     // copies of the state along x (scene/tile_along_x.hpp)
  std::string save_file;  // the measured state (tiled) as a checkpoint, for export
  std::string save_end_file;  // the state after the measured steps (to compare two builds bit for bit)
  std::string simd = "auto";  // level of the overlap check and the row finder (core/simd_level.hpp)
};

// The --simd choice: "auto" is the CPU's best; a level the CPU lacks is refused.
SimdLevel simd_level_of(const std::string& name) {
  if (name == "auto") return detect_simd_level();
  if (name == "scalar") return SimdLevel::scalar;
  if (name == "avx2") {
    if (!cpu_runs(SimdLevel::avx2)) throw InputError("bench --simd", "this CPU has no AVX2");
    return SimdLevel::avx2;
  }
  if (name == "avx512") {
    if (!cpu_runs(SimdLevel::avx512)) throw InputError("bench --simd", "this CPU has no AVX-512 (F, VL and BMI2)");
    return SimdLevel::avx512;
  }
  throw InputError("bench --simd", fmt::format("must be auto, scalar, avx2 or avx512, got \"{}\"", name));
}


// Each thread's busy time in the split-phase force stage (its time in the stage less its
// spin for the other ranges' rows): the slower thread sets the step, so a thread busy much
// longer than the other is a host whose vCPUs differ, or a split that does not balance
// (docs/performance.md, "A host whose two vCPUs run at different speeds").
std::string thread_balance(const std::vector<ThreadTiming>& timing) {
  std::string busy, waiting;
  double most = 0, total = 0;
  for (const ThreadTiming& t : timing) {
    const double b = t.in_stage - t.waiting;
    busy += fmt::format("{}{:.3f}", busy.empty() ? "" : " / ", b);
    waiting += fmt::format("{}{:.3f}", waiting.empty() ? "" : " / ", t.waiting);
    most = std::max(most, b);
    total += b;
  }
  if (!(total > 0)) return "";
  return fmt::format("threads: busy {} s in the force stage (threads 0, 1, ...; spin-waits {} s): the busiest "
                     "at {:.2f}x the mean\n",
                     busy, waiting, most * static_cast<double>(timing.size()) / total);
}

// Where the timed steps' wall-clock time went (state/stage_times.hpp): the force stage, the
// neighbour updates, and the rest (the steps' own bookkeeping and each run of steps' last,
// unfused stages).
std::string stage_times(const StageTimes& t, double total, std::uint64_t rebuilds) {
  const double rest = total - t.force_stage - t.list_rebuilds - t.near_choices - t.neighbor_tests;
  return fmt::format("stages: force stage {:.3f} s, list rebuilds {:.3f} s ({}), near choices between them {:.3f} s "
                     "({}), neighbour tests {:.3f} s, the rest {:.3f} s\n",
                     t.force_stage, t.list_rebuilds, rebuilds, t.near_choices, t.near_choice_count, t.neighbor_tests,
                     rest);
}

// The contacts after the first half of the timed steps and at the end, and a warning when
// they are not steady (run/contact_steadiness.hpp).
std::string contact_drift(std::size_t mid, std::size_t end) {
  std::string line = fmt::format("contacts: {} after half the steps, {} at the end ({:.1f} % apart)\n", mid, end,
                                 100.0 * contact_change(mid, end));
  if (!contacts_steady(mid, end))
    line += fmt::format("warning: the contacts changed by more than {:.0f} % over the timed steps: the state is not "
                        "steady, so this rate is not that of a steady flow (a state prepared before 2026-12-25 pops "
                        "after its last stiffening; run/dense_chute_state.hpp)\n",
                        100.0 * kSteadyContactChange);
  return line;
}

// A bench state is a checkpoint with an empty run record in the current format (the
// literal written before was a run record of granflow before the append-only logs).
void save_state(const std::string& file, const World& w) { write_checkpoint(file, w, RunRecord{}.serialize()); }

World load_or_make_state(const BenchArgs& a) {
  if (std::filesystem::exists(a.state_file)) {
    std::cout << "using the prepared state " << a.state_file << " (delete it to rebuild; --grains, --lx, --kn "
                 "and --relax-time apply only to a new state)\n";
    return read_checkpoint(a.state_file).world;
  }
  World w = make_dense_chute_state(a.recipe, std::cout);
  save_state(a.state_file, w);
  return w;
}
}  // namespace

Command add_bench_command(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* sub = app.add_subcommand("bench", "Measure grain-steps/s on a dense flowing chute");
  sub->add_option("--grains", args->recipe.n_grains, "Flowing grains")->capture_default_str();
  sub->add_option("--lx", args->recipe.lx, "Period of the chute that is prepared, <d>")
      ->check(finite_number())
      ->capture_default_str();
  sub->add_option("--tile", args->tile, "Copies of the prepared state side by side along x (same flow, K times the grains)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--save", args->save_file,
                  "Also write the measured state (after --tile) to this checkpoint, e.g. for export --lammps");
  sub->add_option("--save-end", args->save_end_file,
                  "Write the state after the measured steps as a checkpoint (two builds, or thread counts, "
                  "compared byte for byte)");
  sub->add_option("--kn", args->recipe.kn, "Normal stiffness of the measured state")
      ->check(finite_number())
      ->capture_default_str();
  sub->add_option("--relax-time", args->recipe.relax_time,
                  "Time a new state runs at its final stiffness before it is saved, sqrt(<d>/g), at most 1e4 "
                  "(0: saved 1 000 steps after the last stiffening, still popping: run/dense_chute_state.hpp)")
      ->check(finite_number())
      ->check(CLI::Range(0.0, 1.0e4))
      ->capture_default_str();
  sub->add_option("--steps", args->steps, "Steps timed")->capture_default_str();
  sub->add_option("--state", args->state_file, "Prepared state (made once, then reused)")->capture_default_str();
  sub->add_option("--threads", args->threads, "OpenMP threads (default: OMP_NUM_THREADS, else all cores)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--skin", args->skin, "Verlet skin, <d> (default: the state's; the list is rebuilt with it)")
      ->check(finite_number());
  sub->add_option("--skin-max", args->skin_max,
                  "Let each new list's skin grow up to this, <d>, so that it lasts about --rebuild-steps steps "
                  "(neighbor.skin_max)")
      ->check(finite_number());
  sub->add_option("--rebuild-steps", args->rebuild_steps, "Steps a list should last with --skin-max")
      ->capture_default_str();
  sub->add_option("--near-skin", args->near_skin,
                  "Near skin of the pair loop, <d> (neighbor/near_list.hpp; same results; 0: check the whole list; "
                  "default: the built-in one)")
      ->check(finite_number());
  sub->add_option("--simd", args->simd, "Level of the overlap check and of the list build's row finder: auto, scalar, avx2 or avx512 (same results; the contact law always takes the CPU's best clone)")
      ->capture_default_str();
  return [args]() {
    if (args->threads > 0) omp_set_num_threads(args->threads);
    if (args->skin < 0.0) throw InputError("bench --skin", fmt::format("must be >= 0 (0: the state's own), got {}", args->skin));
    const SimdLevel simd = simd_level_of(args->simd);
    World w = load_or_make_state(*args);
    if (args->tile != 1) w = tile_along_x(w, args->tile);
    w.simd = simd;
    if (!args->save_file.empty()) save_state(args->save_file, w);
    if (args->near_skin >= 0.0) w.near_skin = args->near_skin;
    if (args->skin > 0.0) {
      w.skin = args->skin;
      rebuild_neighbors(w);
    }
    if (args->skin_max > 0.0) {
      if (!(args->skin_max >= w.skin && args->skin_max < 1.0 && args->rebuild_steps >= 1 &&
            period_clears_reach(w.particles, w.domain.lx, args->skin_max)))
        throw InputError("bench --skin-max",
                         fmt::format("must be in [the skin ({}), 1), with --rebuild-steps >= 1 and the period ({}) "
                                     "above twice the neighbour reach at skin_max",
                                     w.skin, w.domain.lx));
      w.skin_base = w.skin;
      w.skin_max = args->skin_max;
      w.rebuild_steps = args->rebuild_steps;
    }
    const std::size_t n = w.particles.n_real;
    const auto t0 = std::chrono::steady_clock::now();
    const std::uint64_t rebuilds0 = w.rebuilds;
    const std::uint64_t choices0 = w.near.choices;
    const double skin = w.skin;
    w.scratch.timing.assign(w.scratch.timing.size(), ThreadTiming{});
    w.times = {};
    steps(w, args->steps / 2, SafetyLimits{});  // two calls give the bits of one (step.hpp)
    const std::size_t mid_contacts = w.stats.contacts;
    steps(w, args->steps - args->steps / 2, SafetyLimits{});
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double rate = static_cast<double>(n * args->steps) / secs;
    if (!args->save_end_file.empty()) save_state(args->save_end_file, w);
    std::cout << fmt::format(
        "bench: {} grains (glued included), {} threads, simd {}, {} steps, {} contacts, skin {}, {:.2f} list entries "
        "per grain, {} list rebuilds, near skin {}: {:.2f} near entries per grain, {} near choices, {:.3f} s: {:.4g} "
        "grain-steps/s\n",
        n, omp_get_max_threads(), simd_name(simd), args->steps, w.stats.contacts, skin,
        static_cast<double>(w.list.num_entries()) / static_cast<double>(n), w.rebuilds - rebuilds0, w.near_skin,
        static_cast<double>(w.near.num_entries()) / static_cast<double>(n), w.near.choices - choices0, secs, rate);
    if (args->steps >= 2) std::cout << contact_drift(mid_contacts, w.stats.contacts);
    std::cout << stage_times(w.times, secs, w.rebuilds - rebuilds0);
    if (w.scratch.timing.size() >= 2) std::cout << thread_balance(w.scratch.timing);
    if (omp_get_max_threads() >= 2)
      std::cout << fmt::format(
          "threads: core-to-core round trip {:.0f} ns (one cache line between two threads, after the timed steps; "
          "docs/performance.md: ~95 ns when the two cores share an L3 on the Zen 5 of 2026-12-23, ~300 ns when not)\n",
          core_round_trip_ns());
    const MemoryFootprint m = memory_footprint(w);
    const auto per_grain = [n](std::size_t b) { return static_cast<double>(b) / static_cast<double>(n); };
    std::cout << fmt::format(
        "memory: {:.0f} bytes per grain (grains {:.0f}, neighbour list {:.0f}, cell grid {:.0f}, walls {:.0f}, "
        "thread scratch {:.0f})\n",
        per_grain(m.total()), per_grain(m.grains), per_grain(m.neighbor_list), per_grain(m.cell_grid),
        per_grain(m.walls), per_grain(m.scratch));
    return 0;
  };
}

}  // namespace granflow::cli
