#include "granflow/analysis/compare_runs.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "granflow/core/error.hpp"
#include "granflow/io/profile_csv.hpp"

namespace granflow {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kSameZ = 1e-6;  // <d>: bins of the same grid differ in z by round-off only

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  return 0.5 * (*std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid)) + upper);
}

double number_or_nan(const nlohmann::json& j) { return j.is_number() ? j.get<double>() : kNaN; }

// {"value": x, "err": e, …}, either possibly null: a quantity with an uncertainty (μ†
// also says how it was estimated, beside its value).
bool is_quantity(const nlohmann::json& j) { return j.is_object() && j.contains("value") && j.contains("err"); }

// Every quantity under `j`, keyed by its dotted path, keys in alphabetical order
// (nlohmann::json keeps an object's keys sorted).
void collect_quantities(const nlohmann::json& j, const std::string& path,
                        std::vector<std::pair<std::string, const nlohmann::json*>>& out) {
  if (is_quantity(j)) {
    out.emplace_back(path, &j);
    return;
  }
  if (!j.is_object()) return;
  for (const auto& [key, value] : j.items()) collect_quantities(value, path.empty() ? key : path + "." + key, out);
}

std::string scalar_text(const nlohmann::json& j) { return j.is_string() ? j.get<std::string>() : j.dump(); }

// Keys of summary.json's "run" that are what the run measured, not how it was set up.
bool is_outcome(const std::string& key) {
  for (const char* k : {"sfd_reached", "sfd_time", "averaging_start", "averaging_end", "samples", "unsteady"})
    if (key == k) return true;
  return false;
}

// The number with its uncertainty, as "x ± e" (or "—" for a quantity not determined).
std::string with_err(double x, double e) {
  if (!std::isfinite(x)) return "—";
  if (!std::isfinite(e)) return fmt::format("{:.4g} ± —", x);  // the error was not determined
  if (e == 0.0) return fmt::format("{:.4g}", x);
  return fmt::format("{:.4g} ± {:.2g}", x, e);
}

std::vector<bool> inside(const ProfileZ& p, const CompareRules& rules, bool moving) {
  std::vector<bool> keep(p.z.size());
  for (std::size_t k = 0; k < p.z.size(); ++k)
    keep[k] = p.phi[k] > rules.min_phi && (!moving || std::abs(p.vx[k]) > rules.min_vx);
  return keep;
}

}  // namespace

ProfileAgreement profile_agreement(const std::string& column, const ProfileColumn& a, const ProfileColumn& b) {
  ProfileAgreement r;
  r.column = column;
  std::vector<double> rel;
  double chi2 = 0.0;
  std::size_t chi2_bins = 0;
  std::size_t ka = 0;
  for (std::size_t kb = 0; kb < b.z.size(); ++kb) {
    while (ka < a.z.size() && a.z[ka] < b.z[kb] - kSameZ) ++ka;
    if (ka == a.z.size()) break;
    if (std::abs(a.z[ka] - b.z[kb]) > kSameZ || !a.keep[ka] || !b.keep[kb]) continue;
    if (!std::isfinite(a.value[ka]) || !std::isfinite(b.value[kb]) || a.value[ka] == 0.0) continue;  // no ratio
    const double d = b.value[kb] - a.value[ka];
    const double x = std::abs(d) / std::abs(a.value[ka]);
    rel.push_back(x);
    if (!(x <= r.max_rel)) {  // also replaces the first NaN
      r.max_rel = x;
      r.max_rel_z = b.z[kb];
    }
    const double var = a.err[ka] * a.err[ka] + b.err[kb] * b.err[kb];
    if (var > 0.0) {
      chi2 += d * d / var;
      ++chi2_bins;
    }
  }
  r.bins = rel.size();
  r.median_rel = median(rel);
  r.chi2_bins = chi2_bins;
  if (chi2_bins > 0) r.chi2_per_bin = chi2 / static_cast<double>(chi2_bins);
  return r;
}

std::vector<DifferingParameter> differing_parameters(const nlohmann::json& summary_a, const nlohmann::json& summary_b) {
  std::vector<DifferingParameter> out;
  const auto ra = summary_a.find("run");
  const auto rb = summary_b.find("run");
  if (ra == summary_a.end() || rb == summary_b.end() || !ra->is_object() || !rb->is_object()) return out;
  for (const auto& [key, va] : ra->items()) {
    if (va.is_object() || va.is_array() || is_outcome(key)) continue;  // the force sums are outcomes too
    const auto vb = rb->find(key);
    const std::string b = vb == rb->end() ? "(absent)" : scalar_text(*vb);
    if (vb == rb->end() || *vb != va) out.push_back({key, scalar_text(va), b});
  }
  for (const auto& [key, vb] : rb->items())
    if (!vb.is_object() && !vb.is_array() && !is_outcome(key) && !ra->contains(key))
      out.push_back({key, "(absent)", scalar_text(vb)});
  return out;
}

RunOutcome run_outcome(const nlohmann::json& summary) {
  RunOutcome o;
  const auto number = [&](const char* key) {
    const auto it = summary.find(key);
    return it == summary.end() ? kNaN : number_or_nan(*it);
  };
  o.sfd_time = number("sfd_time");
  o.averaging_start = number("averaging_start");
  o.averaging_end = number("averaging_end");
  o.samples = number("samples");
  const auto u = summary.find("unsteady");
  o.unsteady = u != summary.end() && u->is_boolean() && u->get<bool>();
  return o;
}

std::vector<ComparedValue> compared_values(const nlohmann::json& summary_a, const nlohmann::json& summary_b) {
  using Quantities = std::vector<std::pair<std::string, const nlohmann::json*>>;
  const auto quantities = [](const nlohmann::json& summary) {
    Quantities q;
    // "run" repeats the bookkeeping of the top level and holds no quantity with an error
    for (const auto& [key, value] : summary.items())
      if (key != "run") collect_quantities(value, key, q);
    return q;
  };
  const Quantities qa = quantities(summary_a), qb = quantities(summary_b);
  std::vector<ComparedValue> out;
  for (const auto& [key, ja] : qa) {
    const auto it = std::find_if(qb.begin(), qb.end(), [&](const auto& q) { return q.first == key; });
    if (it == qb.end()) continue;
    const nlohmann::json& jb = *it->second;
    out.push_back({key, number_or_nan((*ja)["value"]), number_or_nan((*ja)["err"]), number_or_nan(jb["value"]),
                   number_or_nan(jb["err"])});
  }
  return out;
}

RunComparison compare_result_dirs(const std::filesystem::path& a, const std::filesystem::path& b,
                                  const CompareRules& rules) {
  RunComparison c{a, b, rules, {}, {}, {}, {}, {}};
  const nlohmann::json sa = read_measure_json(a / "summary.json");
  const nlohmann::json sb = read_measure_json(b / "summary.json");
  const auto width = [](const nlohmann::json& s, const std::filesystem::path& dir) {
    const double w = number_or_nan(s.value("bin_width", nlohmann::json()));
    if (!(w > 0.0))
      throw InputError((dir / "summary.json").string() + ": bin_width",
                       "missing or not a positive number (granflow analyze writes it from measure.json)");
    return w;
  };
  const double wa = width(sa, a), wb = width(sb, b);
  if (!(std::abs(wa - wb) <= kSameZ))
    throw InputError((b / "summary.json").string() + ": bin_width",
                     fmt::format("{} here against {} in {}: profiles of different bins cannot be compared bin by bin",
                                 wb, wa, (a / "summary.json").string()));
  const ProfileZ pa = read_profile_z(a / "profiles" / "profile_z.csv");
  const ProfileZ pb = read_profile_z(b / "profiles" / "profile_z.csv");
  const std::vector<bool> dense_a = inside(pa, rules, false), dense_b = inside(pb, rules, false);
  const std::vector<bool> moving_a = inside(pa, rules, true), moving_b = inside(pb, rules, true);
  c.profiles.push_back(profile_agreement("vx", {pa.z, pa.vx, pa.vx_err, moving_a}, {pb.z, pb.vx, pb.vx_err, moving_b}));
  c.profiles.push_back(profile_agreement("T", {pa.z, pa.t, pa.t_err, dense_a}, {pb.z, pb.t, pb.t_err, dense_b}));
  c.profiles.push_back(profile_agreement("phi", {pa.z, pa.phi, pa.phi_err, dense_a}, {pb.z, pb.phi, pb.phi_err, dense_b}));
  c.outcome_a = run_outcome(sa);
  c.outcome_b = run_outcome(sb);
  c.parameters = differing_parameters(sa, sb);
  c.values = compared_values(sa, sb);
  return c;
}

std::string format_comparison(const RunComparison& c) {
  std::string s = "# granflow compare\n\n";
  const auto run_line = [](const char* name, const std::filesystem::path& dir, const RunOutcome& o) {
    return fmt::format("- {}: `{}`: {}, averaged over t = {:.4g} to {:.4g} ({} samples)\n", name, dir.string(),
                       o.unsteady ? "no SFD state (unsteady)" : fmt::format("SFD at t = {:.4g}", o.sfd_time),
                       o.averaging_start, o.averaging_end, o.samples);
  };
  s += run_line("A", c.a, c.outcome_a) + run_line("B", c.b, c.outcome_b) + "\n";
  s += "## Run parameters that differ\n\n";
  if (c.parameters.empty()) s += "None.\n";
  else {
    s += "| parameter | A | B |\n|---|---|---|\n";
    for (const DifferingParameter& p : c.parameters) s += fmt::format("| {} | {} | {} |\n", p.key, p.a, p.b);
  }
  s += fmt::format(
      "\n## Profiles\n\nBins of profile_z.csv at the same z in both runs, with φ > {} in both (and for v_x, "
      "|v_x| > {} in both). χ² per bin is the mean of (B − A)² / (σ_A² + σ_B²): about 1 when the two agree "
      "within their error bars.\n\n",
      c.rules.min_phi, c.rules.min_vx);
  s += "| profile | bins | median \\|B − A\\| / \\|A\\| | largest (at z) | χ² per bin |\n|---|---|---|---|---|\n";
  for (const ProfileAgreement& p : c.profiles) {
    if (p.bins == 0) {
      s += fmt::format("| {} | 0 | — | — | — |\n", p.column);
      continue;
    }
    const std::string chi2 =
        p.chi2_bins > 0 ? fmt::format("{:.3g} (over {} bins)", p.chi2_per_bin, p.chi2_bins) : std::string("—");
    s += fmt::format("| {} | {} | {:.3g} | {:.3g} (z = {:.3f}) | {} |\n", p.column, p.bins, p.median_rel, p.max_rel,
                     p.max_rel_z, chi2);
  }
  s += "\n## Analysis results (summary.json)\n\n| quantity | A | B | B − A | \\|B − A\\| / σ |\n|---|---|---|---|---|\n";
  for (const ComparedValue& v : c.values) {
    const double d = v.b - v.a;
    const double sigma = std::hypot(v.a_err, v.b_err);  // NaN when either is not determined
    const std::string in_sigma = std::isfinite(d) && sigma > 0.0 ? fmt::format("{:.1f}", std::abs(d) / sigma) : "—";
    const std::string diff = std::isfinite(d) ? fmt::format("{:.3g}", d) : "—";
    s += fmt::format("| {} | {} | {} | {} | {} |\n", v.key, with_err(v.a, v.a_err), with_err(v.b, v.b_err), diff,
                     in_sigma);
  }
  return s;
}

}  // namespace granflow
