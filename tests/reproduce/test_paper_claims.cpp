// The verdicts of the paper's claims on synthetic runs whose answer is known: each rule
// says agree on data made to satisfy it and disagree on data made to break it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <utility>
#include <vector>

#include "granflow/io/profile_csv.hpp"
#include "granflow/analysis/psi_rise.hpp"
#include "granflow/analysis/summary_json.hpp"
#include "granflow/reproduce/paper_claims.hpp"
#include "../support/psi_test_curve.hpp"

namespace granflow {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json value(double v, double err) { return {{"value", v}, {"err", err}}; }
json zone(double lo, double hi) { return {{"bottom", value(lo, 0.1)}, {"top", value(hi, 0.1)}, {"thickness", value(hi - lo, 0.2)}}; }

// A chute flowing in its top (B: 20–30) over an exponential creep zone (D: 0.5–15).
RunResults chute(double theta, double mu_pw, double thickness_b, double mu_dagger, double base_speed) {
  RunResults r;
  r.name = "t" + std::to_string(theta) + "_m" + std::to_string(mu_pw);
  r.geometry = "chute";
  r.theta_deg = theta;
  r.mu_pw = mu_pw;
  r.sfd_reached = true;
  for (double z = 0.25; z < 30; z += 0.5) {
    r.z.z.push_back(z);
    r.z.phi.push_back(0.58);
    r.z.phi_err.push_back(0.01);
    r.z.vx.push_back(base_speed + 5.0 * std::exp((z - 30.0) / 2.0));
    r.z.vx_err.push_back(1e-4);
    r.z.t.push_back(0.01 * std::exp(z / 5.0));
    r.z.t_err.push_back(1e-5);
    r.wall.z.push_back(z);
    r.wall.mu_tau.push_back(z > 25 ? 0.95 * mu_pw : mu_dagger);
    r.wall.mu_tau_err.push_back(0.01);
  }
  r.summary["zones"] = {{"B", zone(30.0 - thickness_b, 30.0)}, {"D", zone(0.5, 15.0)}};
  r.summary["zones"]["D"]["fit"] = {{"length", value(2.0, 0.1)}};
  r.summary["kappa"] = {{"creep", {{"kappa", value(1.1, 0.1)}}}, {"flow", {{"kappa", value(1.9, 0.1)}}}};
  r.summary["wall"] = {{"mu_dagger", value(mu_dagger, 0.01)}};
  return r;
}

const Claim& find(const std::vector<Claim>& claims, const std::string& start) {
  for (const Claim& c : claims)
    if (c.statement.rfind(start, 0) == 0) return c;
  throw std::runtime_error("no claim " + start);
}

TEST(PaperClaims, LocalisationAgreesForACreepingBaseAndNotForASlidingOne) {
  EXPECT_EQ(find(evaluate_paper_claims({chute(40, 0.5, 10, 0.17, 1e-3)}), "Flow localised").verdict, Verdict::agree);
  EXPECT_EQ(find(evaluate_paper_claims({chute(40, 0.5, 10, 0.17, 2.0)}), "Flow localised").verdict, Verdict::disagree);
  EXPECT_EQ(find(evaluate_paper_claims({chute(40, 0.0, 10, 0.17, 2.0)}), "Whole-height").verdict, Verdict::agree);
  // base/max = 0.06 / 4.47 = 1.3 %: the base shears (a Bagnold profile 57 <d> deep gives
  // 2.6 % over its first 2 <d>), not localised
  EXPECT_EQ(find(evaluate_paper_claims({chute(40, 0.0, 10, 0.17, 0.06)}), "Whole-height").verdict, Verdict::agree);
  EXPECT_EQ(find(evaluate_paper_claims({chute(40, 0.5, 10, 0.17, 0.06)}), "Flow localised").verdict,
            Verdict::disagree);
  // 0.04 / 4.45 = 0.9 %: localised
  EXPECT_EQ(find(evaluate_paper_claims({chute(40, 0.0, 10, 0.17, 0.04)}), "Whole-height").verdict,
            Verdict::disagree);
  EXPECT_EQ(find(evaluate_paper_claims({chute(40, 0.5, 10, 0.17, 0.04)}), "Flow localised").verdict, Verdict::agree);
  EXPECT_EQ(find(evaluate_paper_claims({chute(40, 0.0, 10, 0.17, 1e-3)}), "Whole-height").verdict,
            Verdict::disagree);
}

// Claims about steady flows leave an unsteady run out; whole-height flow at mu_pw = 0 (a
// chute that never settles) takes it, and says it was unsteady.
TEST(PaperClaims, UnsteadyRunsOnlyCountForWholeHeightFlow) {
  RunResults sliding = chute(40, 0.5, 10, 0.17, 2.0);
  sliding.unsteady = true;
  sliding.sfd_reached = false;
  EXPECT_EQ(find(evaluate_paper_claims({sliding}), "Flow localised").verdict, Verdict::not_measured);
  EXPECT_EQ(find(evaluate_paper_claims({sliding}), "Sidewalls are a heat source").verdict, Verdict::not_measured);
  RunResults frictionless = chute(40, 0.0, 10, 0.17, 2.0);
  frictionless.unsteady = true;
  frictionless.sfd_reached = false;
  const Claim whole = find(evaluate_paper_claims({frictionless}), "Whole-height");  // a copy: the vector is a temporary
  EXPECT_EQ(whole.verdict, Verdict::agree);
  EXPECT_NE(whole.measured.find("unsteady"), std::string::npos) << whole.measured;
}

TEST(PaperClaims, FlowThicknessTrendWithTheta) {
  const auto rising = evaluate_paper_claims({chute(30, 0.5, 6, 0.17, 0), chute(40, 0.5, 9, 0.17, 0), chute(50, 0.5, 13, 0.17, 0)});
  EXPECT_EQ(find(rising, "Flow-zone (B) thickness grows").verdict, Verdict::agree);
  const auto falling = evaluate_paper_claims({chute(30, 0.5, 13, 0.17, 0), chute(40, 0.5, 9, 0.17, 0), chute(50, 0.5, 6, 0.17, 0)});
  EXPECT_EQ(find(falling, "Flow-zone (B) thickness grows").verdict, Verdict::disagree);
  // Within the errors: neither end apart by 2 sigma, so not a rise.
  const auto flat = evaluate_paper_claims({chute(30, 0.5, 9, 0.17, 0), chute(50, 0.5, 9.2, 0.17, 0)});
  EXPECT_EQ(find(flat, "Flow-zone (B) thickness grows").verdict, Verdict::disagree);
}

// The paper's 0.17 is μ_τ itself over the creep zone, not μ† (μ_τ,x at vanishing slip):
// μ_τ = 0.17 over D with μ† = 0.05 agrees (it disagreed when the rule read μ†), and two
// values at one θ apart by more than 0.05 are not independent of μ_pw.
TEST(PaperClaims, MuTauOverTheCreepZoneNearPoint17) {
  RunResults run = chute(40, 0.5, 9, 0.17, 0);
  run.summary["wall"]["mu_dagger"] = value(0.05, 0.005);
  const Claim near = find(evaluate_paper_claims({run}), "μ_τ weakens");
  EXPECT_EQ(near.verdict, Verdict::agree) << near.measured;
  EXPECT_NE(near.measured.find("μ_τ over zone D = 0.17"), std::string::npos) << near.measured;
  EXPECT_EQ(find(evaluate_paper_claims({chute(40, 0.5, 9, 0.30, 0)}), "μ_τ weakens").verdict, Verdict::disagree);
  // 0.14 and 0.20 are each within 0.05 of 0.17, but 0.06 apart.
  EXPECT_EQ(find(evaluate_paper_claims({chute(40, 0.3, 10, 0.14, 0), chute(40, 0.5, 9, 0.20, 0)}), "μ_τ weakens").verdict,
            Verdict::disagree);
  EXPECT_EQ(find(evaluate_paper_claims({chute(40, 0.3, 10, 0.16, 0), chute(40, 0.5, 9, 0.19, 0)}), "μ_τ weakens").verdict,
            Verdict::agree);
}

// The chute's μ† plateau must stand apart from the shear cell's "tends to 0" (< 0.2 μ_pw):
// μ† = 0.05 ± 0.005 at μ_pw = 0.5 is 10σ above 0 but no plateau of the chute's kind.
TEST(PaperClaims, ChutePlateauIsNotTheShearCellsZero) {
  RunResults run = chute(40, 0.5, 9, 0.17, 0);
  run.summary["wall"]["psi_rise"] = {{"slope_per_decade", value(1.59, 0.13)},
                                     {"decades_20_80", value(0.38, 0.03)},
                                     {"bins_below_0.2", 49},
                                     {"bins_above_0.8", 14}};
  run.summary["wall"]["mu_dagger"] = value(0.15, 0.005);
  EXPECT_EQ(find(evaluate_paper_claims({run}), "Ψ against").verdict, Verdict::agree);
  run.summary["wall"]["mu_dagger"] = value(0.05, 0.005);
  const Claim c = find(evaluate_paper_claims({run}), "Ψ against");
  EXPECT_EQ(c.verdict, Verdict::disagree);
  EXPECT_NE(c.measured.find("μ†/μ_pw = 0.1 "), std::string::npos) << c.measured;
}

// The S: a strong increase of Ψ over a small variation of the slip, from a low plateau to
// past 0.8. An even rise (2.4 decades from 0.2 to 0.8) is no S, nor a steep rise whose
// error reaches past a decade, nor one without either side in the data; the rank
// correlation the rule took until 2026-12-25 passed all of them.
TEST(PaperClaims, ChutePsiRisesInAnS) {
  RunResults run = chute(40, 0.5, 9, 0.17, 0);
  run.summary["wall"]["mu_dagger"] = value(0.15, 0.005);
  const auto rise = [&](double decades, double err, int below, int above) {
    run.summary["wall"]["psi_rise"] = {{"slope_per_decade", value(0.6 / decades, 0.6 / decades * err / decades)},
                                       {"decades_20_80", value(decades, err)},
                                       {"bins_below_0.2", below},
                                       {"bins_above_0.8", above}};
    return find(evaluate_paper_claims({run}), "Ψ against");
  };
  const Claim s = rise(0.4, 0.03, 49, 14);
  EXPECT_EQ(s.verdict, Verdict::agree);
  EXPECT_NE(s.measured.find("steepest rise of Ψ 1.5 ± 0.11 per decade of slip (0.2→0.8 in 0.4 ± 0.03 decades at that "
                            "slope), 49 bins below 0.2 and 14 above 0.8"),
            std::string::npos)
      << s.measured;
  EXPECT_EQ(rise(0.7, 0.1, 49, 14).verdict, Verdict::agree);
  EXPECT_EQ(rise(0.9, 0.1, 49, 14).verdict, Verdict::disagree);  // 0.9 + 2 sigma past a decade
  EXPECT_EQ(rise(2.4, 0.1, 49, 14).verdict, Verdict::disagree);
  EXPECT_EQ(rise(0.4, 0.03, 49, 0).verdict, Verdict::disagree);
  EXPECT_EQ(rise(0.4, 0.03, 0, 14).verdict, Verdict::disagree);
  run.summary["wall"].erase("psi_rise");
  const Claim none = find(evaluate_paper_claims({run}), "Ψ against");
  EXPECT_EQ(none.verdict, Verdict::disagree);
  EXPECT_NE(none.measured.find("no rise of Ψ found"), std::string::npos) << none.measured;
}

// One master curve: the runs' rises cross Ψ = 0.5 at one slip, within 0.25 decades beyond
// 2σ for every two runs; each run alone is an S.
TEST(PaperClaims, ChutePsiRisesOnOneMasterCurve) {
  const auto run = [](double theta, double half, double err) {
    RunResults r = chute(theta, 0.5, 9, 0.17, 0);
    r.summary["wall"]["mu_dagger"] = value(0.15, 0.005);
    r.summary["wall"]["psi_rise"] = {{"slope_per_decade", value(1.5, 0.1)},
                                     {"decades_20_80", value(0.4, 0.03)},
                                     {"log10_slip_half", value(half, err)},
                                     {"bins_below_0.2", 49},
                                     {"bins_above_0.8", 14}};
    return r;
  };
  const Claim together = find(evaluate_paper_claims({run(30, 0.6, 0.02), run(40, 0.7, 0.02), run(50, 0.65, 0.03)}), "Ψ against");
  EXPECT_EQ(together.verdict, Verdict::agree) << together.measured;
  EXPECT_NE(together.measured.find("largest |Δ| − 2σ = 0.0434 decades"), std::string::npos) << together.measured;
  // 0.4 decades apart, 2σ = 0.057: not one curve, though each run is an S
  EXPECT_EQ(find(evaluate_paper_claims({run(30, 0.6, 0.02), run(50, 1.0, 0.02)}), "Ψ against").verdict,
            Verdict::disagree);
  // as far apart, but the second rise placed to ± 0.1 only: within the errors
  EXPECT_EQ(find(evaluate_paper_claims({run(30, 0.6, 0.02), run(50, 1.0, 0.1)}), "Ψ against").verdict, Verdict::agree);
  // one run alone has no curve to fall on; a run whose summary has no rise position (one
  // written before it was recorded) is named and not compared
  EXPECT_EQ(find(evaluate_paper_claims({run(30, 0.6, 0.02)}), "Ψ against").verdict, Verdict::agree);
  RunResults older = run(50, 1.0, 0.02);
  older.summary["wall"]["psi_rise"].erase("log10_slip_half");
  const Claim two = find(evaluate_paper_claims({run(30, 0.6, 0.02), older}), "Ψ against");
  EXPECT_EQ(two.verdict, Verdict::agree) << two.measured;
  EXPECT_NE(two.measured.find("n/a, not compared; fewer than two to compare"), std::string::npos) << two.measured;
  const Claim three = find(evaluate_paper_claims({run(30, 0.6, 0.02), older, run(40, 1.0, 0.02)}), "Ψ against");
  EXPECT_EQ(three.verdict, Verdict::disagree) << three.measured;
  EXPECT_NE(three.measured.find("θ=50°, μ_pw=0.5: n/a, not compared"), std::string::npos) << three.measured;
}

// The analysis' own output through to the claim: the keys summary.json gets for the test
// curve (psi_test_curve.hpp) are the keys the rule reads, and it is an S.
TEST(PaperClaims, ChutePsiSFromTheAnalysisOutput) {
  std::vector<double> slip = test::psi_test_slips(), slip_err, psi, psi_err;
  for (const double s : slip) {
    slip_err.push_back(0.01 * s);
    psi.push_back(test::psi_test_curve(s));
    psi_err.push_back(0.01);
  }
  RunResults run = chute(40, 0.5, 9, 0.17, 0);
  run.summary["wall"]["mu_dagger"] = value(0.15, 0.005);
  run.summary["wall"]["psi_rise"] = to_json(steepest_psi_rise(slip, slip_err, psi, psi_err), PsiRiseRule{});
  const Claim c = find(evaluate_paper_claims({run}), "Ψ against");
  EXPECT_EQ(c.verdict, Verdict::agree) << c.measured;
  EXPECT_NE(c.measured.find("(0.2→0.8 in 0.564 ± 0.012 decades at that slope)"), std::string::npos) << c.measured;
}

TEST(PaperClaims, KappaAndSurfaceFriction) {
  const auto c = evaluate_paper_claims({chute(40, 0.5, 9, 0.17, 0)});
  EXPECT_EQ(find(c, "T ∝ γ̇^κ").verdict, Verdict::agree);
  EXPECT_EQ(find(c, "μ_τ ≈ μ_pw near").verdict, Verdict::agree);
  EXPECT_EQ(find(c, "T rises").verdict, Verdict::agree);
}

TEST(PaperClaims, NoRunsMeansNotMeasured) {
  for (const Claim& c : evaluate_paper_claims({})) EXPECT_EQ(c.verdict, Verdict::not_measured) << c.statement;
}

// A shear cell at M~ = 2, mu_pw = 0.5 whose analysis found `regime`.
RunResults shear_run(const char* regime) {
  RunResults s;
  s.name = "shear";
  s.geometry = "shear_cell";
  s.mass_tilde = 2;
  s.mu_pw = 0.5;
  s.summary["zones"] = {{"regime", regime}};
  return s;
}

TEST(PaperClaims, ShearRegimes) {
  RunResults s = shear_run("bottom_localised");
  EXPECT_EQ(find(evaluate_paper_claims({s}), "Bottom localisation").verdict, Verdict::agree);
  s.summary["zones"]["regime"] = "top_localised";
  EXPECT_EQ(find(evaluate_paper_claims({s}), "Bottom localisation").verdict, Verdict::disagree);
  EXPECT_EQ(find(evaluate_paper_claims({s}), "Top localisation").verdict, Verdict::not_measured);
}

// A light-top shear cell (M~ = 0.2) at mu_pw whose analysis found `regime`.
RunResults light_top(double mu_pw, const char* regime) {
  RunResults s = shear_run(regime);
  s.mass_tilde = 0.2;
  s.mu_pw = mu_pw;
  return s;
}

// The paper orders the light-top regimes along mu_pw (top, central plug, bottom); the rules
// ask for that order, not for fixed bounds on mu_pw.
TEST(PaperClaims, LightTopRegimesInTheirOrder) {
  const auto verdicts = [](const std::vector<RunResults>& runs) {
    const auto c = evaluate_paper_claims(runs);
    return std::pair{find(c, "Top localisation").verdict, find(c, "A central plug").verdict};
  };
  using V = Verdict;
  EXPECT_EQ(verdicts({light_top(0.1, "top_localised"), light_top(0.11, "central_plug"),
                      light_top(0.3, "bottom_localised"), light_top(0.5, "bottom_localised")}),
            std::pair(V::agree, V::agree));
  // no plug between the two: the top claim holds, the plug claim not
  EXPECT_EQ(verdicts({light_top(0.1, "top_localised"), light_top(0.3, "bottom_localised")}),
            std::pair(V::agree, V::disagree));
  // a plug below a top-localised run steps back
  EXPECT_EQ(verdicts({light_top(0.1, "central_plug"), light_top(0.2, "top_localised"),
                      light_top(0.3, "bottom_localised")}),
            std::pair(V::disagree, V::disagree));
  // a plug with no bottom-localised run above it is not "intermediate"
  EXPECT_EQ(verdicts({light_top(0.1, "top_localised"), light_top(0.2, "central_plug")}),
            std::pair(V::agree, V::disagree));
  // an undetermined regime is out of order
  EXPECT_EQ(verdicts({light_top(0.1, "top_localised"), light_top(0.2, "undetermined"),
                      light_top(0.3, "bottom_localised")}),
            std::pair(V::disagree, V::disagree));
  // one mu_pw alone says nothing about an order
  EXPECT_EQ(verdicts({light_top(0.1, "top_localised")}), std::pair(V::not_measured, V::not_measured));
  const auto alone = evaluate_paper_claims({light_top(0.1, "top_localised")});
  EXPECT_EQ(find(alone, "A central plug").measured,
            "M̃=0.2, μ_pw=0.1: the only μ_pw at its M̃ and Ṽ, no order; no M̃ < 1 with runs at two or more μ_pw");
  // the order is along μ_pw at one wall speed: a cell at Ṽ = 2 is not a third μ_pw of the
  // Ṽ = 1 series (grouped with it, its plug at 0.1 would step back below 0.2's top band)
  RunResults faster = light_top(0.1, "central_plug");
  faster.velocity_tilde = 2;
  const auto two_speeds = evaluate_paper_claims({light_top(0.2, "top_localised"), light_top(0.3, "bottom_localised"), faster});
  EXPECT_EQ(find(two_speeds, "Top localisation").verdict, V::agree) << find(two_speeds, "Top localisation").measured;
  EXPECT_EQ(find(two_speeds, "Top localisation").measured,
            "M̃=0.2: μ_pw=0.2: top_localised; μ_pw=0.3: bottom_localised; M̃=0.2, Ṽ=2, μ_pw=0.1: the only μ_pw at its "
            "M̃ and Ṽ, no order");
}

// The F-zone fit's length is negative where v_x falls away from the moving bottom: the rule
// takes its size.
TEST(PaperClaims, ShearCreepLengthBySize) {
  RunResults s = shear_run("bottom_localised");
  s.summary["zones"]["F"] = {{"fit", {{"length", value(-20.0, 0.5)}}}};
  EXPECT_EQ(find(evaluate_paper_claims({s}), "Creep lengths of a few tens").verdict, Verdict::agree);
  s.summary["zones"]["F"]["fit"]["length"] = value(-3.0, 0.1);
  EXPECT_EQ(find(evaluate_paper_claims({s}), "Creep lengths of a few tens").verdict, Verdict::disagree);
}

// A bottom-localised cell whose analysis found no E/F limit counts against every claim
// about E and F (it was skipped by the T-peak and sidewall claims while it failed the
// creep-length and kappa ones); a top-localised cell is not what those claims are about.
TEST(PaperClaims, ABottomLocalisedCellWithoutAnEFLimitCountsAgainst) {
  for (const char* statement : {"T peaks a few layers", "Sidewalls are a heat source", "Creep lengths of a few tens",
                                "κ reaches only"}) {
    const Claim c = find(evaluate_paper_claims({shear_run("bottom_localised")}), statement);
    EXPECT_EQ(c.verdict, Verdict::disagree) << statement;
    EXPECT_EQ(find(evaluate_paper_claims({shear_run("top_localised")}), statement).verdict, Verdict::not_measured)
        << statement;
  }
  EXPECT_EQ(find(evaluate_paper_claims({shear_run("bottom_localised")}), "T peaks a few layers").measured,
            "M̃=2, μ_pw=0.5: no E/F limit");
}

// A bottom-localised cell: E from 1 to 10 over F to 30, T peaking at z = 3. The sidewall
// bins are hotter than the row (1.2) from E's bottom up to the peak, colder (0.9) above it,
// and 0.8 in F; wall friction mu_x_low at every wall bin, all of |slip| < 0.1.
RunResults bottom_cell(double mu_x_low) {
  RunResults s = shear_run("bottom_localised");
  s.velocity_tilde = 1;
  s.summary["zones"]["E"] = zone(1.0, 10.0);
  s.summary["zones"]["F"] = zone(10.0, 30.0);
  s.summary["zones"]["F"]["fit"] = {{"length", value(-20.0, 0.5)}};
  s.summary["kappa"] = {{"shear_band", {{"kappa", value(1.2, 0.05)}}}};
  s.summary["wall"]["mu_dagger"] = {{"value", mu_x_low}, {"err", 0.002}, {"threshold_reached", true}};
  for (double z = 0.25; z < 30; z += 0.5) {
    s.z.z.push_back(z);
    s.z.vx.push_back(std::exp(-z / 3.0));
    s.z.vx_err.push_back(1e-4);
    s.z.t.push_back(z < 3 ? 0.1 * z : 0.3 * std::exp(-(z - 3) / 50.0));
    s.z.phi.push_back(0.58);
    for (double y : {-4.5, 0.0, 4.5}) {
      s.yz.y.push_back(y);
      s.yz.z.push_back(z);
      const bool wall = std::abs(y) > 4;
      s.yz.t_over_mean.push_back(!wall ? 1.0 : z < 3 ? 1.2 : z < 10 ? 0.9 : 0.8);
      s.yz.t_over_mean_err.push_back(0.01);
      s.yz.vx_over_mean.push_back(1.0);
      s.yz.vx_over_mean_err.push_back(0.01);
    }
    s.wall.z.push_back(z);
    s.wall.slip.push_back(0.05);
    s.wall.mu_tau_x.push_back(mu_x_low);
    s.wall.mu_tau_x_err.push_back(0.01);
    s.wall.mu_tau.push_back(0.4);
    s.wall.mu_tau_err.push_back(0.01);
  }
  return s;
}

// The paper's sidewalls heat "the lowest part of the shear zone", where T rises: E from its
// bottom up to T's peak. Over all of E (the rule until 2026-12-25) this cell read 0.97, a
// failure.
TEST(PaperClaims, SidewallHeatInTheLowestPartOfTheShearZone) {
  const Claim c = find(evaluate_paper_claims({bottom_cell(0.01)}), "Sidewalls are a heat source");
  EXPECT_EQ(c.verdict, Verdict::agree) << c.measured;
  EXPECT_NE(c.measured.find("flow zone 1.14 "), std::string::npos) << c.measured;  // four bins at 1.2, the peak's at 0.9
}

// A wall bin whose ratio is undetermined (error 1 or more: a bin of the bumpy top, mostly
// glued grains) is left out of the means, not averaged in with its error.
TEST(PaperClaims, SidewallHeatLeavesOutUndeterminedBins) {
  RunResults r = bottom_cell(0.01);
  const auto before = find(evaluate_paper_claims({r}), "Sidewalls are a heat source").measured;
  EXPECT_NE(before.find("creep zone 0.8 ± 0.001"), std::string::npos) << before;
  const auto set_bin = [&](double ratio, double err) {
    for (std::size_t i = 0; i < r.yz.z.size(); ++i)
      if (r.yz.z[i] == 29.75 && r.yz.y[i] == 4.5) {
        r.yz.t_over_mean[i] = ratio;
        r.yz.t_over_mean_err[i] = err;
      }
    return find(evaluate_paper_claims({r}), "Sidewalls are a heat source").measured;
  };
  const auto after = set_bin(1.4, 3e6);
  EXPECT_NE(after.find("creep zone 0.8 ± 0.001"), std::string::npos) << after;  // 0.807 ± 4.8e4 with it
  EXPECT_NE(set_bin(1.4, 1.0).find("creep zone 0.8 ± 0.001"), std::string::npos);  // an error of 1: out
  const auto kept = set_bin(1.4, 0.99);
  EXPECT_NE(kept.find("creep zone 0.807 ± "), std::string::npos) << kept;  // just below: in
}

// Psi tends to 0 "when shear is localized at the bottom": a top-localised cell is not what
// the claim is about, and a cell whose wall bins never reach |slip| < 0.1 is named, not
// counted (both failed before).
TEST(PaperClaims, ShearPsiOnBottomLocalisedCellsAtLowSlip) {
  EXPECT_EQ(find(evaluate_paper_claims({bottom_cell(0.02)}), "Ψ ≈ μ_τ,x/μ_pw").verdict, Verdict::agree);
  EXPECT_EQ(find(evaluate_paper_claims({bottom_cell(0.2)}), "Ψ ≈ μ_τ,x/μ_pw").verdict, Verdict::disagree);
  EXPECT_EQ(find(evaluate_paper_claims({shear_run("top_localised")}), "Ψ ≈ μ_τ,x/μ_pw").verdict, Verdict::not_measured);
  RunResults fast = bottom_cell(0.02);
  fast.summary["wall"]["mu_dagger"]["threshold_reached"] = false;
  const Claim c = find(evaluate_paper_claims({fast}), "Ψ ≈ μ_τ,x/μ_pw");
  EXPECT_EQ(c.verdict, Verdict::not_measured);
  EXPECT_NE(c.measured.find("fewer than 3 wall bins with |slip| < 0.1, not counted"), std::string::npos) << c.measured;
}

// "A few tens of grain sizes": at least 10 (8 passed the old bound of 5); and the length
// must grow as mu_pw falls, beyond the errors (a flat pair passed before).
TEST(PaperClaims, ShearCreepLengthsOfTensGrowingAsMuPwFalls) {
  const auto verdict = [](double l_low_mu, double l_high_mu) {
    RunResults a = bottom_cell(0.01), b = bottom_cell(0.01);
    a.name = "a", a.mu_pw = 0.3;
    b.name = "b", b.mu_pw = 0.5;
    a.summary["zones"]["F"]["fit"]["length"] = value(-l_low_mu, 0.5);
    b.summary["zones"]["F"]["fit"]["length"] = value(-l_high_mu, 0.5);
    return find(evaluate_paper_claims({a, b}), "Creep lengths of a few tens").verdict;
  };
  EXPECT_EQ(verdict(20, 12), Verdict::agree);
  EXPECT_EQ(verdict(12, 20), Verdict::disagree);
  EXPECT_EQ(verdict(15, 15), Verdict::disagree);
  EXPECT_EQ(verdict(9, 8), Verdict::disagree);
  // Two wall speeds at one mu_pw are no series in mu_pw.
  RunResults slow = bottom_cell(0.01), fast = bottom_cell(0.01);
  slow.name = "slow", fast.name = "fast";
  fast.velocity_tilde = 2;
  slow.summary["zones"]["F"]["fit"]["length"] = value(-12.0, 0.5);
  fast.summary["zones"]["F"]["fit"]["length"] = value(-15.0, 0.5);
  EXPECT_EQ(find(evaluate_paper_claims({slow, fast}), "Creep lengths of a few tens").verdict, Verdict::agree);
}

// A kappa fit that says nothing (0 +- 0.7) is no agreement with 5/4.
TEST(PaperClaims, UninformativeKappaDoesNotAgree) {
  RunResults s = bottom_cell(0.01);
  EXPECT_EQ(find(evaluate_paper_claims({s}), "κ reaches only").verdict, Verdict::agree);
  s.summary["kappa"]["shear_band"]["kappa"] = value(0.0, 0.7);
  EXPECT_EQ(find(evaluate_paper_claims({s}), "κ reaches only").verdict, Verdict::disagree);
}

// A plug moves with the sidewall friction fully mobilised, the band below it.
TEST(PaperClaims, FrictionMobilisedInThePlugNotInTheBand) {
  RunResults s = bottom_cell(0.01);
  s.summary["zones"] = {{"regime", "top_localised"}, {"plug", zone(0.0, 24.0)}, {"top_band", zone(24.0, 30.0)}};
  for (std::size_t k = 0; k < s.wall.z.size(); ++k) s.wall.mu_tau[k] = s.wall.z[k] < 24 ? 0.5 : 0.3;
  EXPECT_NE(find(evaluate_paper_claims({s}), "μ_τ ≈ μ_pw in a plug").measured.find("in the plug 1 ± "), std::string::npos);
  EXPECT_EQ(find(evaluate_paper_claims({s}), "μ_τ ≈ μ_pw in a plug").verdict, Verdict::agree);
  for (std::size_t k = 0; k < s.wall.z.size(); ++k) s.wall.mu_tau[k] = 0.5;
  EXPECT_EQ(find(evaluate_paper_claims({s}), "μ_τ ≈ μ_pw in a plug").verdict, Verdict::disagree);
  EXPECT_EQ(find(evaluate_paper_claims({bottom_cell(0.01)}), "μ_τ ≈ μ_pw in a plug").verdict, Verdict::not_measured);
  // The paper says it of top localisation; a central plug is not counted.
  s.summary["zones"]["regime"] = "central_plug";
  EXPECT_EQ(find(evaluate_paper_claims({s}), "μ_τ ≈ μ_pw in a plug").verdict, Verdict::not_measured);
}

// Profiles at two wall speeds collapse when v_x scales with V.
TEST(PaperClaims, ProfilesScaledByTheWallSpeedCollapse) {
  RunResults slow = bottom_cell(0.01), fast = bottom_cell(0.01);
  slow.name = "slow", fast.name = "fast";
  fast.velocity_tilde = 2;
  for (double& v : fast.z.vx) v *= 2;
  const Claim c = find(evaluate_paper_claims({slow, fast}), "Velocity profiles scaled by V");
  EXPECT_EQ(c.verdict, Verdict::agree);
  // a run off the paper's Ṽ = 1 is named with its Ṽ, so that runs of one M̃ and μ_pw differ
  EXPECT_EQ(c.measured.rfind("M̃=2, Ṽ=2, μ_pw=0.5: Ṽ 2 against 1: ", 0), 0u) << c.measured;
  for (double& v : fast.z.vx) v *= 1.2;  // 20 % faster than V scaling: 0.2 v/V off near the bottom
  EXPECT_EQ(find(evaluate_paper_claims({slow, fast}), "Velocity profiles scaled by V").verdict, Verdict::disagree);
  EXPECT_EQ(find(evaluate_paper_claims({slow}), "Velocity profiles scaled by V").verdict, Verdict::not_measured);
}

// The chute's transverse variation is taken beyond the noise: one bin at 1.9 +- 0.5 in the
// deep creep (the plain maximum, 90 %, failed the 50 % bound) does not outweigh bins at
// 1.3 +- 0.02; and an unsteady run left out of a claim is named there.
TEST(PaperClaims, TransverseVariationBeyondTheNoise) {
  RunResults run = chute(40, 0.5, 10, 0.17, 0);
  for (double z = 0.25; z < 30; z += 0.5)
    for (double y : {-4.5, 0.0, 4.5}) {
      const bool wall = std::abs(y) > 4;
      run.yz.y.push_back(y);
      run.yz.z.push_back(z);
      const bool noisy = wall && std::abs(z - 0.75) < 1e-9;
      run.yz.vx_over_mean.push_back(!wall ? 1.0 : noisy ? 1.9 : z < 15 ? 1.3 : 1.05);
      run.yz.vx_over_mean_err.push_back(noisy ? 0.5 : 0.02);
      run.yz.t_over_mean.push_back(1.0);
      run.yz.t_over_mean_err.push_back(0.01);
    }
  EXPECT_EQ(find(evaluate_paper_claims({run}), "Transverse v_x").verdict, Verdict::agree);
  RunResults unsteady = chute(40, 0.1, 10, 0.17, 0);
  unsteady.unsteady = true;
  const Claim c = find(evaluate_paper_claims({run, unsteady}), "Transverse v_x");
  EXPECT_NE(c.measured.find("θ=40°, μ_pw=0.1: unsteady (no SFD state), not counted"), std::string::npos) << c.measured;
}

// T's plateau in F is judged on F's dense bins: the nearly empty bin at the top wall
// (φ = 0.01, a few grains in the gap of its bumps, T 20x lower) is not the creep zone.
TEST(PaperClaims, TemperaturePlateauOnTheDenseBinsOfF) {
  RunResults s = bottom_cell(0.01);
  EXPECT_EQ(find(evaluate_paper_claims({s}), "T peaks a few layers").verdict, Verdict::agree);
  s.z.phi.back() = 0.01;
  s.z.t.back() = 0.01;
  EXPECT_EQ(find(evaluate_paper_claims({s}), "T peaks a few layers").verdict, Verdict::agree);
  s.z.phi.back() = 0.58;
  EXPECT_EQ(find(evaluate_paper_claims({s}), "T peaks a few layers").verdict, Verdict::disagree);
  // No dense bin in F at all: nothing to judge the plateau by, against.
  s = bottom_cell(0.01);
  for (std::size_t i = 0; i < s.z.z.size(); ++i)
    if (s.z.z[i] >= 10) s.z.phi[i] = 0.01;
  EXPECT_EQ(find(evaluate_paper_claims({s}), "T peaks a few layers").verdict, Verdict::disagree);
}

}  // namespace
}  // namespace granflow
