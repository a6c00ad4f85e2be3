#include "granflow/reproduce/paper_claims.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include <fmt/format.h>

#include "granflow/core/error.hpp"
#include "granflow/io/profile_csv.hpp"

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
};

std::string show(const Value& x) {
  if (!x.ok()) return "n/a";
  return std::isfinite(x.err) ? fmt::format("{:.3g} ± {:.2g}", x.v, x.err) : fmt::format("{:.3g}", x.v);
}

std::string label(const RunResults& r) {
  if (r.geometry == "chute") return fmt::format("θ={:g}°, μ_pw={:g}", r.theta_deg, r.mu_pw);
  return fmt::format("M̃={:g}, μ_pw={:g}", r.mass_tilde, r.mu_pw);
}

// The runs of one geometry that pass `keep`. The claims are about steady flows, so a run
// averaged without an SFD state is left out unless `with_unsteady`.
Runs select(const std::vector<RunResults>& all, const std::string& geometry,
            const std::function<bool(const RunResults&)>& keep = {}, bool with_unsteady = false) {
  Runs out;
  for (const RunResults& r : all)
    if (r.geometry == geometry && (!keep || keep(r)) && (with_unsteady || !r.unsteady)) out.push_back(&r);
  return out;
}

Value summary_value(const RunResults& r, std::initializer_list<const char*> keys) {
  const nlohmann::json* at = &r.summary;
  for (const char* key : keys) {
    if (!at->is_object() || !at->contains(key)) return {};
    at = &(*at)[key];
  }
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

// Mean of a column over the bins with z in [lo, hi], with the error of a mean of
// independent bins (sqrt(sum err^2) / n).
Value mean_over(const std::vector<double>& z, const std::vector<double>& v, const std::vector<double>& err, double lo,
                double hi) {
  double s = 0, e2 = 0;
  int n = 0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    if (z[i] < lo || z[i] > hi || !std::isfinite(v[i])) continue;
    s += v[i];
    e2 += std::isfinite(err[i]) ? err[i] * err[i] : 0.0;
    ++n;
  }
  if (n == 0) return {};
  return {s / n, std::sqrt(e2) / n};
}

double max_of(const std::vector<double>& v) {
  double m = -INFINITY;
  for (double x : v)
    if (std::isfinite(x)) m = std::max(m, x);
  return m;
}

// Chute: <v_x> of the first 2 <d> of dense material above the base, over the largest <v_x>.
Value base_over_surface(const RunResults& r) {
  const ProfileZ& p = r.z;
  double z0 = NAN;
  for (std::size_t i = 0; i < p.z.size(); ++i) {
    if (p.phi[i] > 0.3) {
      z0 = p.z[i];
      break;
    }
  }
  const double top = max_of(p.vx);
  if (!std::isfinite(z0) || !(top > 0)) return {};
  const Value base = mean_over(p.z, p.vx, p.vx_err, z0, z0 + 2.0);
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
  for (const RunResults* r : select(all, "chute", [](const RunResults& x) { return x.mu_pw > 0; })) {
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
  for (const RunResults* r : select(all, "chute", frictionless, true)) {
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
  const auto sigma = [](const Value& a, const Value& b) {
    return std::sqrt((std::isfinite(a.err) ? a.err * a.err : 0) + (std::isfinite(b.err) ? b.err * b.err : 0));
  };
  for (std::size_t k = 0; k + 1 < v.size(); ++k) {
    if (!v[k].ok() || !v[k + 1].ok()) return false;
    if (sign * (v[k + 1].v - v[k].v) < -2 * sigma(v[k], v[k + 1])) return false;
  }
  return sign * (v.back().v - v.front().v) > 2 * sigma(v.front(), v.back());
}

// Groups runs by one parameter and orders each group by another.
std::map<double, std::vector<const RunResults*>> group_by(const Runs& runs, double RunResults::*key,
                                                          double RunResults::*order) {
  std::map<double, std::vector<const RunResults*>> g;
  for (const RunResults* r : runs) g[r->*key].push_back(r);
  // Ties (two runs at one value, e.g. two seeds) are taken in the order of their names, so
  // a verdict never depends on the order the runs were listed in.
  for (auto& [k, list] : g)
    std::sort(list.begin(), list.end(), [&](const RunResults* a, const RunResults* b) {
      return a->*order != b->*order ? a->*order < b->*order : a->name < b->name;
    });
  return g;
}

Claim trend_claim(const std::vector<RunResults>& all, const char* statement, const char* rule, double RunResults::*fixed,
                  double RunResults::*varied, const char* varied_name, int sign,
                  const std::function<bool(const RunResults&)>& keep) {
  Claim c = claim("chute", statement, rule);
  std::vector<bool> pass;
  for (const auto& [value, group] : group_by(select(all, "chute", keep), fixed, varied)) {
    if (group.size() < 2) continue;
    std::vector<Value> thickness;
    std::string list;
    for (const RunResults* r : group) {
      thickness.push_back(summary_value(*r, {"zones", "B", "thickness"}));
      add(list, fmt::format("{}={:g}: {}", varied_name, r->*varied, show(thickness.back())));
    }
    add(c.measured, fmt::format("[{}] h_B: {}", label(*group.front()), list));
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
  for (const auto& [theta, group] : group_by(select(all, "chute", [](const RunResults& r) { return r.mu_pw > 0; }),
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

// Largest |v_x(y,z)/<v_x(z)> - 1| over the (y, z) bins with z in [lo, hi].
double transverse_spread(const ProfileYZ& p, const std::vector<double>& ratio, double lo, double hi) {
  double m = 0;
  for (std::size_t i = 0; i < p.z.size(); ++i)
    if (p.z[i] >= lo && p.z[i] <= hi && std::isfinite(ratio[i])) m = std::max(m, std::abs(ratio[i] - 1));
  return m;
}

using Span = std::pair<double, double>;

// Applies `check` to every chute run with mu_pw > 0 that has zones B and D; a run without
// them fails the claim. `check` adds its numbers to c.measured and returns the run's pass.
void check_chutes_with_zones(const std::vector<RunResults>& all, Claim& c, std::vector<bool>& pass,
                             const std::function<bool(const RunResults&, Span b, Span d)>& check) {
  for (const RunResults* r : select(all, "chute", [](const RunResults& x) { return x.mu_pw > 0; })) {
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
                  "in every chute run with μ_pw > 0: the largest |v_x(y,z)/⟨v_x(z)⟩ − 1| in zone D lies in "
                  "[0.1, 0.5] and exceeds the one in the upper half of zone B");
  std::vector<bool> pass;
  check_chutes_with_zones(all, c, pass, [&](const RunResults& r, Span b, Span d) {
    const double in_d = transverse_spread(r.yz, r.yz.vx_over_mean, d.first, d.second);
    const double top = transverse_spread(r.yz, r.yz.vx_over_mean, 0.5 * (b.first + b.second), b.second);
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
    Value prev = mean_over(p.z, p.t, p.t_err, d.first, d.first + 1);
    for (double z = d.first + 1; z + 1 <= b.second + 1e-9; z += 1) {
      const Value next = mean_over(p.z, p.t, p.t_err, z, z + 1);
      if (prev.ok() && next.ok()) up += next.v > prev.v ? 1 : 0, ++steps;
      prev = next;
    }
    const Value t_d = mean_over(p.z, p.t, p.t_err, d.first, d.second);
    const Value t_b = mean_over(p.z, p.t, p.t_err, b.second - 1, b.second);
    add(c.measured, fmt::format("{}: rises in {}/{} steps, T(top of B)/T(D) = {:.3g}", label(r), up, steps, t_b.v / t_d.v));
    return steps > 0 && up >= 0.8 * steps && t_b.v > t_d.v;
  });
  decide(c, pass);
  return c;
}

Claim chute_kappa(const std::vector<RunResults>& all) {
  Claim c = claim("chute", "T ∝ γ̇^κ with κ ≈ 1 in the creep zone and ≈ 2 in the flow zone",
                  "every chute run with μ_pw > 0: |κ_D − 1| ≤ max(0.35, 2σ) and |κ_B − 2| ≤ max(0.5, 2σ)");
  std::vector<bool> pass;
  for (const RunResults* r : select(all, "chute", [](const RunResults& x) { return x.mu_pw > 0; })) {
    const Value kd = summary_value(*r, {"kappa", "creep", "kappa"});
    const Value kb = summary_value(*r, {"kappa", "flow", "kappa"});
    add(c.measured, fmt::format("{}: κ_D = {}, κ_B = {}", label(*r), show(kd), show(kb)));
    const auto near = [](const Value& k, double target, double tol) {
      return k.ok() && std::abs(k.v - target) <= std::max(tol, 2 * (std::isfinite(k.err) ? k.err : 0));
    };
    pass.push_back(near(kd, 1.0, 0.35) && near(kb, 2.0, 0.5));
  }
  decide(c, pass);
  return c;
}

Claim chute_mu_surface(const std::vector<RunResults>& all) {
  Claim c = claim("chute", "μ_τ ≈ μ_pw near the free surface",
                  "every chute run with μ_pw > 0: μ_τ averaged over the top 2⟨d⟩ of zone B is ≥ 0.7 μ_pw");
  std::vector<bool> pass;
  for (const RunResults* r : select(all, "chute", [](const RunResults& x) { return x.mu_pw > 0; })) {
    const auto b = zone_span(*r, "B");
    if (!b) {
      add(c.measured, label(*r) + ": zone B not found");
      pass.push_back(false);
      continue;
    }
    const Value mu = mean_over(r->wall.z, r->wall.mu_tau, r->wall.mu_tau_err, b->second - 2, b->second);
    add(c.measured, fmt::format("{}: μ_τ/μ_pw = {}", label(*r), show({mu.v / r->mu_pw, mu.err / r->mu_pw})));
    pass.push_back(mu.ok() && mu.v >= 0.7 * r->mu_pw);
  }
  decide(c, pass);
  return c;
}

Claim chute_mu_dagger(const std::vector<RunResults>& all) {
  Claim c = claim("chute", "μ_τ weakens to a constant ≈ 0.17 in the creep zone, independent of μ_pw",
                  "every chute run with μ_pw ≥ 0.3: |μ† − 0.17| ≤ max(0.05, 2σ), μ† = μ_τ,x at vanishing slip");
  std::vector<bool> pass;
  for (const RunResults* r : select(all, "chute", [](const RunResults& x) { return x.mu_pw >= 0.3; })) {
    const Value m = summary_value(*r, {"wall", "mu_dagger"});
    // Not part of the rule (fixed before any sweep ran), shown beside it: μ_τ over zone D
    // itself. The slip < slip_max bins of μ† can lie below zone D, in a quasi-static base
    // whose sidewall friction is not mobilised.
    std::string in_d;
    if (const auto d = zone_span(*r, "D"))
      in_d = fmt::format(" (μ_τ over zone D: {})", show(mean_over(r->wall.z, r->wall.mu_tau, r->wall.mu_tau_err,
                                                                   d->first, d->second)));
    add(c.measured, fmt::format("{}: μ† = {}{}", label(*r), show(m), in_d));
    pass.push_back(m.ok() && std::abs(m.v - 0.17) <= std::max(0.05, 2 * (std::isfinite(m.err) ? m.err : 0)));
  }
  decide(c, pass);
  return c;
}

// Spearman rank correlation of two equally long columns (finite pairs only).
double rank_correlation(std::vector<double> a, std::vector<double> b) {
  std::vector<std::pair<double, double>> xy;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::isfinite(a[i]) && std::isfinite(b[i])) xy.emplace_back(a[i], b[i]);
  const std::size_t n = xy.size();
  if (n < 3) return NAN;
  const auto ranks = [&](bool first) {
    std::vector<std::size_t> idx(n);
    for (std::size_t i = 0; i < n; ++i) idx[i] = i;
    std::sort(idx.begin(), idx.end(), [&](std::size_t i, std::size_t j) {
      return first ? xy[i].first < xy[j].first : xy[i].second < xy[j].second;
    });
    std::vector<double> r(n);
    for (std::size_t k = 0; k < n; ++k) r[idx[k]] = static_cast<double>(k);
    return r;
  };
  const std::vector<double> ra = ranks(true), rb = ranks(false);
  double d2 = 0;
  for (std::size_t i = 0; i < n; ++i) d2 += (ra[i] - rb[i]) * (ra[i] - rb[i]);
  const double nn = static_cast<double>(n);
  return 1.0 - 6.0 * d2 / (nn * (nn * nn - 1.0));
}

// Spearman correlation of Psi with the slip, from <run>/profiles/psi_z.csv (NaN without it).
double psi_slip_correlation(const RunResults& r) {
  try {
    const CsvTable t = read_csv_table(r.dir / "profiles" / "psi_z.csv");
    return rank_correlation(t.numbers("slip"), t.numbers("psi"));
  } catch (const InputError&) {
    return NAN;
  }
}

Claim chute_psi(const std::vector<RunResults>& all) {
  Claim c = claim("chute", "Ψ against v_x,w/√T_xx,w: an S-shaped master curve with a non-zero μ† plateau at low slip",
                  "every chute run with μ_pw ≥ 0.3: μ† > 3σ above 0 and Ψ rises with the slip (rank correlation > 0.5)");
  std::vector<bool> pass;
  for (const RunResults* r : select(all, "chute", [](const RunResults& x) { return x.mu_pw >= 0.3; })) {
    const Value m = summary_value(*r, {"wall", "mu_dagger"});
    const double rho = psi_slip_correlation(*r);
    add(c.measured, fmt::format("{}: μ† = {}, rank corr(Ψ, slip) = {:.2f}", label(*r), show(m), rho));
    pass.push_back(m.ok() && m.v > 3 * m.err && rho > 0.5);
  }
  decide(c, pass);
  return c;
}

std::string regime_of(const RunResults& r) {
  const auto& z = r.summary.contains("zones") ? r.summary["zones"] : nlohmann::json();
  return z.is_object() && z.contains("regime") && z["regime"].is_string() ? z["regime"].get<std::string>() : "";
}

bool bottom_localised(const RunResults& r) { return r.geometry == "shear_cell" && regime_of(r) == "bottom_localised"; }

// Mean T(y,z)/<T(z)> of the (y, z) bins nearest a sidewall, over z in [lo, hi].
Value wall_temperature_ratio(const RunResults& r, double lo, double hi) {
  const ProfileYZ& p = r.yz;
  double y_max = 0;
  for (double y : p.y) y_max = std::max(y_max, std::abs(y));
  double s = 0, e2 = 0;
  int n = 0;
  for (std::size_t i = 0; i < p.y.size(); ++i) {
    if (std::abs(p.y[i]) < y_max - 1e-9 || p.z[i] < lo || p.z[i] > hi || !std::isfinite(p.t_over_mean[i])) continue;
    s += p.t_over_mean[i];
    e2 += std::isfinite(p.t_over_mean_err[i]) ? p.t_over_mean_err[i] * p.t_over_mean_err[i] : 0;
    ++n;
  }
  if (n == 0) return {};
  return {s / n, std::sqrt(e2) / n};
}

Claim sidewall_heat(const std::vector<RunResults>& all) {
  Claim c = claim("both", "Sidewalls are a heat source in the flowing / shear zone and a sink in the creep zone",
                  "runs with μ_pw > 0 and both zones found (a bottom-localised shear cell without them counts "
                  "against): T(y,z)/⟨T(z)⟩ in the bins next to the sidewalls is > 1 in the flow zone (B; shear cell "
                  "E) and < 1 in the creep zone (D; shear cell F)");
  std::vector<bool> pass;
  for (const RunResults& r : all) {
    if (r.mu_pw <= 0 || r.unsteady) continue;  // a claim about steady flows (see select())
    const bool chute = r.geometry == "chute";
    const auto flow = zone_span(r, chute ? "B" : "E");
    const auto creep = zone_span(r, chute ? "D" : "F");
    if (!flow || !creep) {
      // A chute without both zones flows over its whole height, and a shear cell that is not
      // bottom-localised has no E and F: the claim is not about them. A bottom-localised cell
      // without an E/F limit counts against it, as in the creep-length and kappa claims.
      if (!chute && bottom_localised(r)) {
        add(c.measured, label(r) + ": no E/F limit");
        pass.push_back(false);
      }
      continue;
    }
    const Value hot = wall_temperature_ratio(r, flow->first, flow->second);
    const Value cold = wall_temperature_ratio(r, creep->first, creep->second);
    add(c.measured, fmt::format("{}: flow zone {}, creep zone {}", label(r), show(hot), show(cold)));
    pass.push_back(hot.ok() && cold.ok() && hot.v > 1 && cold.v < 1);
  }
  decide(c, pass);
  return c;
}

Claim shear_regime(const std::vector<RunResults>& all, const char* statement, const char* rule, const char* regime,
                   const std::function<bool(const RunResults&)>& applies) {
  Claim c = claim("shear cell", statement, rule);
  std::vector<bool> pass;
  for (const RunResults* r : select(all, "shear_cell", applies)) {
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

// At each M̃ < 1 with runs at two or more μ_pw, `passes` judges the regimes in the order of
// μ_pw (their ranks above); the paper gives the order of the regimes, not where along μ_pw
// they change, so the rules ask for the order.
Claim light_top_order(const std::vector<RunResults>& all, const char* statement, const char* rule,
                      const std::function<bool(const std::vector<int>&)>& passes) {
  Claim c = claim("shear cell", statement, rule);
  std::vector<bool> pass;
  const auto light = [](const RunResults& r) { return r.mass_tilde < 1; };
  for (const auto& [m, group] : group_by(select(all, "shear_cell", light), &RunResults::mass_tilde, &RunResults::mu_pw)) {
    if (group.size() < 2) continue;
    std::vector<int> ranks;
    std::string list;
    for (const RunResults* r : group) {
      const std::string got = regime_of(*r);
      ranks.push_back(light_top_rank(got));
      add(list, fmt::format("μ_pw={:g}: {}", r->mu_pw, got.empty() ? "no regime" : got));
    }
    add(c.measured, fmt::format("M̃={:g}: {}", m, list));
    pass.push_back(passes(ranks));
  }
  if (pass.empty()) c.measured = "no M̃ < 1 with runs at two or more μ_pw";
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
                         "at each M̃ < 1 with ≥ 2 μ_pw: the lowest μ_pw is top-localised, and the regimes never step "
                         "back along μ_pw (top, central plug, bottom)",
                         [](const std::vector<int>& k) { return in_order(k) && k.front() == 0; });
}

Claim shear_central_plug(const std::vector<RunResults>& all) {
  return light_top_order(all, "A central plug for low M̃ and intermediate μ_pw",
                         "at each M̃ < 1 with ≥ 2 μ_pw: a run with a central plug lies between a top-localised run "
                         "(lower μ_pw) and a bottom-localised one (higher), and the regimes never step back",
                         [](const std::vector<int>& k) {
                           return in_order(k) && k.front() == 0 && k.back() == 2 &&
                                  std::find(k.begin(), k.end(), 1) != k.end();
                         });
}

Claim shear_creep_length(const std::vector<RunResults>& all) {
  Claim c = claim("shear cell", "Creep lengths of a few tens of ⟨d⟩, growing as μ_pw falls",
                  "bottom-localised runs: the F-zone length |ℓ_F| ≥ 5⟨d⟩ and, at one M̃, |ℓ_F| does not rise with "
                  "μ_pw (no step up beyond 2σ)");
  std::vector<bool> pass;
  for (const auto& [m, group] : group_by(select(all, "shear_cell", bottom_localised),
                                         &RunResults::mass_tilde, &RunResults::mu_pw)) {
    std::vector<Value> lengths;
    for (const RunResults* r : group) {
      // The fit's length is signed (v ∝ exp(z/ℓ): negative where v falls away from the
      // moving bottom); the claim is about its size.
      Value l = summary_value(*r, {"zones", "F", "fit", "length"});
      l.v = std::abs(l.v);
      lengths.push_back(l);
      add(c.measured, fmt::format("{}: ℓ_F = {}", label(*r), show(lengths.back())));
      pass.push_back(lengths.back().ok() && lengths.back().v >= 5);
    }
    for (std::size_t k = 0; k + 1 < lengths.size(); ++k)
      pass.push_back(lengths[k].ok() && lengths[k + 1].ok() &&
                     lengths[k + 1].v - lengths[k].v <= 2 * std::hypot(lengths[k].err, lengths[k + 1].err));
  }
  decide(c, pass);
  return c;
}

Claim shear_temperature_peak(const std::vector<RunResults>& all) {
  Claim c = claim("shear cell", "T peaks a few layers above the moving bottom and plateaus in the creep zone",
                  "bottom-localised runs: the largest T lies 0.5–8⟨d⟩ above the moving bottom (the profile's lower "
                  "edge), and over zone F T varies by less than a factor 2 (no E/F limit: against)");
  std::vector<bool> pass;
  for (const RunResults* r : select(all, "shear_cell", bottom_localised)) {
    const auto e = zone_span(*r, "E");
    const auto f = zone_span(*r, "F");
    if (!e || !f) {  // no plateau in F to check: against the claim, as for l_F and kappa_E
      add(c.measured, label(*r) + ": no E/F limit");
      pass.push_back(false);
      continue;
    }
    std::size_t peak = 0;
    double t_lo = INFINITY, t_hi = 0;
    for (std::size_t i = 0; i < r->z.z.size(); ++i) {
      if (r->z.t[i] > r->z.t[peak]) peak = i;
      if (r->z.z[i] >= f->first && r->z.z[i] <= f->second) t_lo = std::min(t_lo, r->z.t[i]), t_hi = std::max(t_hi, r->z.t[i]);
    }
    // Measured from the moving bottom (the profile's lower edge), the wall the paper's peak
    // sits next to; E itself starts above the bins that move with the wall.
    const Value bottom = summary_value(*r, {"zones", "bottom"});
    const double height = r->z.z[peak] - (bottom.ok() ? bottom.v : e->first);
    add(c.measured, fmt::format("{}: peak {:.2g}⟨d⟩ above the bottom, T_max/T_min in F = {:.3g}", label(*r), height,
                                t_hi / t_lo));
    pass.push_back(height >= 0.5 && height <= 8 && t_hi < 2 * t_lo);
  }
  decide(c, pass);
  return c;
}

Claim shear_kappa(const std::vector<RunResults>& all) {
  Claim c = claim("shear cell", "κ reaches only ≈ 5/4 in the shear zone",
                  "bottom-localised runs: the shear-band fit has |κ − 1.25| ≤ max(0.3, 2σ)");
  std::vector<bool> pass;
  for (const RunResults* r : select(all, "shear_cell", bottom_localised)) {
    const Value k = summary_value(*r, {"kappa", "shear_band", "kappa"});
    add(c.measured, fmt::format("{}: κ_E = {}", label(*r), show(k)));
    pass.push_back(k.ok() && std::abs(k.v - 1.25) <= std::max(0.3, 2 * (std::isfinite(k.err) ? k.err : 0)));
  }
  decide(c, pass);
  return c;
}

Claim shear_psi(const std::vector<RunResults>& all) {
  Claim c = claim("shear cell", "Ψ ≈ μ_τ,x/μ_pw tends to 0 at low slip",
                  "every shear-cell run with μ_pw > 0: μ_τ,x/μ_pw averaged over the wall bins of lowest slip "
                  "(slip < 0.1) is below 0.2");
  std::vector<bool> pass;
  for (const RunResults* r : select(all, "shear_cell", [](const RunResults& x) { return x.mu_pw > 0; })) {
    double s = 0;
    int n = 0;
    for (std::size_t i = 0; i < r->wall.slip.size(); ++i)
      if (r->wall.slip[i] < 0.1 && std::isfinite(r->wall.mu_tau_x[i])) s += r->wall.mu_tau_x[i], ++n;
    if (n == 0) {
      add(c.measured, label(*r) + ": no wall bin with slip < 0.1");
      pass.push_back(false);
      continue;
    }
    add(c.measured, fmt::format("{}: μ_τ,x/μ_pw = {:.3g} over {} bins", label(*r), s / n / r->mu_pw, n));
    pass.push_back(s / n / r->mu_pw < 0.2);
  }
  decide(c, pass);
  return c;
}

}  // namespace

std::vector<Claim> evaluate_paper_claims(const std::vector<RunResults>& runs) {
  std::vector<Claim> out{chute_localised(runs),     chute_whole_height(runs),   chute_thickness_theta(runs),
                         chute_thickness_mu(runs),  chute_creep_length(runs),   chute_transverse(runs),
                         chute_temperature_rises(runs), chute_kappa(runs),      chute_mu_surface(runs),
                         chute_mu_dagger(runs),     chute_psi(runs)};
  out.push_back(shear_regime(runs, "Bottom localisation for high M̃ and/or high μ_pw",
                             "every shear-cell run with M̃ ≥ 1 or μ_pw ≥ 0.5 is bottom-localised", "bottom_localised",
                             [](const RunResults& r) { return r.mass_tilde >= 1 || r.mu_pw >= 0.5; }));
  out.push_back(shear_top_localised(runs));
  out.push_back(shear_central_plug(runs));
  out.push_back(shear_creep_length(runs));
  out.push_back(shear_temperature_peak(runs));
  out.push_back(shear_kappa(runs));
  out.push_back(shear_psi(runs));
  out.push_back(sidewall_heat(runs));
  return out;
}

}  // namespace granflow
