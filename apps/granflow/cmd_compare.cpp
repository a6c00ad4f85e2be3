// `granflow compare A B [--min-phi F] [--min-vx V] [-o FILE]`: two finished runs side by
// side (analysis/compare_runs.hpp): the parameters that differ, how their profiles agree,
// and their analysis results. A reduced run is checked against a reference run this way.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "granflow/analysis/compare_runs.hpp"
#include "granflow/core/atomic_file.hpp"

namespace granflow::cli {

Command add_compare_command(CLI::App& app) {
  struct Options {
    std::string a, b, out;
    CompareRules rules;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("compare", "Two finished runs side by side: parameters, profiles, analysis results");
  sub->add_option("result_a", o->a, "Result directory A, the reference (holding summary.json and profiles/)")->required();
  sub->add_option("result_b", o->b, "Result directory B, compared with A")->required();
  sub->add_option("--min-phi", o->rules.min_phi, "Compare only bins with a packing fraction above this in both runs")
      ->check(finite_number())
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  sub->add_option("--min-vx", o->rules.min_vx, "Compare only v_x bins faster than this in both runs, sqrt(g<d>)")
      ->check(finite_number())
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  CLI::Option* out = sub->add_option("-o,--out", o->out, "Also write the comparison (Markdown) to this file");
  return [o, out]() {
    if (out->count() > 0) check_output_path("-o", o->out, false);
    const std::string text = format_comparison(compare_result_dirs(o->a, o->b, o->rules));
    std::cout << text;
    if (!o->out.empty()) write_file_atomic(o->out, text);
    return 0;
  };
}

}  // namespace granflow::cli
