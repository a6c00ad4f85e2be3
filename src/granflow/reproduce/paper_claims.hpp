#pragma once
// The paper's findings (SPEC.md §6) as checks on a sweep's results. Each claim states what
// the paper found, what granflow measured (numbers with their uncertainties) and a verdict.
// The verdict rules are stated in the claim's `rule` text and in docs/reproduce.md; they are
// fixed in advance, not tuned to the measured values.
#include <string>
#include <vector>

#include "granflow/reproduce/run_results.hpp"

namespace granflow {

enum class Verdict { agree, disagree, not_measured };
const char* to_string(Verdict v);

struct Claim {
  std::string geometry;   // "chute", "shear cell" or "both"
  std::string statement;  // what the paper found
  std::string rule;       // how granflow decides agree / disagree
  std::string measured;   // what granflow measured, with uncertainties and the runs used
  Verdict verdict = Verdict::not_measured;
};

// Evaluates every claim on the runs that finished (runs of either geometry, any subset).
std::vector<Claim> evaluate_paper_claims(const std::vector<RunResults>& runs);

}  // namespace granflow
