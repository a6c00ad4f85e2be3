#include "granflow/reproduce/report_md.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace granflow {

namespace {

namespace fs = std::filesystem;

std::string state_text(const JobResult& j) {
  if (j.state_before == JobState::finished) return "finished earlier (skipped)";
  if (j.status != 0) return fmt::format("FAILED (exit {})", j.status);
  if (!j.invoked) return j.state_before == JobState::resumable ? "unfinished (a checkpoint; not run now)" : "not run";
  return j.state_before == JobState::resumable ? "resumed and finished" : "ran";
}

// Table cells must not break the row: '|' is escaped (GitHub Markdown), newlines become spaces.
std::string cell(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '|') out += '\\';
    out += c == '\n' ? ' ' : c;
  }
  return out;
}

void header(std::string& out, const ReportInput& in) {
  out += fmt::format("# granflow reproduce — {} sweep\n\n", in.mode);
  out += fmt::format("Made by `{}` on {}. Paper: Richard, Artoni, Valance & Delannay, confined granular flows "
                     "(shared/seed/); claims as restated in SPEC.md §6.\n\n",
                     in.command, in.date);
  if (in.mode == "quick") {
    out += "Quick mode applies these reductions to the paper's parameters (every other key as in the paper's "
           "config, examples/paper/):\n\nChute runs:\n```toml\n" +
           in.quick_chute_overlay + "```\nShear-cell runs:\n```toml\n" + in.quick_shear_overlay + "```\n\n";
    for (const auto& [run, overlay] : in.quick_run_overlays)
      out += fmt::format("And over those, run {} alone:\n```toml\n{}```\n\n", run, overlay);
  }
}

// summary.json's averaging_stationarity, or nullptr.
const nlohmann::json* stationarity_of(const RunResults& r) {
  const auto it = r.summary.find("averaging_stationarity");
  return it != r.summary.end() && it->is_object() ? &*it : nullptr;
}

// The analysis judged the averaging window (its verdict is a boolean; not: no thermo.csv).
bool judged(const nlohmann::json& s) { return s.contains("stationary") && s["stationary"].is_boolean(); }

// The analysis judged the averaging window and found it drifting.
bool not_stationary(const RunResults& r) {
  const nlohmann::json* s = stationarity_of(r);
  return s && judged(*s) && !(*s)["stationary"].get<bool>();
}

// averaging_stationarity as a cell: "yes", or the signal that varied most beyond the SFD
// tolerance, or why it is not known.
std::string stationarity_text(const RunResults& r) {
  const nlohmann::json* found = stationarity_of(r);
  if (!found) return "—";
  const nlohmann::json& s = *found;
  if (!judged(s)) return s.contains("reason") && s["reason"].is_string() ? s["reason"].get<std::string>() : "—";
  if (s["stationary"].get<bool>()) return "yes";
  std::string worst;
  double largest = -1;
  if (s.contains("signals") && s["signals"].is_object())
    for (const auto& [name, d] : s["signals"].items()) {
      if (!d.is_object() || !d.contains("spread") || !d.contains("change") || !d["spread"].is_number() ||
          !d["change"].is_number())
        continue;  // a NaN is written as null
      const double spread = d["spread"].get<double>(), change = d["change"].get<double>();
      if (d.value("stationary", true) || std::max(spread, change) <= largest) continue;
      largest = std::max(spread, change);
      worst = fmt::format("{}: a quarter {:.0f} % from the mean, change {:.0f} %", name, 100 * spread, 100 * change);
    }
  return "no (" + worst + ")";
}

void runs_table(std::string& out, const ReportInput& in) {
  out += "## Runs\n\n| run | parameters | state | wall time (s; of the invocation that finished it) | SFD at t | samples "
         "| steady over the averaging |\n|---|---|---|---|---|---|---|\n";
  for (const JobResult& j : in.jobs) {
    const RunResults* r = nullptr;
    for (const RunResults& x : in.results)
      if (x.name == j.name) r = &x;
    std::string params = "—", sfd = "—", samples = "—", steady = "—";
    if (r != nullptr) {
      params = r->geometry == "chute" ? fmt::format("chute θ = {:g}°, μ_pw = {:g}", r->theta_deg, r->mu_pw)
                                      : fmt::format("shear cell M̃ = {:g}, Ṽ = {:g}, μ_pw = {:g}", r->mass_tilde,
                                                    r->velocity_tilde, r->mu_pw);
      sfd = r->sfd_reached ? fmt::format("{:.4g}", r->sfd_time)
            : r->unsteady  ? fmt::format("not reached; unsteady average from t = {:.4g}", r->averaging_start)
                           : "not reached";
      samples = fmt::format("{:g}", r->samples);
      steady = stationarity_text(*r);
    }
    out += fmt::format("| {} | {} | {} | {:.0f} | {} | {} | {} |\n", j.name, params, state_text(j), j.seconds, sfd,
                       samples, cell(steady));
  }
  double total = 0;
  for (const JobResult& j : in.jobs) total += j.seconds;
  out += fmt::format("\nSum of those wall times: {:.0f} s", total);
  if (in.sweep_seconds > 0) out += fmt::format("; this invocation ran for {:.0f} s", in.sweep_seconds);
  out += ".\n";
  for (const std::string& m : in.missing) out += fmt::format("\nNo results: {}\n", m);
  out += "\n";
}

void claims_table(std::string& out, const ReportInput& in) {
  int agree = 0, disagree = 0, none = 0;
  for (const Claim& c : in.claims) {
    agree += c.verdict == Verdict::agree;
    disagree += c.verdict == Verdict::disagree;
    none += c.verdict == Verdict::not_measured;
  }
  out += fmt::format("## The paper's claims\n\n{} agree, {} disagree, {} not measured. The rule of each verdict was "
                     "fixed before the runs, or corrected later where it misread the paper, with the verdicts before "
                     "and after (docs/reproduce.md, \"Rules corrected\"); a disagreement is reported as measured, not "
                     "tuned away.\n\n| geometry | the paper found | granflow measured | rule | verdict |\n|---|---|---|---|---|\n",
                     agree, disagree, none);
  std::vector<std::string> drifting;
  for (const RunResults& r : in.results)
    if (!r.unsteady && not_stationary(r)) drifting.push_back(r.name);
  if (!drifting.empty())
    out.insert(out.rfind("| geometry |"),
               fmt::format("Reached SFD but did not stay steady over the averaging (its signals varied beyond the "
                           "SFD tolerance; the profiles average over states; the runs table says how): {}.\n\n",
                           fmt::join(drifting, ", ")));
  for (const Claim& c : in.claims)
    out += fmt::format("| {} | {} | {} | {} | **{}** |\n", c.geometry, cell(c.statement), cell(c.measured), cell(c.rule),
                       to_string(c.verdict));
  out += "\n";
}

void figures(std::string& out, const ReportInput& in, const fs::path& report_dir) {
  out += "## Figures\n\n";
  for (const SweepFigure& f : in.sweep->figures) {
    out += fmt::format("### {}\n\n{} Runs: {}.\n\n", f.name, f.caption, fmt::join(f.runs, ", "));
    if (std::find(in.failed_figures.begin(), in.failed_figures.end(), f.name) != in.failed_figures.end()) {
      // an older drawing may still lie there: not linked, it would stand for runs it did not see
      out += fmt::format("(no figure: its plot failed, see figures/{}.log)\n\n", f.name);
      continue;
    }
    const fs::path dir = report_dir / "figures" / f.name;
    bool any = false;
    for (const std::string& file : in.figure_files) {
      if (!fs::exists(dir / file)) continue;
      out += fmt::format("![{} {}](figures/{}/{})\n", f.name, file, f.name, file);
      any = true;
    }
    out += any ? "\n" : "(no figure: its runs have no results)\n\n";
  }
}

}  // namespace

std::string render_report(const ReportInput& in, const fs::path& report_dir) {
  std::string out;
  header(out, in);
  claims_table(out, in);
  runs_table(out, in);
  figures(out, in, report_dir);
  return out;
}

}  // namespace granflow
