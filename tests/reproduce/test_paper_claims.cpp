// The verdicts of the paper's claims on synthetic runs whose answer is known: each rule
// says agree on data made to satisfy it and disagree on data made to break it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <utility>
#include <vector>

#include "granflow/io/profile_csv.hpp"
#include "granflow/reproduce/paper_claims.hpp"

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

TEST(PaperClaims, MuDaggerNearPoint17) {
  RunResults run = chute(40, 0.5, 9, 0.18, 0);
  for (std::size_t k = 0; k < run.wall.z.size(); ++k)
    if (run.wall.z[k] <= 15.0) run.wall.mu_tau[k] = 0.21;  // zone D is 0.5-15
  const Claim near = find(evaluate_paper_claims({run}), "μ_τ weakens");
  EXPECT_EQ(near.verdict, Verdict::agree);  // the rule reads μ† = 0.18 only
  EXPECT_NE(near.measured.find("μ_τ over zone D: 0.21"), std::string::npos) << near.measured;
  EXPECT_EQ(find(evaluate_paper_claims({chute(40, 0.5, 9, 0.30, 0)}), "μ_τ weakens").verdict, Verdict::disagree);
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
  EXPECT_EQ(find(alone, "A central plug").measured, "no M̃ < 1 with runs at two or more μ_pw");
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

}  // namespace
}  // namespace granflow
