// Micro-benchmarks of the contact dynamics step (solver/contact_dynamics/) on a dense
// sheared packing: ~1 900 grains U[0.9, 1.1] in a cell periodic in x (L_x = 10), between
// flat frictional sidewalls (W = 10), a glued bottom layer moving at v_x = 1 and a
// LoadedBody top layer (M = 0.1 N m, or GRANFLOW_CD_BENCH_TOP) pressing with its weight; μ = 0.5, θ = 0.5, dt = 1e-3,
// tolerance 1.666e-4 (Quad). Reported: contact updates per second (local solves), sweeps
// and contacts per step, ns per contact update, and the effect of warm start, random order
// and relaxation (docs/contact_dynamics.md, "Performance").
//   build/release/bench/bench_contact_dynamics [--benchmark_filter=Cd]
// GRANFLOW_CD_BENCH_STATE=file.gfc caches the prepared packing (a checkpoint with the
// solver's records): the first run writes it, later runs start from it.
// GRANFLOW_CD_BENCH_STEADY=T prepares T more time units of shear (prepare_case);
// GRANFLOW_CD_BENCH_NX=n builds a cell n long (10 by default), GRANFLOW_CD_BENCH_TOP=M~ a
// top of M~ times the free grains' mass (0.1 by default); name each case its own state file.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "granflow/core/rng.hpp"
#include "granflow/io/cd_records_io.hpp"
#include "granflow/io/checkpoint.hpp"
#include "granflow/solver/contact_dynamics/cd_step.hpp"

namespace granflow {
namespace {

constexpr int kNy = 10, kLayers = 19;

// Cells along x (the period L_x): 10, or GRANFLOW_CD_BENCH_NX.
int cells_along_x() {
  const char* nx = std::getenv("GRANFLOW_CD_BENCH_NX");
  return nx != nullptr ? std::max(4, std::atoi(nx)) : 10;
}

World sheared_packing() {
  const int kNx = cells_along_x();
  World w;
  w.contact = ContactModel::make(1.0e4, 0.5, 2.0 / 7.0, 0.5);  // only mu_pp is used by CD
  w.domain.lx = kNx;
  w.skin = 0.2;
  w.walls = {PlaneWall{"sidewall_low", {0, 1, 0}, -0.5 * kNy, 0.5, {}},
             PlaneWall{"sidewall_high", {0, -1, 0}, -0.5 * kNy, 0.5, {}}};
  Rng rng(17);
  std::uint32_t id = 0;
  const auto y_of = [](int b) { return -0.5 * kNy + 0.5 + b; };
  for (int a = 0; a < kNx; ++a)
    for (int b = 0; b < kNy; ++b) {  // bumpy bottom: glued, driven at v_x = 1
      w.particles.add(id++, {a + 0.5, y_of(b), 0.5}, 0.5 * rng.uniform(0.9, 1.1), reduced_density(), true);
      w.particles.vel.back() = {1.0, 0.0, 0.0};
    }
  for (int k = 0; k < kLayers; ++k)
    for (int a = 0; a < kNx; ++a)
      for (int b = 0; b < kNy; ++b) {
        const double r = 0.5 * rng.uniform(0.9, 1.1);
        w.particles.add(id++, {a + 0.5, y_of(b), 1.6 + 1.12 * k}, r, reduced_density(), false);
        w.particles.vel.back() = {0.3 * rng.normal(), 0.3 * rng.normal(), 0.3 * rng.normal()};
      }
  const std::size_t n_free = static_cast<std::size_t>(kNx * kNy * kLayers);
  // the top's mass over the free grains' (M~): 0.1, or GRANFLOW_CD_BENCH_TOP
  const char* top_env = std::getenv("GRANFLOW_CD_BENCH_TOP");
  const double top_ratio = top_env != nullptr ? std::atof(top_env) : 0.1;
  LoadedBody top;
  top.mass = top_ratio * static_cast<double>(n_free);
  top.applied_force = -top.mass;
  w.bodies.push_back(top);
  for (int a = 0; a < kNx; ++a)
    for (int b = 0; b < kNy; ++b) {
      w.particles.add(id++, {a + 0.5, y_of(b), 1.6 + 1.12 * kLayers + 0.2}, 0.5, reduced_density(), true);
      w.particles.glued.back() = body_flag(0);
    }
  return w;
}

struct Case {
  World world;
  ContactDynamicsState state;
};

ContactDynamicsSettings base_settings() {
  ContactDynamicsSettings s;
  s.threads = 1;
  s.max_iterations = 1000;
  return s;
}

// The fast setting: slabs at ω = 1.8.
ContactDynamicsSettings fast_settings() {
  ContactDynamicsSettings s = base_settings();
  s.order = CdOrder::Slabs;
  s.relaxation = 1.8;
  return s;
}

// Compaction under the top's weight and shear for 3 time units (with the fast setting,
// slabs at ω = 1.8, in a cell wider than 10); then, with GRANFLOW_CD_BENCH_STEADY=T, T more
// time units of shear with the fast setting towards the steady state.
Case prepare_case() {
  Case out{sheared_packing(), {}};
  cd_prepare(out.world, out.state);
  const ContactDynamicsSettings fast = fast_settings();
  const ContactDynamicsSettings s = cells_along_x() != 10 ? fast : base_settings();
  for (int k = 0; k < 3000; ++k) cd_step(out.world, out.state, s);
  const char* steady = std::getenv("GRANFLOW_CD_BENCH_STEADY");
  const double more = steady != nullptr ? std::atof(steady) : 0.0;
  for (int k = 0; k < static_cast<int>(more / fast.dt); ++k) {
    cd_step(out.world, out.state, fast);
    if (k % 1000 == 999) std::fprintf(stderr, "t = %.0f: top at %.4f\n", out.world.time, out.world.bodies[0].displacement);
  }
  return out;
}

// Built once per process, or read from the cache file when one is named and exists.
const Case& sheared_case() {
  static const Case c = [] {
    const char* cache = std::getenv("GRANFLOW_CD_BENCH_STATE");
    if (cache != nullptr && std::filesystem::exists(cache)) {
      LoadedCheckpoint in = read_checkpoint(cache);
      return Case{std::move(in.world), cd_state_from_records(decode_cd_records(in.run_blob, cache))};
    }
    Case out = prepare_case();
    if (cache != nullptr) write_checkpoint(cache, out.world, encode_cd_records(cd_to_records(out.state)));
    return out;
  }();
  return c;
}

void print_histogram(const char* name, const CdRunCounters& c) {
  std::fprintf(stderr, "%s: sweeps per step histogram:%s  capped %llu of %llu\n", name,
               sweep_histogram_text(c.iteration_histogram).c_str(), static_cast<unsigned long long>(c.capped_steps),
               static_cast<unsigned long long>(c.steps));
}

void run_case(benchmark::State& state, const ContactDynamicsSettings& s, bool warm_start, const char* name) {
  Case c = sheared_case();
  c.state.counters = {};
  double updates = 0.0, contacts = 0.0, sweeps = 0.0, occupancy = 0.0, most = 0.0;
  std::int64_t steps = 0;
  for (auto _ : state) {
    if (!warm_start) {
      c.state.pair_impulses.clear();
      c.state.wall_impulses.clear();
    }
    const CdStepReport r = cd_step(c.world, c.state, s);
    updates += static_cast<double>(r.contacts) * r.iterations;
    contacts += static_cast<double>(r.contacts);
    sweeps += r.iterations;
    most = std::max(most, static_cast<double>(r.iterations));
    occupancy += c.state.lanes.occupancy();
    ++steps;
  }
  const auto n = static_cast<double>(steps);
  state.counters["contacts"] = contacts / n;
  state.counters["sweeps"] = sweeps / n;
  state.counters["max_sweeps"] = most;  // the slowest step's
  state.counters["lanes"] = occupancy / n;  // lanes in use over 8 per batch (of 4 per group with AVX2)
  state.counters["updates/s"] = benchmark::Counter(updates, benchmark::Counter::kIsRate);
  state.counters["ns/update"] = benchmark::Counter(updates, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["top_z"] = c.world.bodies[0].displacement;
  print_histogram(name, c.state.counters);
}

void BM_CdStep(benchmark::State& state) {
  ContactDynamicsSettings s = base_settings();
  s.threads = static_cast<int>(state.range(0));
  run_case(state, s, true, "default");
}
void BM_CdStepNoWarmStart(benchmark::State& state) { run_case(state, base_settings(), false, "no warm start"); }
void BM_CdStepFixedOrder(benchmark::State& state) {
  ContactDynamicsSettings s = base_settings();
  s.order = CdOrder::Colours;
  run_case(state, s, true, "fixed order");
}
void BM_CdStepSlabs(benchmark::State& state) {
  ContactDynamicsSettings s = base_settings();
  s.order = CdOrder::Slabs;
  s.threads = static_cast<int>(state.range(0));
  s.relaxation = static_cast<double>(state.range(1)) / 10.0;
  run_case(state, s, true, "slabs");
}
void BM_CdStepRelaxed(benchmark::State& state) {
  ContactDynamicsSettings s = base_settings();
  s.relaxation = static_cast<double>(state.range(0)) / 10.0;
  run_case(state, s, true, "relaxation");
}
// The fast setting with focus sweeps (focus_sweeps.hpp), one thread; range(0): 1000 K/contacts,
// range(1): M, range(2): 10 ω_f, range(3): 0 slabs ω = 1.8, 1 random colours ω = 1.
void BM_CdStepFocus(benchmark::State& state) {
  ContactDynamicsSettings s = state.range(3) == 0 ? fast_settings() : base_settings();
  s.threads = 1;
  s.focus_fraction = static_cast<double>(state.range(0)) / 1000.0;
  s.focus_sweeps = static_cast<int>(state.range(1));
  s.focus_relaxation = static_cast<double>(state.range(2)) / 10.0;
  run_case(state, s, true, "focus");
}

BENCHMARK(BM_CdStep)->Arg(1)->Arg(2)->Iterations(150)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CdStepNoWarmStart)->Iterations(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CdStepFixedOrder)->Iterations(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CdStepSlabs)->Args({1, 10})->Args({2, 10})->Args({1, 10})->Args({2, 10})->Args({1, 18})->Args({2, 18})->Iterations(150)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CdStepFocus)->Args({0, 1, 18, 0})->Args({80, 2, 18, 0})->Args({0, 1, 18, 1})->Args({80, 2, 18, 1})->Iterations(150)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CdStepRelaxed)->Arg(8)->Arg(13)->Arg(16)->Arg(18)->Iterations(100)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace granflow

BENCHMARK_MAIN();
