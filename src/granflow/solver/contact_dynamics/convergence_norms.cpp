#include "granflow/solver/contact_dynamics/convergence_norms.hpp"

#include <algorithm>
#include <cmath>

namespace granflow {

void merge(CheckSums& a, const CheckSums& b) {
  a.sum_dvdv += b.sum_dvdv;
  a.max_dvdv = std::max(a.max_dvdv, b.max_dvdv);
  a.sum_dvdvrr += b.sum_dvdvrr;
  a.max_dvdvrr = std::max(a.max_dvdvrr, b.max_dvdvrr);
  a.sum_dvor += b.sum_dvor;
  a.sum_wrr += b.sum_wrr;
  a.sum_wrwr += b.sum_wrwr;
  a.active += b.active;
}

CheckNorms evaluate(const CheckSums& s, const ContactDynamicsSettings& settings) {
  CheckNorms out;
  // LMGC90 treats these sums below 1e-18 as "nothing to converge"; we do the same.
  if (s.active == 0 || s.sum_wrr <= 1.0e-18 || s.sum_wrwr <= 1.0e-18) {
    out.converged = true;
    return out;
  }
  const double tol = settings.tolerance;
  const auto n = static_cast<double>(s.active);
  const double quad_wr = std::sqrt(s.sum_wrwr / n);
  const double mean_wrr = s.sum_wrr / n;
  out.quad_dv = std::sqrt(s.sum_dvdv / n) / (quad_wr * tol);
  out.maxm_dv = std::sqrt(s.max_dvdv) / (quad_wr * tol);
  out.quad_dvr = std::sqrt(s.sum_dvdvrr / n) / (mean_wrr * tol);
  out.maxm_dvr = std::sqrt(s.max_dvdvrr) / (mean_wrr * tol);
  out.mean_dvor = s.sum_dvor / (s.sum_wrr * tol);
  const bool quad = settings.norm == CdNorm::Quad;
  const double a = quad ? out.quad_dv : out.maxm_dv;
  const double b = quad ? out.quad_dvr : out.maxm_dvr;
  const double worst = std::max({std::abs(out.mean_dvor), a, b});
  out.converged = worst < 1.0;
  out.error = worst * tol;
  return out;
}

}  // namespace granflow
