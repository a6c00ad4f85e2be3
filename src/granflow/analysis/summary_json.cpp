#include "granflow/analysis/summary_json.hpp"

namespace granflow {

using nlohmann::json;

json to_json(const ZoneLimit& l) { return {{"value", l.value}, {"err", l.err}}; }

namespace {
json zone(const ZoneLimit& bottom, const ZoneLimit& top, const ZoneLimit& thick) {
  return {{"bottom", to_json(bottom)}, {"top", to_json(top)}, {"thickness", to_json(thick)}};
}
}  // namespace

json to_json(const ExponentialFit& f) {
  if (!f.ok()) return nullptr;
  return {{"length", {{"value", f.length()}, {"err", f.length_err()}}},
          {"amplitude", {{"value", f.amplitude()}, {"err", f.amplitude_err()}}},
          {"chi2_per_dof", f.chi2_per_dof()},
          {"bins", f.line.n}};
}

json to_json(const ZoneKappa& k) {
  json j = {{"z_range", {k.z_lo, k.z_hi}}, {"bins", k.fit.line.n}};
  if (!k.fit.ok()) {
    j["kappa"] = nullptr;  // undetermined: too few bins, or no zone
    return j;
  }
  j["kappa"] = {{"value", k.fit.exponent()}, {"err", k.fit.exponent_err()}};
  j["prefactor"] = {{"value", k.fit.prefactor()}, {"err", k.fit.prefactor_err()}};
  j["chi2_per_dof"] = k.fit.chi2_per_dof();
  return j;
}

json to_json(const MuDagger& m, const MuDaggerRule& rule) {
  if (m.bins == 0)  // no usable wall bin: undetermined
    return {{"value", nullptr}, {"err", nullptr}, {"bins", 0}, {"threshold_reached", false},
            {"slip_max", rule.slip_max}, {"slip_used_max", nullptr}, {"chi2_per_dof", nullptr},
            {"estimator", "weighted mean of mu_tau_x over the bins with slip < slip_max"}};
  return {{"value", m.value},   {"err", m.err},
          {"bins", m.bins},     {"threshold_reached", m.threshold_reached},
          {"slip_max", rule.slip_max}, {"slip_used_max", m.slip_used_max},
          {"chi2_per_dof", m.bins > 1 ? json(m.chi2_per_dof) : json(nullptr)},
          {"estimator", "weighted mean of mu_tau_x over the bins with slip < slip_max"}};
}

json to_json(const PsiRise& r, const PsiRiseRule& rule) {
  const std::string method =
      "the steepest straight-line rise of Psi against log10 slip over window_decades of slip (bins with slip > "
      "slip_sigmas slip_err), by slope - 2 sigma; decades_20_80 = 0.6 / slope, the decades a rise at that slope "
      "takes from Psi = 0.2 to 0.8; log10_slip_half, where the line crosses Psi = 0.5";
  json j = {{"window_decades", rule.window_decades}, {"slip_sigmas", rule.slip_sigmas}, {"method", method}};
  if (!r.ok()) {
    j["slope_per_decade"] = nullptr;
    return j;
  }
  j["slope_per_decade"] = {{"value", r.line.slope}, {"err", r.line.slope_err()}};
  j["decades_20_80"] = {{"value", r.decades}, {"err", r.decades_err}};
  j["log10_slip_half"] = {{"value", r.log10_slip_half}, {"err", r.log10_slip_half_err}};
  j["slip_from"] = r.s_from;
  j["slip_to"] = r.s_to;
  j["bins"] = r.line.n;
  j["bins_below_0.2"] = r.below;
  j["bins_above_0.8"] = r.above;
  return j;
}

json to_json(const ChuteZones& z, const ChuteZoneRules& r) {
  json j = {{"bin_width", z.bin_width}, {"flow_found", z.flow_found}, {"creep_found", z.creep_found}};
  j["A"] = zone(z.a_bottom, z.surface, z.a);
  j["B"] = zone(z.b_bottom, z.a_bottom, z.b);
  if (z.flow_found) {
    j["B"]["shear_rate"] = {{"value", z.flow_fit.slope}, {"err", z.flow_fit.slope_err()}};
    j["B"]["fit"] = {{"intercept", z.flow_fit.intercept}, {"slope", z.flow_fit.slope},
                     {"chi2_per_dof", z.flow_fit.chi2_per_dof()}, {"z_range", {z.flow_fit_zlo, z.flow_fit_zhi}}};
  }
  j["C"] = zone(z.d_top, z.b_bottom, z.c);
  j["D"] = zone(z.d_bottom, z.d_top, z.d);
  j["D"]["fit"] = to_json(z.creep_fit);
  j["rules"] = {{"phi_empty", r.phi_empty}, {"phi_gas", r.phi_gas},   {"seed_bins", r.seed_bins},
                {"k_sigma", r.k_sigma},     {"max_fail", r.max_fail}, {"lin_tol", r.lin_tol},
                {"ln_tol", r.ln_tol},       {"min_signal", r.min_signal}, {"a_reach", r.a_reach},
                {"bin_correlation", z.bin_correlation}};
  return j;
}

json to_json(const ShearCellZones& z, const ShearCellRules& r) {
  json j = {{"regime", to_string(z.regime)}, {"bin_width", z.bin_width}, {"z_half", z.z_half},
            {"bottom", to_json(z.bottom)},   {"top", to_json(z.top)}};
  if (z.regime == ShearRegime::bottom_localised) {
    j["E"] = zone(z.e_bottom, z.ef_break, z.e);
    j["E"]["fit"] = to_json(z.e_fit);
    j["F"] = zone(z.ef_break, z.top, z.f);
    j["F"]["fit"] = to_json(z.f_fit);
  } else if (z.regime != ShearRegime::undetermined) {
    j["plug"] = zone(z.plug_bottom, z.plug_top, thickness(z.plug_bottom, z.plug_top));
    j["plug"]["velocity"] = to_json(z.plug_velocity);
    j["top_band"] = zone(z.plug_top, z.top, z.top_band);
    j["top_band"]["fit"] = to_json(z.top_band_fit);
    if (z.regime == ShearRegime::central_plug) j["bottom_band"] = zone(z.bottom, z.plug_bottom, z.bottom_band);
  }
  j["rules"] = {{"plug_eps", r.plug_eps},       {"wall_eps", r.wall_eps},       {"plug_min_bins", r.plug_min_bins},
                {"plug_min_fraction", r.plug_min_fraction}, {"min_segment", r.min_segment}, {"min_signal", r.min_signal},
                {"break_sigmas", r.break_sigmas}, {"regime_margin", r.regime_margin},
                {"bin_correlation", z.bin_correlation}};
  return j;
}

}  // namespace granflow
