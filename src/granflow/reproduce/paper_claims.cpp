#include "granflow/reproduce/paper_claims.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <optional>

#include <fmt/format.h>

#include "granflow/analysis/bin_correlation.hpp"
#include "granflow/analysis/profile_grid.hpp"

namespace granflow {

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::agree: return "agree";
    case Verdict::disagree: return "disagree";
    case Verdict::not_measured: break;
  }
  return "not measured";
}

namespace {

using Runs = std::vector<const RunResults*>;

struct Value {
  double v = NAN;
  double err = NAN;
  bool ok() const { return std::isfinite(v); }
  double sigma() const { return std::isfinite(err) ? err : 0.0; }  // the error, 0 when unknown
};

std::string show(const Value& x) {
  if (!x.ok()) return "n/a";
  return std::isfinite(x.err) ? fmt::format("{:.3g} ± {:.2g}", x.v, x.err) : fmt::format("{:.3g}", x.v);
}

// Whether a shear cell's label names its Ṽ.
bool shown_speed(double v) { return v > 0 && v != 1.0; }

std::string label(const RunResults& r) {
  if (r.geometry == "chute") return fmt::format("θ={:g}°, μ_pw={:g}", r.theta_deg, r.mu_pw);
  // Ṽ = 1, the wall speed of the paper's figures, goes unsaid (0: a result without it)
  if (shown_speed(r.velocity_tilde)) return fmt::format("M̃={:g}, Ṽ={:g}, μ_pw={:g}", r.mass_tilde, r.velocity_tilde, r.mu_pw);
  return fmt::format("M̃={:g}, μ_pw={:g}", r.mass_tilde, r.mu_pw);
}

// The entry of summary.json at the path `keys`, or nullptr.
const nlohmann::json* summary_at(const RunResults& r, std::initializer_list<const char*> keys) {
  const nlohmann::json* at = &r.summary;
  for (const char* key : keys) {
    if (!at->is_object() || !at->contains(key)) return nullptr;
    at = &(*at)[key];
  }
  return at;
}

Value summary_value(const RunResults& r, std::initializer_list<const char*> keys) {
  const nlohmann::json* at = summary_at(r, keys);
  if (!at) return {};
  if (at->is_number()) return {at->get<double>(), NAN};
  if (!at->is_object() || !at->contains("value") || !(*at)["value"].is_number()) return {};
  const double err = at->contains("err") && (*at)["err"].is_number() ? (*at)["err"].get<double>() : NAN;
  return {(*at)["value"].get<double>(), err};
}

// Zone limits [bottom, top] of summary.json's zones.<name>, or nullopt.
std::optional<std::pair<double, double>> zone_span(const RunResults& r, const char* name) {
  const Value lo = summary_value(r, {"zones", name, "bottom"});
  const Value hi = summary_value(r, {"zones", name, "top"});
  if (!lo.ok() || !hi.ok() || hi.v <= lo.v) return std::nullopt;
  return std::make_pair(lo.v, hi.v);
}

// c of bins that share grains through the sphere kernel (profile_z; profile_yz rows),
// analysis/bin_correlation.hpp: 3.3 at 0.25 <d>, 1 for bins of 1 <d> or wider. The wall
// bins take each contact by its grain's centre, so they are independent (c = 1).
double kernel_c(const std::vector<double>& z) { return z.size() >= 2 ? correlated_bins(median_spacing(z)) : 1.0; }

// Mean of a column over the bins with z in [lo, hi], with the error of a mean of bins
// whose correlation is c: sqrt(c sum err^2) / n.
Value mean_over(const std::vector<double>& z, const std::vector<double>& v, const std::vector<double>& err, double lo,
                double hi, double c) {
  double s = 0, e2 = 0;
  int n = 0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    if (z[i] < lo || z[i] > hi || !std::isfinite(v[i])) continue;
    s += v[i];
    e2 += std::isfinite(err[i]) ? err[i] * err[i] : 0.0;
    ++n;
  }
  if (n == 0) return {};
  return {s / n, std::sqrt(c * e2) / n};
}

double max_of(const std::vector<double>& v) {
  double m = -INFINITY;
  for (double x : v)
    if (std::isfinite(x)) m = std::max(m, x);
  return m;
}

// Packing fraction above which a bin holds dense grains, not a gap or a gas.
constexpr double kDensePhi = 0.3;

// Chute: <v_x> of the first 2 <d> of dense material above the base, over the largest <v_x>.
Value base_over_surface(const RunResults& r) {
  const ProfileZ& p = r.z;
  double z0 = NAN;
  for (std::size_t i = 0; i < p.z.size(); ++i) {
    if (p.phi[i] > kDensePhi) {
      z0 = p.z[i];
      break;
    }
  }
  const double top = max_of(p.vx);
  if (!std::isfinite(z0) || !(top > 0)) return {};
  const Value base = mean_over(p.z, p.vx, p.vx_err, z0, z0 + 2.0, kernel_c(p.z));
  return {base.v / top, base.err / top};
}

Claim claim(const char* geometry, const char* statement, const char* rule) {
  Claim c;
  c.geometry = geometry;
  c.statement = statement;
  c.rule = rule;
  return c;
}

// "agree" when every run passes, "disagree" when one fails, "not measured" with no run.
void decide(Claim& c, const std::vector<bool>& passes) {
  if (passes.empty()) {
    c.verdict = Verdict::not_measured;
    if (c.measured.empty()) c.measured = "no finished run of this kind";
    return;
  }
  c.verdict = std::all_of(passes.begin(), passes.end(), [](bool b) { return b; }) ? Verdict::agree : Verdict::disagree;
}

void add(std::string& text, const std::string& more) { text += (text.empty() ? "" : "; ") + more; }

// The runs of one geometry that pass `keep`. The claims are about steady flows, so a run
// averaged without an SFD state is left out unless `with_unsteady`, and named in the claim's
// measured column, so that no run drops out of a claim unseen.
Runs select(Claim& c, const std::vector<RunResults>& all, const std::string& geometry,
            const std::function<bool(const RunResults&)>& keep = {}, bool with_unsteady = false) {
  Runs out;
  for (const RunResults& r : all) {
    if (r.geometry != geometry || (keep && !keep(r))) continue;
    if (r.unsteady && !with_unsteady)
      add(c.measured, label(r) + ": unsteady (no SFD state), not counted");
    else
      out.push_back(&r);
  }
  return out;
}

// Where localised and whole-height chute flows part: ⟨v_x⟩ over the first 2⟨d⟩ of dense
// grains as a fraction of the largest ⟨v_x⟩. A Bagnold profile of depth h,
// v ∝ 1 − (1 − z/h)^(3/2), gives ≈ 1.5/h there (2.6 % at the paper's h ≈ 57⟨d⟩), so 1 %
// is below it for any depth up to ~145⟨d⟩; the localised quick runs give 10⁻⁸ to 6 × 10⁻⁴,
// and a chute creeping near its stopping angle 1.5 × 10⁻⁴. (It was 5 %, which is Bagnold's
// value at z = 2⟨d⟩, not its mean over the first 2⟨d⟩: docs/reproduce.md.)
constexpr double kBaseFraction = 0.01;

Claim chute_localised(const std::vector<RunResults>& all) {
  Claim c = claim("chute", "Flow localised near the free surface for any finite μ_pw",
                  "every chute run with μ_pw > 0 has ⟨v_x⟩ over the first 2⟨d⟩ of dense grains (φ > 0.3) "
                  "below 1 % of the largest ⟨v_x⟩");
  std::vector<bool> pass;
  for (const RunResults* r : select(c, all, "chute", [](const RunResults& x) { return x.mu_pw > 0; })) {
    const Value ratio = base_over_surface(*r);
    add(c.measured, fmt::format("{}: v_base/v_max = {}", label(*r), show(ratio)));
    pass.push_back(ratio.ok() && ratio.v < kBaseFraction);
  }
  decide(c, pass);
  return c;
}

Claim chute_whole_height(const std::vector<RunResults>& all) {
  // The negation of the localisation rule of chute_localised(): the grains next to the base
  // flow instead of creeping. (The first rule, above 30 %, asked for sliding at the base; a
  // chute on a bumpy base shears down to it instead, docs/reproduce.md.)
  Claim c = claim("chute", "Whole-height flow at μ_pw = 0",
                  "every chute run with μ_pw = 0 has ⟨v_x⟩ over the first 2⟨d⟩ of dense grains at or above 1 % of "
                  "the largest ⟨v_x⟩ (the negation of the localisation rule)");
  std::vector<bool> pass;
  const auto frictionless = [](const RunResults& x) { return x.mu_pw == 0; };
  for (const RunResults* r : select(c, all, "chute", frictionless, true)) {
    const Value ratio = base_over_surface(*r);
    add(c.measured, fmt::format("{}: v_base/v_max = {}{}", label(*r), show(ratio),
                                r->unsteady ? " (unsteady: no SFD state, averaged while it accelerates)" : ""));
    pass.push_back(ratio.ok() && ratio.v >= kBaseFraction);
  }
  decide(c, pass);
  return c;
}

// Checks that a sequence of values, in the order of a control parameter, moves one way:
// no step against the trend beyond 2 sigma, and the ends differ by more than 2 sigma.
bool monotone(const std::vector<Value>& v, int sign) {
  if (v.size() < 2) return false;
  const auto sigma = [](const Value& a, const Value& b) { return std::hypot(a.sigma(), b.sigma()); };
  for (std::size_t k = 0; k + 1 < v.size(); ++k) {
    if (!v[k].ok() || !v[k + 1].ok()) return false;
    if (sign * (v[k + 1].v - v[k].v) < -2 * sigma(v[k], v[k + 1])) return false;
  }
  return sign * (v.back().v - v.front().v) > 2 * sigma(v.front(), v.back());
}

// Orders runs by one parameter. Ties (two runs at one value, e.g. two seeds) are taken in the
// order of their names, so a verdict never depends on the order the runs were listed in.
void order_by(Runs& list, double RunResults::*order) {
  std::sort(list.begin(), list.end(), [&](const RunResults* a, const RunResults* b) {
    return a->*order != b->*order ? a->*order < b->*order : a->name < b->name;
  });
}

// Groups runs by one parameter and orders each group by another.
std::map<double, Runs> group_by(const Runs& runs, double RunResults::*key, double RunResults::*order) {
  std::map<double, Runs> g;
  for (const RunResults* r : runs) g[r->*key].push_back(r);
  for (auto& [k, list] : g) order_by(list, order);
  return g;
}

// The same, grouped by two parameters.
std::map<std::pair<double, double>, Runs> group_by(const Runs& runs, double RunResults::*key_a,
                                                   double RunResults::*key_b, double RunResults::*order) {
  std::map<std::pair<double, double>, Runs> g;
  for (const RunResults* r : runs) g[{r->*key_a, r->*key_b}].push_back(r);
  for (auto& [k, list] : g) order_by(list, order);
  return g;
}

// The parameter a trend holds fixed, as a label ("μ_pw=0.5" for a series in θ).
std::string fixed_label(const RunResults& r, double RunResults::*fixed) {
  if (fixed == &RunResults::theta_deg) return fmt::format("θ={:g}°", r.theta_deg);
  if (fixed == &RunResults::mu_pw) return fmt::format("μ_pw={:g}", r.mu_pw);
  return label(r);
}

Claim trend_claim(const std::vector<RunResults>& all, const char* statement, const char* rule, double RunResults::*fixed,
                  double RunResults::*varied, const char* varied_name, int sign,
                  const std::function<bool(const RunResults&)>& keep) {
  Claim c = claim("chute", statement, rule);
  std::vector<bool> pass;
  for (const auto& [value, group] : group_by(select(c, all, "chute", keep), fixed, varied)) {
    if (group.size() < 2) continue;
    std::vector<Value> thickness;
    std::string list;
    for (const RunResults* r : group) {
      thickness.push_back(summary_value(*r, {"zones", "B", "thickness"}));
      add(list, fmt::format("{}={:g}: {}", varied_name, r->*varied, show(thickness.back())));
    }
    add(c.measured, fmt::format("[{}] h_B: {}", fixed_label(*group.front(), fixed), list));
    pass.push_back(monotone(thickness, sign));
  }
  decide(c, pass);
  return c;
}

Claim chute_thickness_theta(const std::vector<RunResults>& all) {
  return trend_claim(all, "Flow-zone (B) thickness grows with θ",
                     "at each μ_pw with ≥ 2 angles: h_B rises with θ (no step down beyond 2σ, ends apart by > 2σ)",
                     &RunResults::mu_pw, &RunResults::theta_deg, "θ", +1, {});
}

Claim chute_thickness_mu(const std::vector<RunResults>& all) {
  return trend_claim(all, "Flow-zone (B) thickness falls with μ_pw",
                     "at each θ with ≥ 2 finite μ_pw: h_B falls as μ_pw rises (no step up beyond 2σ, ends apart by > 2σ)",
                     &RunResults::theta_deg, &RunResults::mu_pw, "μ_pw", -1,
                     [](const RunResults& r) { return r.mu_pw > 0; });
}

Claim chute_creep_length(const std::vector<RunResults>& all) {
  Claim c = claim("chute", "Exponential creep (zone D) with lengths of a few ⟨d⟩, weakly dependent on μ_pw",
                  "every chute run with μ_pw > 0 has a D zone with 0.3 ≤ ℓ ≤ 10 ⟨d⟩, and at one θ the largest ℓ is "
                  "at most twice the smallest");
  std::vector<bool> pass;
  for (const auto& [theta, group] : group_by(select(c, all, "chute", [](const RunResults& r) { return r.mu_pw > 0; }),
                                             &RunResults::theta_deg, &RunResults::mu_pw)) {
    double lo = INFINITY, hi = 0;
    for (const RunResults* r : group) {
      const Value l = summary_value(*r, {"zones", "D", "fit", "length"});
      add(c.measured, fmt::format("{}: ℓ = {}", label(*r), show(l)));
      pass.push_back(l.ok() && l.v >= 0.3 && l.v <= 10);
      if (l.ok()) lo = std::min(lo, l.v), hi = std::max(hi, l.v);
    }
    if (group.size() >= 2) pass.push_back(hi <= 2 * lo);
  }
  decide(c, pass);
  return c;
}

// Largest |v_x(y,z)/<v_x(z)> - 1| - 2 sigma over the (y, z) bins with z in [lo, hi]: the
// variation that noise cannot account for (the plain maximum over noisy bins grows with
// their noise; the deepest creep bins carry errors of 25-80 %).
double transverse_spread(const ProfileYZ& p, double lo, double hi) {
  double m = 0;
  for (std::size_t i = 0; i < p.z.size(); ++i) {
    if (p.z[i] < lo || p.z[i] > hi || !std::isfinite(p.vx_over_mean[i])) continue;
    const double err = std::isfinite(p.vx_over_mean_err[i]) ? p.vx_over_mean_err[i] : 0.0;
    m = std::max(m, std::abs(p.vx_over_mean[i] - 1) - 2 * err);
  }
  return m;
}

using Span = std::pair<double, double>;

// Applies `check` to every chute run with mu_pw > 0 that has zones B and D; a run without
// them fails the claim. `check` adds its numbers to c.measured and returns the run's pass.
void check_chutes_with_zones(const std::vector<RunResults>& all, Claim& c, std::vector<bool>& pass,
                             const std::function<bool(const RunResults&, Span b, Span d)>& check) {
  for (const RunResults* r : select(c, all, "chute", [](const RunResults& x) { return x.mu_pw > 0; })) {
    const auto d = zone_span(*r, "D");
    const auto b = zone_span(*r, "B");
    if (!d || !b) {
      add(c.measured, label(*r) + ": zones B/D not found");
      pass.push_back(false);
      continue;
    }
    pass.push_back(check(*r, *b, *d));
  }
}

Claim chute_transverse(const std::vector<RunResults>& all) {
  Claim c = claim("chute", "Transverse v_x variations up to ~25 % in the creep zone, a near plug at the top",
                  "in every chute run with μ_pw > 0: the largest |v_x(y,z)/⟨v_x(z)⟩ − 1| − 2σ in zone D lies in "
                  "[0.1, 0.5] and exceeds the one in the upper half of zone B");
  std::vector<bool> pass;
  check_chutes_with_zones(all, c, pass, [&](const RunResults& r, Span b, Span d) {
    const double in_d = transverse_spread(r.yz, d.first, d.second);
    const double top = transverse_spread(r.yz, 0.5 * (b.first + b.second), b.second);
    add(c.measured, fmt::format("{}: D {:.0f} %, top of B {:.0f} %", label(r), 100 * in_d, 100 * top));
    return in_d >= 0.1 && in_d <= 0.5 && in_d > top;
  });
  decide(c, pass);
  return c;
}

Claim chute_temperature_rises(const std::vector<RunResults>& all) {
  Claim c = claim("chute", "T rises from the base to the surface",
                  "in every chute run with μ_pw > 0: T averaged over 1⟨d⟩ windows rises from window to window "
                  "from the bottom of D to the top of B in ≥ 80 % of the steps, and T at the top of B exceeds T in D");
  std::vector<bool> pass;
  check_chutes_with_zones(all, c, pass, [&](const RunResults& r, Span b, Span d) {
    const ProfileZ& p = r.z;
    int up = 0, steps = 0;
    Value prev = mean_over(p.z, p.t, p.t_err, d.first, d.first + 1, kernel_c(p.z));
    for (double z = d.first + 1; z + 1 <= b.second + 1e-9; z += 1) {
      const Value next = mean_over(p.z, p.t, p.t_err, z, z + 1, kernel_c(p.z));
      if (prev.ok() && next.ok()) up += next.v > prev.v ? 1 : 0, ++steps;
      prev = next;
    }
    const Value t_d = mean_over(p.z, p.t, p.t_err, d.first, d.second, kernel_c(p.z));
    const Value t_b = mean_over(p.z, p.t, p.t_err, b.second - 1, b.second, kernel_c(p.z));
    add(c.measured, fmt::format("{}: rises in {}/{} steps, T(top of B)/T(D) = {:.3g}", label(r), up, steps, t_b.v / t_d.v));
    return steps > 0 && up >= 0.8 * steps && t_b.v > t_d.v;
  });
  decide(c, pass);
  return c;
}

// κ within max(tol, 2σ) of target, from a fit that says something: σ ≤ tol (a κ of 0 ± 0.7
// is within 2σ of anything).
bool kappa_near(const Value& k, double target, double tol) {
  return k.ok() && std::isfinite(k.err) && k.err <= tol && std::abs(k.v - target) <= std::max(tol, 2 * k.err);
}

Claim chute_kappa(const std::vector<RunResults>& all) {
  Claim c = claim("chute", "T ∝ γ̇^κ with κ ≈ 1 in the creep zone and ≈ 2 in the flow zone",
                  "every chute run with μ_pw > 0: |κ_D − 1| ≤ max(0.35, 2σ) and |κ_B − 2| ≤ max(0.5, 2σ), each "
                  "fit with σ at most its tolerance");
  std::vector<bool> pass;
  for (const RunResults* r : select(c, all, "chute", [](const RunResults& x) { return x.mu_pw > 0; })) {
    const Value kd = summary_value(*r, {"kappa", "creep", "kappa"});
    const Value kb = summary_value(*r, {"kappa", "flow", "kappa"});
    add(c.measured, fmt::format("{}: κ_D = {}, κ_B = {}", label(*r), show(kd), show(kb)));
    pass.push_back(kappa_near(kd, 1.0, 0.35) && kappa_near(kb, 2.0, 0.5));
  }
  decide(c, pass);
  return c;
}

Claim chute_mu_surface(const std::vector<RunResults>& all) {
  Claim c = claim("chute", "μ_τ ≈ μ_pw near the free surface",
                  "every chute run with μ_pw > 0: μ_τ averaged over the top 2⟨d⟩ of zone B is ≥ 0.7 μ_pw");
  std::vector<bool> pass;
  for (const RunResults* r : select(c, all, "chute", [](const RunResults& x) { return x.mu_pw > 0; })) {
    const auto b = zone_span(*r, "B");
    if (!b) {
      add(c.measured, label(*r) + ": zone B not found");
      pass.push_back(false);
      continue;
    }
    const Value mu = mean_over(r->wall.z, r->wall.mu_tau, r->wall.mu_tau_err, b->second - 2, b->second, 1.0);
    add(c.measured, fmt::format("{}: μ_τ/μ_pw = {}", label(*r), show({mu.v / r->mu_pw, mu.err / r->mu_pw})));
    pass.push_back(mu.ok() && mu.v >= 0.7 * r->mu_pw);
  }
  decide(c, pass);
  return c;
}

// The paper's 0.17 is μ_τ = |τ_w|/σ_yy itself, the whole of the sidewall's effective
// friction, in the creep zone (§5: "Deeper in the flow, the effective friction weakens and
// tends towards a constant value (≈ 0.17) in the creep zone. This value is independent of
// the grain-sidewall friction coefficient"). Until 2026-12-25 the rule tested μ†, the x
// component at vanishing slip, another quantity (docs/reproduce.md). Runs with μ_pw < 0.3
// are left out: Coulomb caps μ_τ at μ_pw, so below ~0.2 it cannot reach 0.17.
constexpr double kCreepFriction = 0.17, kCreepFrictionTol = 0.05;

Claim chute_mu_creep(const std::vector<RunResults>& all) {
  Claim c = claim("chute", "μ_τ weakens to a constant ≈ 0.17 in the creep zone, independent of μ_pw",
                  "every chute run with μ_pw ≥ 0.3: μ_τ averaged over zone D is within max(0.05, 2σ) of 0.17, and "
                  "at one θ the runs' values lie within 0.05 of each other");
  std::vector<bool> pass;
  for (const auto& [theta, group] : group_by(select(c, all, "chute", [](const RunResults& x) { return x.mu_pw >= 0.3; }),
                                             &RunResults::theta_deg, &RunResults::mu_pw)) {
    double lo = INFINITY, hi = -INFINITY;
    for (const RunResults* r : group) {
      const auto d = zone_span(*r, "D");
      if (!d) {
        add(c.measured, label(*r) + ": zone D not found");
        pass.push_back(false);
        continue;
      }
      const Value mu = mean_over(r->wall.z, r->wall.mu_tau, r->wall.mu_tau_err, d->first, d->second, 1.0);
      add(c.measured, fmt::format("{}: μ_τ over zone D = {} (μ† = {})", label(*r), show(mu),
                                  show(summary_value(*r, {"wall", "mu_dagger"}))));
      pass.push_back(mu.ok() && std::abs(mu.v - kCreepFriction) <=
                                    std::max(kCreepFrictionTol, 2 * mu.sigma()));
      if (mu.ok()) lo = std::min(lo, mu.v), hi = std::max(hi, mu.v);
    }
    if (group.size() >= 2) pass.push_back(hi - lo <= kCreepFrictionTol);
  }
  decide(c, pass);
  return c;
}

// The line between "tends to 0" (shear cell) and "a plateau that is not zero" (chute) for
// μ† at low slip, as a fraction of μ_pw (paper §5: "Sidewall friction coefficient indeed
// tends towards zero at low v/√T for shear-driven flows (when shear is localized at the
// bottom) whereas for gravity-driven flows, it reaches a plateau whose value is not zero").
constexpr double kLowSlipFraction = 0.2;

// The S of Ψ against the slip (paper §5.2: "The reported curves have an S-shape, indicating
// that a strong increase of μ_τ,x/μ_pw is observed for a relatively small variation of"
// the slip): the analysis' steepest rise (analysis/psi_rise.hpp), at its slope, would take
// Ψ from 0.2 to 0.8 within this many decades of slip (beyond 2σ), and the data go from a
// low plateau to past 0.8 (the upper plateau is "potentially reached" in the paper, so it
// is not asked for).
constexpr double kSRiseDecades = 1.0;

// What the S test saw, and whether it passed; "no rise found" when the analysis found none.
std::pair<std::string, bool> psi_s_shape(const RunResults& r) {
  const Value d = summary_value(r, {"wall", "psi_rise", "decades_20_80"});
  const Value slope = summary_value(r, {"wall", "psi_rise", "slope_per_decade"});
  if (!d.ok() || !slope.ok()) return {"no rise of Ψ found", false};
  const auto count = [&](const char* key) {
    const double n = summary_value(r, {"wall", "psi_rise", key}).v;
    return std::isfinite(n) ? static_cast<int>(n) : 0;
  };
  const int lo = count("bins_below_0.2"), hi = count("bins_above_0.8");
  return {fmt::format("steepest rise of Ψ {} per decade of slip (0.2→0.8 in {} decades at that slope), {} bins "
                      "below 0.2 and {} above 0.8",
                      show(slope), show(d), lo, hi),
          d.v + 2 * d.err <= kSRiseDecades && lo > 0 && hi > 0};
}

// A master curve: the chute runs' rises sit at one slip. The slip where each run's steepest
// rise crosses Psi = 0.5 (analysis/psi_rise.hpp) agrees between every two runs within this
// many decades (beyond 2 sigma): half the window of the steepest rise, and about half
// the 0.24-0.53 decades the quick chutes' rises take from 0.2 to 0.8. Set 2026-12-25,
// after the quick sweep's figure (psi_vs_slip), which shows the rises together.
constexpr double kMasterCurveDecades = 0.25;

// The rise's position of each run (a run without one named "n/a, not compared"), and the
// largest pairwise |difference| - 2 sigma of those that have one (NaN: fewer than two).
std::pair<std::string, double> psi_master_curve(const std::vector<const RunResults*>& runs) {
  std::vector<Value> at;
  std::string seen;
  for (const RunResults* r : runs) {
    const Value x = summary_value(*r, {"wall", "psi_rise", "log10_slip_half"});
    seen += fmt::format("{}{}: {}", seen.empty() ? "" : "; ", label(*r), x.ok() ? show(x) : "n/a, not compared");
    if (x.ok()) at.push_back(x);
  }
  double worst = at.size() < 2 ? NAN : 0.0;
  for (std::size_t a = 0; a < at.size(); ++a)
    for (std::size_t b = a + 1; b < at.size(); ++b)
      worst = std::max(worst, std::abs(at[a].v - at[b].v) - 2 * std::hypot(at[a].sigma(), at[b].sigma()));
  return {seen, worst};
}

Claim chute_psi(const std::vector<RunResults>& all) {
  Claim c = claim("chute", "Ψ against v_x,w/√T_xx,w: an S-shaped master curve with a non-zero μ† plateau at low slip",
                  "every chute run with μ_pw ≥ 0.3: μ†/μ_pw ≥ 0.2 with μ† > 3σ above 0 (the shear cell's μ† "
                  "tends to 0: below 0.2 μ_pw), and an S: Ψ's steepest rise over half a decade of slip is "
                  "steep enough to take it from 0.2 to 0.8 within 1 decade (beyond 2σ), from bins below 0.2 "
                  "(beyond 2σ) at lower slips to bins above 0.8 from the rise on; and one master curve: the "
                  "log10 slips where their rises cross Ψ = 0.5 agree within 0.25 between every two runs "
                  "(beyond 2σ)");
  std::vector<bool> pass;
  const std::vector<const RunResults*> runs =
      select(c, all, "chute", [](const RunResults& x) { return x.mu_pw >= 0.3; });
  for (const RunResults* r : runs) {
    const Value m = summary_value(*r, {"wall", "mu_dagger"});
    const auto [s_seen, s_shaped] = psi_s_shape(*r);
    add(c.measured, fmt::format("{}: μ†/μ_pw = {}; {}", label(*r), show({m.v / r->mu_pw, m.err / r->mu_pw}), s_seen));
    pass.push_back(m.ok() && m.v >= kLowSlipFraction * r->mu_pw && m.v > 3 * m.err && s_shaped);
  }
  // With fewer than two rises to compare, the master curve is not judged (a run without
  // a rise already fails the S).
  if (runs.size() >= 2) {
    const auto [where, worst] = psi_master_curve(runs);
    add(c.measured, std::isfinite(worst)
                        ? fmt::format("master curve: log10 slip at Ψ = 0.5: {}; largest |Δ| − 2σ = {:.3g} decades",
                                      where, worst)
                        : fmt::format("master curve: log10 slip at Ψ = 0.5: {}; fewer than two to compare", where));
    if (std::isfinite(worst)) pass.push_back(worst <= kMasterCurveDecades);
  }
  decide(c, pass);
  return c;
}

std::string regime_of(const RunResults& r) {
  const nlohmann::json* at = summary_at(r, {"zones", "regime"});
  return at && at->is_string() ? at->get<std::string>() : "";
}

bool bottom_localised(const RunResults& r) { return r.geometry == "shear_cell" && regime_of(r) == "bottom_localised"; }

// Whether bin i's T(y,z)/<T(z)> is measured: finite, with an error below 1. A bin of a
// bumpy wall holds mostly glued grains, which carry volume but no moments, so its few
// free grains' T can have an error of 10^3 (a bin at the loaded top of the first quick
// shear cell at V~ = 0.5: mobile mass 1.5e-4 of its volume 4.85, T 5.8e-4 +- 1.3e3); such a bin
// says nothing of the sidewalls' heating.
bool measured_ratio(const ProfileYZ& p, std::size_t i) {
  return std::isfinite(p.t_over_mean[i]) && std::isfinite(p.t_over_mean_err[i]) && p.t_over_mean_err[i] < 1.0;
}

// Mean T(y,z)/<T(z)> of the (y, z) bins nearest a sidewall whose ratio is measured, over z
// in [lo, hi]; its error scaled for bins that share grains in z as mean_over's is.
Value wall_temperature_ratio(const RunResults& r, double lo, double hi) {
  const ProfileYZ& p = r.yz;
  std::vector<double> rows(p.z);
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  const double c = kernel_c(rows);
  double y_max = 0;
  for (double y : p.y) y_max = std::max(y_max, std::abs(y));
  double s = 0, e2 = 0;
  int n = 0;
  for (std::size_t i = 0; i < p.y.size(); ++i) {
    if (std::abs(p.y[i]) < y_max - 1e-9 || p.z[i] < lo || p.z[i] > hi || !measured_ratio(p, i)) continue;
    s += p.t_over_mean[i];
    e2 += p.t_over_mean_err[i] * p.t_over_mean_err[i];
    ++n;
  }
  if (n == 0) return {};
  return {s / n, std::sqrt(c * e2) / n};
}

// The paper (§4): "In the lowest part of the shear zone (for shear-driven flows) and in the
// flow zone (for gravity-driven flows) this quantity is greatest at the sidewalls ... It
// corresponds to the part of the vertical profile of the temperature for which the
// temperature increases." So the shear cell's hot region is E from its bottom up to T's
// peak, not all of E (until 2026-12-25 all of E, where the upper part, above the peak,
// pulled the ratio below 1).
std::optional<Span> heated_zone(const RunResults& r) {
  if (r.geometry == "chute") return zone_span(r, "B");
  const auto e = zone_span(r, "E");
  if (!e) return std::nullopt;
  const std::size_t peak = index_of_max(r.z.z, r.z.t, e->first, e->second);  // as κ_E's fit takes it
  if (peak == r.z.z.size() || r.z.z[peak] <= e->first) return std::nullopt;
  return Span{e->first, r.z.z[peak]};
}

Claim sidewall_heat(const std::vector<RunResults>& all) {
  Claim c = claim("both", "Sidewalls are a heat source in the flowing / shear zone and a sink in the creep zone",
                  "chute runs with μ_pw > 0 and bottom-localised shear cells: T(y,z)/⟨T(z)⟩ in the bins next to the "
                  "sidewalls is > 1 in the flow zone (chute: B; shear cell: from E's bottom up to T's peak, where T "
                  "rises) and < 1 in the creep zone (D; F); a run without those zones counts against");
  std::vector<bool> pass;
  const auto keep = [](const RunResults& r) { return r.mu_pw > 0 && (r.geometry == "chute" || bottom_localised(r)); };
  for (const char* geometry : {"chute", "shear_cell"}) {
    for (const RunResults* r : select(c, all, geometry, keep)) {
      const auto flow = heated_zone(*r);
      const auto creep = zone_span(*r, r->geometry == "chute" ? "D" : "F");
      if (!flow || !creep) {
        add(c.measured, label(*r) + (r->geometry == "chute" ? ": zones B/D not found"
                                                             : ": no E/F limit, or T peaks in the wall's bins"));
        pass.push_back(false);
        continue;
      }
      const Value hot = wall_temperature_ratio(*r, flow->first, flow->second);
      const Value cold = wall_temperature_ratio(*r, creep->first, creep->second);
      add(c.measured, fmt::format("{}: flow zone {}, creep zone {}", label(*r), show(hot), show(cold)));
      pass.push_back(hot.ok() && cold.ok() && hot.v > 1 && cold.v < 1);
    }
  }
  decide(c, pass);
  return c;
}

Claim shear_regime(const std::vector<RunResults>& all, const char* statement, const char* rule, const char* regime,
                   const std::function<bool(const RunResults&)>& applies) {
  Claim c = claim("shear cell", statement, rule);
  std::vector<bool> pass;
  for (const RunResults* r : select(c, all, "shear_cell", applies)) {
    const std::string got = regime_of(*r);
    add(c.measured, fmt::format("{}: {}", label(*r), got.empty() ? "no regime" : got));
    pass.push_back(got == regime);
  }
  decide(c, pass);
  return c;
}

// The light-top regimes in the order the paper gives them as μ_pw rises at low M̃: top
// localisation (low μ_pw), a central plug (intermediate), bottom localisation (high); -1
// for none of them.
int light_top_rank(const std::string& regime) {
  if (regime == "top_localised") return 0;
  if (regime == "central_plug") return 1;
  if (regime == "bottom_localised") return 2;
  return -1;
}

// At each M̃ < 1 and Ṽ with runs at two or more μ_pw, `passes` judges the regimes in the
// order of μ_pw (their ranks above); the paper gives the order of the regimes, not where
// along μ_pw they change, so the rules ask for the order.
Claim light_top_order(const std::vector<RunResults>& all, const char* statement, const char* rule,
                      const std::function<bool(const std::vector<int>&)>& passes) {
  Claim c = claim("shear cell", statement, rule);
  std::vector<bool> pass;
  const auto light = [](const RunResults& r) { return r.mass_tilde < 1; };
  for (const auto& [key, group] : group_by(select(c, all, "shear_cell", light), &RunResults::mass_tilde,
                                           &RunResults::velocity_tilde, &RunResults::mu_pw)) {
    if (group.size() < 2) {  // named, so that no run drops out unseen
      add(c.measured, label(*group.front()) + ": the only μ_pw at its M̃ and Ṽ, no order");
      continue;
    }
    std::vector<int> ranks;
    std::string list;
    for (const RunResults* r : group) {
      const std::string got = regime_of(*r);
      ranks.push_back(light_top_rank(got));
      add(list, fmt::format("μ_pw={:g}: {}", r->mu_pw, got.empty() ? "no regime" : got));
    }
    const auto [m, v] = key;
    add(c.measured, !shown_speed(v) ? fmt::format("M̃={:g}: {}", m, list) : fmt::format("M̃={:g}, Ṽ={:g}: {}", m, v, list));
    pass.push_back(passes(ranks));
  }
  if (pass.empty()) add(c.measured, "no M̃ < 1 with runs at two or more μ_pw");
  decide(c, pass);
  return c;
}

// Ranks that never step back (no regime of a lower μ_pw after one of a higher).
bool in_order(const std::vector<int>& ranks) {
  return std::all_of(ranks.begin(), ranks.end(), [](int k) { return k >= 0; }) &&
         std::is_sorted(ranks.begin(), ranks.end());
}

Claim shear_top_localised(const std::vector<RunResults>& all) {
  return light_top_order(all, "Top localisation for low M̃ and low μ_pw",
                         "at each M̃ < 1 and Ṽ with ≥ 2 μ_pw: the lowest μ_pw is top-localised, and the regimes never step "
                         "back along μ_pw (top, central plug, bottom)",
                         [](const std::vector<int>& k) { return in_order(k) && k.front() == 0; });
}

Claim shear_central_plug(const std::vector<RunResults>& all) {
  return light_top_order(all, "A central plug for low M̃ and intermediate μ_pw",
                         "at each M̃ < 1 and Ṽ with ≥ 2 μ_pw: a run with a central plug lies between a top-localised run "
                         "(lower μ_pw) and a bottom-localised one (higher), and the regimes never step back",
                         [](const std::vector<int>& k) {
                           return in_order(k) && k.front() == 0 && k.back() == 2 &&
                                  std::find(k.begin(), k.end(), 1) != k.end();
                         });
}

// "A few tens of grain sizes" (paper §3, against "a few grain sizes" in the chute): at
// least 10, where the chute's rule ends (it was 5 until 2026-12-25, inside the chute's range).
constexpr double kShearCreepMin = 10.0;

Claim shear_creep_length(const std::vector<RunResults>& all) {
  Claim c = claim("shear cell", "Creep lengths of a few tens of ⟨d⟩, growing as μ_pw falls",
                  "bottom-localised runs: the F-zone length |ℓ_F| ≥ 10⟨d⟩ (the chute's rule ends at 10), and at "
                  "each M̃ and Ṽ with ≥ 2 μ_pw, |ℓ_F| falls as μ_pw rises (no step up beyond 2σ, ends apart by > 2σ)");
  std::vector<bool> pass;
  // Series along μ_pw at one M̃ and one wall speed (two speeds, or two seeds at one μ_pw,
  // are no series in μ_pw).
  for (const auto& [key, group] : group_by(select(c, all, "shear_cell", bottom_localised), &RunResults::mass_tilde,
                                           &RunResults::velocity_tilde, &RunResults::mu_pw)) {
    std::vector<Value> lengths;
    for (const RunResults* r : group) {
      // The fit's length is signed (v ∝ exp(z/ℓ): negative where v falls away from the
      // moving bottom); the claim is about its size.
      Value l = summary_value(*r, {"zones", "F", "fit", "length"});
      l.v = std::abs(l.v);
      lengths.push_back(l);
      add(c.measured, fmt::format("{}: ℓ_F = {}", label(*r), show(lengths.back())));
      pass.push_back(lengths.back().ok() && lengths.back().v >= kShearCreepMin);
    }
    if (group.front()->mu_pw != group.back()->mu_pw) pass.push_back(monotone(lengths, -1));
  }
  decide(c, pass);
  return c;
}

Claim shear_temperature_peak(const std::vector<RunResults>& all) {
  Claim c = claim("shear cell", "T peaks a few layers above the moving bottom and plateaus in the creep zone",
                  "bottom-localised runs: the largest T lies 0.5–8⟨d⟩ above the moving bottom (the profile's lower "
                  "edge), and over zone F's dense bins (φ ≥ 0.3) T varies by less than a factor 2 (no E/F limit: "
                  "against)");
  std::vector<bool> pass;
  for (const RunResults* r : select(c, all, "shear_cell", bottom_localised)) {
    const auto e = zone_span(*r, "E");
    const auto f = zone_span(*r, "F");
    if (!e || !f) {  // no plateau in F to check: against the claim, as for l_F and kappa_E
      add(c.measured, label(*r) + ": no E/F limit");
      pass.push_back(false);
      continue;
    }
    const std::size_t peak = index_of_max(r->z.z, r->z.t, -INFINITY, INFINITY);
    if (peak == r->z.z.size()) {
      add(c.measured, label(*r) + ": no T profile");
      pass.push_back(false);
      continue;
    }
    double t_lo = INFINITY, t_hi = 0;
    // F's grains: the nearly empty bins at the top wall (φ ~ 0.01, the gap at its bumps)
    // hold a few grains' fluctuations, not the creep zone's temperature.
    for (std::size_t i = 0; i < r->z.z.size(); ++i) {
      const bool dense = i >= r->z.phi.size() || r->z.phi[i] >= kDensePhi;
      if (dense && r->z.z[i] >= f->first && r->z.z[i] <= f->second)
        t_lo = std::min(t_lo, r->z.t[i]), t_hi = std::max(t_hi, r->z.t[i]);
    }
    // Measured from the moving bottom (the profile's lower edge), the wall the paper's peak
    // sits next to; E itself starts above the bins that move with the wall.
    const Value bottom = summary_value(*r, {"zones", "bottom"});
    const double height = r->z.z[peak] - (bottom.ok() ? bottom.v : e->first);
    add(c.measured, fmt::format("{}: peak {:.2g}⟨d⟩ above the bottom, T_max/T_min in F = {:.3g}", label(*r), height,
                                t_hi / t_lo));
    // No dense bin in F leaves nothing to judge the plateau by: against.
    pass.push_back(height >= 0.5 && height <= 8 && std::isfinite(t_lo) && t_lo > 0 && t_hi < 2 * t_lo);
  }
  decide(c, pass);
  return c;
}

Claim shear_kappa(const std::vector<RunResults>& all) {
  Claim c = claim("shear cell", "κ reaches only ≈ 5/4 in the shear zone",
                  "bottom-localised runs: the shear-band fit has |κ − 1.25| ≤ max(0.3, 2σ), with σ ≤ 0.3");
  std::vector<bool> pass;
  for (const RunResults* r : select(c, all, "shear_cell", bottom_localised)) {
    const Value k = summary_value(*r, {"kappa", "shear_band", "kappa"});
    add(c.measured, fmt::format("{}: κ_E = {}", label(*r), show(k)));
    pass.push_back(kappa_near(k, 1.25, 0.3));
  }
  decide(c, pass);
  return c;
}

bool summary_flag(const RunResults& r, std::initializer_list<const char*> keys) {
  const nlohmann::json* at = summary_at(r, keys);
  return at && at->is_boolean() && at->get<bool>();
}

// The paper: "tends towards zero at low v/√T for shear-driven flows (when shear is localized
// at the bottom)". μ† is the analysis' weighted mean of μ_τ,x over the wall bins with
// |slip| < 0.1 (until 2026-12-25 the rule took every regime, the signed slip, and a plain
// mean of the bins).
Claim shear_psi(const std::vector<RunResults>& all) {
  Claim c = claim("shear cell", "Ψ ≈ μ_τ,x/μ_pw tends to 0 at low slip",
                  "bottom-localised shear-cell runs with μ_pw > 0: μ†/μ_pw < 0.2, μ† the weighted mean of μ_τ,x over "
                  "the wall bins with |slip| < 0.1; a run with fewer than 3 such bins is named and not counted");
  std::vector<bool> pass;
  const auto keep = [](const RunResults& x) { return x.mu_pw > 0 && bottom_localised(x); };
  for (const RunResults* r : select(c, all, "shear_cell", keep)) {
    const Value m = summary_value(*r, {"wall", "mu_dagger"});
    if (!m.ok() || !summary_flag(*r, {"wall", "mu_dagger", "threshold_reached"})) {
      add(c.measured, label(*r) + ": fewer than 3 wall bins with |slip| < 0.1, not counted");
      continue;
    }
    add(c.measured, fmt::format("{}: μ†/μ_pw = {}", label(*r), show({m.v / r->mu_pw, m.err / r->mu_pw})));
    pass.push_back(m.v < kLowSlipFraction * r->mu_pw);
  }
  decide(c, pass);
  return c;
}

// The paper (§5): "when the shear is localized at the top of the cell, μ_τ ≈ μ_pw in the
// plug-flow region and then decrease in the shear band". The plug's middle half (its edges
// lean towards the band), against the band. A central plug is not what it says.
Claim shear_mu_plug(const std::vector<RunResults>& all) {
  Claim c = claim("shear cell", "μ_τ ≈ μ_pw in a plug, lower in the shear band",
                  "top-localised shear-cell runs with μ_pw > 0: μ_τ over the plug's middle half is ≥ 0.7 μ_pw, and "
                  "μ_τ over the top band lies below that by more than 2σ");
  std::vector<bool> pass;
  const auto keep = [](const RunResults& x) { return x.mu_pw > 0 && regime_of(x) == "top_localised"; };
  for (const RunResults* r : select(c, all, "shear_cell", keep)) {
    const auto plug = zone_span(*r, "plug");
    if (!plug) {
      add(c.measured, label(*r) + ": no plug limits");
      pass.push_back(false);
      continue;
    }
    const double quarter = 0.25 * (plug->second - plug->first);
    const Value in_plug =
        mean_over(r->wall.z, r->wall.mu_tau, r->wall.mu_tau_err, plug->first + quarter, plug->second - quarter, 1.0);
    const auto band = zone_span(*r, "top_band");
    const Value in_band = band ? mean_over(r->wall.z, r->wall.mu_tau, r->wall.mu_tau_err, band->first, band->second, 1.0)
                               : Value{};
    add(c.measured, fmt::format("{}: μ_τ/μ_pw in the plug {}, in the top band {}", label(*r),
                                show({in_plug.v / r->mu_pw, in_plug.err / r->mu_pw}),
                                show({in_band.v / r->mu_pw, in_band.err / r->mu_pw})));
    pass.push_back(in_plug.ok() && in_band.ok() && in_plug.v >= 0.7 * r->mu_pw &&
                   in_plug.v - in_band.v > 2 * std::hypot(in_plug.sigma(), in_band.sigma()));
  }
  decide(c, pass);
  return c;
}

// The v_x/V profiles of two runs on their common bins: the largest |u_a - u_b| - 2 sigma.
double profile_mismatch(const RunResults& a, const RunResults& b) {
  double worst = 0;
  for (std::size_t i = 0; i < a.z.z.size(); ++i)
    for (std::size_t k = 0; k < b.z.z.size(); ++k) {
      if (std::abs(a.z.z[i] - b.z.z[k]) > 1e-9) continue;
      const double ua = a.z.vx[i] / a.velocity_tilde, ub = b.z.vx[k] / b.velocity_tilde;
      const double sigma = std::hypot(a.z.vx_err[i] / a.velocity_tilde, b.z.vx_err[k] / b.velocity_tilde);
      if (std::isfinite(ua) && std::isfinite(ub)) worst = std::max(worst, std::abs(ua - ub) - 2 * (std::isfinite(sigma) ? sigma : 0));
    }
  return worst;
}

Claim shear_collapse(const std::vector<RunResults>& all) {
  Claim c = claim("shear cell", "Velocity profiles scaled by V collapse",
                  "at each (M̃, μ_pw) with runs at ≥ 2 wall speeds Ṽ: on their common bins |v_x/V − v_x'/V'| − 2σ ≤ "
                  "0.05 against the lowest Ṽ's run");
  std::vector<bool> pass;
  const auto moving = [](const RunResults& x) { return x.velocity_tilde > 0; };
  for (const auto& [key, group] : group_by(select(c, all, "shear_cell", moving), &RunResults::mass_tilde,
                                           &RunResults::mu_pw, &RunResults::velocity_tilde)) {
    if (group.front()->velocity_tilde == group.back()->velocity_tilde) continue;
    for (std::size_t k = 1; k < group.size(); ++k) {
      if (group[k]->velocity_tilde == group.front()->velocity_tilde) continue;
      const double worst = profile_mismatch(*group.front(), *group[k]);
      add(c.measured, fmt::format("{}: Ṽ {:g} against {:g}: largest |Δ(v_x/V)| − 2σ = {:.3g}", label(*group[k]),
                                  group[k]->velocity_tilde, group.front()->velocity_tilde, worst));
      pass.push_back(worst <= 0.05);
    }
  }
  if (pass.empty()) add(c.measured, "no M̃, μ_pw with runs at two or more Ṽ");
  decide(c, pass);
  return c;
}

}  // namespace

std::vector<Claim> evaluate_paper_claims(const std::vector<RunResults>& runs) {
  std::vector<Claim> out{chute_localised(runs),     chute_whole_height(runs),   chute_thickness_theta(runs),
                         chute_thickness_mu(runs),  chute_creep_length(runs),   chute_transverse(runs),
                         chute_temperature_rises(runs), chute_kappa(runs),      chute_mu_surface(runs),
                         chute_mu_creep(runs),     chute_psi(runs)};
  out.push_back(shear_collapse(runs));
  out.push_back(shear_regime(runs, "Bottom localisation for high M̃ and/or high μ_pw",
                             "every shear-cell run with M̃ ≥ 1 or μ_pw ≥ 0.5 is bottom-localised", "bottom_localised",
                             [](const RunResults& r) { return r.mass_tilde >= 1 || r.mu_pw >= 0.5; }));
  out.push_back(shear_top_localised(runs));
  out.push_back(shear_central_plug(runs));
  out.push_back(shear_creep_length(runs));
  out.push_back(shear_temperature_peak(runs));
  out.push_back(shear_kappa(runs));
  out.push_back(shear_mu_plug(runs));
  out.push_back(shear_psi(runs));
  out.push_back(sidewall_heat(runs));
  return out;
}

}  // namespace granflow
