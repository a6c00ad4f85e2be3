#include "granflow/analysis/analyze_result_dir.hpp"

#include <cmath>

#include <fmt/format.h>

#include "granflow/analysis/averaging_stationarity.hpp"
#include "granflow/analysis/local_exponent.hpp"
#include "granflow/analysis/summary_json.hpp"
#include "granflow/core/atomic_file.hpp"
#include "granflow/core/error.hpp"
#include "granflow/io/config.hpp"
#include "granflow/io/profile_csv.hpp"
#include "granflow/measure/steady_state.hpp"

namespace granflow {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

fs::path measure_file(const fs::path& dir) {
  const fs::path in_profiles = dir / "profiles" / "measure.json";
  return fs::exists(in_profiles) || !fs::exists(dir / "measure.json") ? in_profiles : dir / "measure.json";
}

// Zones and the kappa fit of each zone, for a chute.
json analyze_chute(const ProfileZ& p, json& kappa) {
  const ChuteZoneRules rules;
  const ChuteZones z = detect_chute_zones({p.z, p.phi, p.vx, p.vx_err}, rules);
  if (z.flow_found) kappa["flow"] = to_json(fit_zone_kappa(p, z.b_bottom.value, z.a_bottom.value, z.bin_correlation));
  if (z.creep_found) kappa["creep"] = to_json(fit_zone_kappa(p, z.d_bottom.value, z.d_top.value, z.bin_correlation));
  return to_json(z, rules);
}

json analyze_shear_cell(const ProfileZ& p, json& kappa) {
  const ShearCellRules rules;
  const ShearCellZones z = detect_shear_cell_zones({p.z, p.vx, p.vx_err}, rules);
  if (z.regime == ShearRegime::bottom_localised) {
    kappa["shear_band"] = to_json(fit_shear_band_kappa(p, z.e_bottom.value, z.ef_break.value, z.bin_correlation));
    kappa["creep"] = to_json(fit_zone_kappa(p, z.ef_break.value, z.top.value, z.bin_correlation));
  } else if (z.regime != ShearRegime::undetermined) {
    // Top localisation: kappa on the band's fitted bins, below those moving with the top wall.
    const double band_top = std::isfinite(z.top_band_fit_top.value) ? z.top_band_fit_top.value : z.top.value;
    kappa["top_band"] = to_json(fit_zone_kappa(p, z.plug_top.value, band_top, z.bin_correlation));
    if (z.regime == ShearRegime::central_plug)
      kappa["bottom_band"] = to_json(fit_zone_kappa(p, z.bottom.value, z.plug_bottom.value, z.bin_correlation));
  }
  return to_json(z, rules);
}

void write_kappa_z(const fs::path& file, const ProfileZ& p) {
  const LocalExponent k = local_exponent(p.z, p.gamma_dot, p.gamma_dot_err, p.t, p.t_err, kKappaHalfWindow);
  std::vector<double> points(k.points.begin(), k.points.end());
  write_csv_table(file,
                  {"granflow analyze: local exponent kappa = d ln T / d ln |gamma_dot|",
                   "slope of a power-law fit over a centred window of 5 bins (points = bins used); kappa_err "
                   "scaled for bins that share grains (docs/analysis.md)",
                   "z in <d>, gamma_dot in sqrt(g/<d>), T in g<d>"},
                  {"z", "gamma_dot", "T", "kappa", "kappa_err", "points"},
                  {k.z, p.gamma_dot, p.t, k.kappa, k.kappa_err, points});
}

json analyze_wall(const fs::path& file, const WallProfile& w, double mu_pw) {
  const MuDaggerRule rule;
  const MuDagger dagger = estimate_mu_dagger(w.slip, w.mu_tau_x, w.mu_tau_x_err, rule);
  const PsiProfile psi = rescaled_friction(w.mu_tau_x, w.mu_tau_x_err, mu_pw, dagger);
  write_csv_table(file,
                  {"granflow analyze: Psi = (mu_tau_x - mu_dagger) / (mu_pw - mu_dagger)",
                   "slip = v_x,w / sqrt(T_xx,w); psi_err includes the (common) error of mu_dagger"},
                  {"z", "slip", "slip_err", "mu_tau_x", "mu_tau_x_err", "psi", "psi_err"},
                  {w.z, w.slip, w.slip_err, w.mu_tau_x, w.mu_tau_x_err, psi.psi, psi.psi_err});
  const bool determined = psi_determined(mu_pw, dagger);
  const PsiRiseRule rise_rule;
  return {{"mu_pw", mu_pw},
          {"mu_dagger", to_json(dagger, rule)},
          {"psi_file", "profiles/psi_z.csv"},
          {"psi_determined", determined},
          {"psi_rise", determined ? to_json(steepest_psi_rise(w.slip, w.slip_err, psi.psi, psi.psi_err, rise_rule),
                                            rise_rule)
                                  : json(nullptr)}};
}

// The averaging window's stationarity from the run's thermo.csv (averaging_stationarity.hpp),
// or null with the reason when there is no thermo.csv or too few rows in the window.
json analyze_stationarity(const fs::path& dir, const json& measure) {
  const fs::path thermo = dir / "thermo.csv";
  const auto number = [&](const char* key, double fallback) {
    return measure.contains(key) && measure[key].is_number() ? measure[key].get<double>() : fallback;
  };
  const double start = number("averaging_start", NAN), end = number("averaging_end", NAN);
  if (!fs::exists(thermo)) return {{"stationary", nullptr}, {"reason", "no thermo.csv beside profiles/"}};
  if (!(end > start)) return {{"stationary", nullptr}, {"reason", "no averaging window in measure.json"}};
  // A check beside the analysis: a thermo.csv or config.toml it cannot read leaves it
  // undetermined, with the reason, and the rest of the summary is written.
  std::optional<AveragingStationarity> s;
  try {
    // Runs before 2026-12-25 wrote no SFD settings into measure.json: their resolved config.
    MeasureSpec sfd;
    if (!measure.contains("sfd_window") && fs::exists(dir / "config.toml")) sfd = load_config(dir / "config.toml").measure;
    s = averaging_stationarity(thermo, start, end, number("sfd_window", sfd.sfd_window),
                               number("sfd_tolerance", sfd.sfd_tolerance));
  } catch (const InputError& e) {
    return {{"stationary", nullptr}, {"reason", e.what()}};
  }
  if (!s)
    return {{"stationary", nullptr},
            {"reason", fmt::format("fewer than {} thermo rows in the averaging window", SteadyStateDetector::min_samples)}};
  json signals = json::object();
  for (const SignalDrift& d : s->signals)
    signals[d.name] = {{"change", d.change}, {"spread", d.spread}, {"slope_sigmas", d.slope_sigmas},
                       {"samples", d.samples}, {"stationary", d.stationary}};
  return {{"stationary", s->stationary}, {"tolerance", s->tolerance}, {"sfd_window", s->sfd_window},
          {"window", {start, end}}, {"signals", signals}};
}

// Bookkeeping copied from measure.json to the summary's top level.
void copy_run_fields(const json& measure, json& summary) {
  for (const char* key : {"sfd_reached", "sfd_time", "unsteady", "averaging_start", "averaging_end", "samples",
                          "bin_width", "kernel", "theta_deg", "mu_pw", "mu_pp", "wall_velocity", "M_tilde"})
    if (measure.contains(key)) summary[key] = measure[key];
  summary["run"] = measure;
}

}  // namespace

void analyze_result_dir(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir.string(), "not a directory");
  const fs::path profiles = dir / "profiles";
  const fs::path mfile = measure_file(dir);
  const json measure = read_measure_json(mfile);
  const RunInfo info = run_info(measure, mfile);
  // A run that averaged nothing has no profiles to analyse (and any profile files beside
  // its measure.json would be another run's).
  const auto samples = measure.find("samples");
  if (samples == measure.end() || !samples->is_number() || !(samples->get<double>() > 0.0))
    throw InputError(mfile.string() + ": samples",
                     fmt::format("no profiles were averaged (samples = {}, sfd_reached = {}): nothing to analyse",
                                 samples == measure.end() ? "missing" : samples->dump(),
                                 measure.contains("sfd_reached") ? measure["sfd_reached"].dump() : "missing"));
  const ProfileZ p = read_profile_z(profiles / "profile_z.csv");
  const WallProfile w = read_wall_z(profiles / "wall_z.csv");
  json summary = {{"geometry", info.geometry}};
  copy_run_fields(measure, summary);
  json kappa = json::object();
  summary["zones"] = info.geometry == "chute" ? analyze_chute(p, kappa) : analyze_shear_cell(p, kappa);
  write_kappa_z(profiles / "kappa_z.csv", p);
  kappa["local"] = {{"file", "profiles/kappa_z.csv"}, {"window_bins", 2 * kKappaHalfWindow + 1}};
  summary["kappa"] = kappa;
  summary["wall"] = analyze_wall(profiles / "psi_z.csv", w, info.mu_pw);
  summary["averaging_stationarity"] = analyze_stationarity(dir, measure);
  write_file_atomic(dir / "summary.json", summary.dump(2) + "\n");
}

}  // namespace granflow
