// `granflow plot` on two chute fixtures (one figure, two curves) writes every figure as
// PNG and SVG; a damaged profile is refused before anything is drawn.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace granflow {
namespace {

bool have_matplotlib() {
  return std::system("/usr/bin/python3 -c 'import matplotlib, numpy' > /dev/null 2>&1") == 0 ||
         std::system("python3 -c 'import matplotlib, numpy' > /dev/null 2>&1") == 0;
}

TEST(PlotCli, WritesTheFigures) {
  if (!have_matplotlib()) GTEST_SKIP() << "python3-matplotlib is not installed";
  const auto a = test::fixture_copy("analysis_chute", "plot");
  const auto b = test::fixture_copy("analysis_chute_45", "plot");
  ASSERT_EQ(test::run_granflow("analyze " + a.string(), a / "log.txt").code, 0);
  ASSERT_EQ(test::run_granflow("analyze " + b.string(), b / "log.txt").code, 0);
  const auto out = a.parent_path() / "figures";
  test::fs::remove_all(out);
  const auto r = test::run_granflow("plot " + a.string() + " " + b.string() + " -o " + out.string(), a / "plot.txt");
  ASSERT_EQ(r.code, 0) << r.output;
  int files = 0;
  for (const char* name : {"vx_z", "vx_z_semilog", "phi_z", "T_z", "vx_transverse", "T_transverse", "T_vs_gamma",
                           "kappa_z", "mu_tau_z", "psi_vs_slip"})
    for (const char* ext : {".png", ".svg"}) {
      const auto f = out / (std::string(name) + ext);
      EXPECT_TRUE(test::fs::exists(f)) << f;
      files += test::fs::exists(f) && test::fs::file_size(f) > 1000;
    }
  EXPECT_EQ(files, 20);
  EXPECT_FALSE(test::fs::exists(out.string() + ".partial"));
}

// Two runs of the same θ and μ_pw (a quick run and the same chute at the paper's size) get
// legend labels that tell them apart, by the measure.json value that differs: matplotlib
// writes each text of an SVG as a comment beside its glyphs.
TEST(PlotCli, RunsOfTheSameCaseGetDistinctLabels) {
  if (!have_matplotlib()) GTEST_SKIP() << "python3-matplotlib is not installed";
  const auto a = test::fixture_copy("analysis_chute", "plot_same_a");
  const auto b = test::fixture_copy("analysis_chute", "plot_same_b");
  test::replace_in(b / "profiles" / "measure.json", "\"lx\": 20.0", "\"lx\": 50.0");
  const auto out = a.parent_path() / "figures";
  test::fs::remove_all(out);
  const auto r = test::run_granflow("plot " + a.string() + " " + b.string() + " -o " + out.string(), a / "plot.txt");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string text = test::read_text(out / "vx_z.svg");
  EXPECT_NE(text.find("$L_x=20$ -->"), std::string::npos);
  EXPECT_NE(text.find("$L_x=50$ -->"), std::string::npos);
}

// A damaged profile is named by its file and line before anything is drawn, and the
// figures already there stay as they were (no script runs: matplotlib is not needed).
TEST(PlotCli, DamagedProfileIsRejectedAndLeavesTheFigures) {
  const auto a = test::fixture_copy("analysis_malformed", "plot_bad");
  const auto out = a.parent_path() / "figures";
  test::fs::remove_all(out);
  test::fs::create_directories(out);
  std::ofstream(out / "vx_z.png") << "an earlier figure";
  const auto r = test::run_granflow("plot " + a.string() + " -o " + out.string(), a / "plot.txt");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("profile_z.csv:9: column 'vx': '0.1x3' is not a number"), std::string::npos) << r.output;
  EXPECT_EQ(test::read_text(out / "vx_z.png"), "an earlier figure");
  EXPECT_EQ(std::distance(test::fs::directory_iterator(out), test::fs::directory_iterator()), 1);
}

// A truncated measure.json and a profile with only its header were tracebacks of the
// script; an output path that is a file left OUT.partial behind.
TEST(PlotCli, DamagedJsonEmptyProfileAndFileOutputAreInputErrors) {
  const auto a = test::fixture_copy("analysis_chute", "plot_json");
  const std::string json = test::read_text(a / "profiles" / "measure.json");
  std::ofstream(a / "profiles" / "measure.json") << json.substr(0, 100);
  auto r = test::run_granflow("plot " + a.string() + " -o " + (a / "figs").string(), a / "plot.txt");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("profiles/measure.json: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("parse error at line 7"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("Traceback"), std::string::npos) << r.output;

  const auto b = test::fixture_copy("analysis_chute", "plot_empty");
  const std::string csv = test::read_text(b / "profiles" / "profile_z.csv");
  const std::size_t header_end = csv.find('\n', csv.find("\nz,") + 1);  // the comments and the header only
  std::ofstream(b / "profiles" / "profile_z.csv") << csv.substr(0, header_end + 1);
  r = test::run_granflow("plot " + b.string() + " -o " + (b / "figs").string(), b / "plot.txt");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("profile_z.csv: no data rows"), std::string::npos) << r.output;

  const auto c = test::fixture_copy("analysis_chute", "plot_file_out");
  std::ofstream(c / "figs") << "a file";
  r = test::run_granflow("plot " + c.string() + " -o " + (c / "figs").string(), c / "plot.txt");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("figs: exists and is not a directory"), std::string::npos) << r.output;
  EXPECT_FALSE(test::fs::exists(c / "figs.partial"));
  EXPECT_EQ(test::read_text(c / "figs"), "a file");
}

// Replaces each cell of columns `names` in every data row of a profile CSV by `to(cell)`.
void transform_columns(const test::fs::path& file, const std::vector<std::string>& names,
                       const std::function<std::string(const std::string&)>& to) {
  std::istringstream in(test::read_text(file));
  std::string out, line;
  std::vector<std::size_t> cols;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') {
      out += line + "\n";
      continue;
    }
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (cols.empty()) {  // the header
      for (const std::string& n : names)
        cols.push_back(static_cast<std::size_t>(std::find(cells.begin(), cells.end(), n) - cells.begin()));
    } else {
      for (std::size_t c : cols) cells.at(c) = to(cells.at(c));
    }
    for (std::size_t c = 0; c < cells.size(); ++c) out += (c ? "," : "") + cells[c];
    out += "\n";
  }
  std::ofstream(file) << out;
}

// Sets columns `names` of every data row of a profile CSV to `value`.
void set_columns(const test::fs::path& file, const std::vector<std::string>& names, const std::string& value) {
  transform_columns(file, names, [&](const std::string&) { return value; });
}

// Multiplies columns `names` of every data row of a profile CSV by `factor`.
void scale_columns(const test::fs::path& file, const std::vector<std::string>& names, double factor) {
  transform_columns(file, names, [&](const std::string& cell) {
    std::ostringstream o;
    o.precision(17);
    o << std::stod(cell) * factor;
    return o.str();
  });
}

// The numbers matplotlib wrote as texts of an SVG (tick labels: each text is a comment
// beside its glyphs), in order.
std::vector<std::string> svg_numbers(const std::string& svg) {
  std::vector<std::string> out;
  for (std::size_t at = svg.find("<!-- "); at != std::string::npos; at = svg.find("<!-- ", at + 1)) {
    const std::size_t end = svg.find(" -->", at);
    const std::string text = svg.substr(at + 5, end - at - 5);
    if (!text.empty() && text.find_first_not_of("0123456789.−-$^{}\\times ") == std::string::npos) out.push_back(text);
  }
  return out;
}

// Shear cells of one M~ and mu_pw at two wall speeds are drawn as v_x/V (paper §3.1: their
// profiles collapse once rescaled by V). A copy of a cell with V and v_x doubled then draws
// on the same axis ticks as the cell alone, and the legend names both Ṽ.
TEST(PlotCli, ShearCellsAtTwoWallSpeedsAreDrawnAsVxOverV) {
  if (!have_matplotlib()) GTEST_SKIP() << "python3-matplotlib is not installed";
  const auto a = test::fixture_copy("analysis_shear", "plot_speed_a");
  const auto b = test::fixture_copy("analysis_shear", "plot_speed_b");
  test::replace_in(b / "profiles" / "measure.json", "\"wall_velocity\": 1.0", "\"wall_velocity\": 2.0");
  scale_columns(b / "profiles" / "profile_z.csv", {"vx", "vx_err"}, 2.0);
  const auto alone = a.parent_path() / "figures_alone";
  const auto both = a.parent_path() / "figures_both";
  ASSERT_EQ(test::run_granflow("plot " + a.string() + " -o " + alone.string(), a / "plot.txt").code, 0);
  const auto r = test::run_granflow("plot " + a.string() + " " + b.string() + " -o " + both.string(), a / "plot.txt");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string one = test::read_text(alone / "vx_z.svg");
  const std::string two = test::read_text(both / "vx_z.svg");
  EXPECT_NE(two.find("$v_x/V$ -->"), std::string::npos);
  EXPECT_EQ(one.find("$v_x/V$ -->"), std::string::npos);
  EXPECT_NE(two.find("$\\tilde{V}=2$"), std::string::npos);
  EXPECT_EQ(svg_numbers(one), svg_numbers(two));
}

// A static pile (v_x = 0, no shear) is valid data: analyze finds no zone, and plot draws
// every figure (T against gamma_dot was a traceback: a log scale with no positive value).
TEST(PlotCli, AStaticPileIsDrawn) {
  const auto a = test::fixture_copy("analysis_chute", "plot_static");
  set_columns(a / "profiles" / "profile_z.csv", {"vx", "gamma_dot"}, "0");
  ASSERT_EQ(test::run_granflow("analyze " + a.string(), a / "log.txt").code, 0);
  const auto r = test::run_granflow("plot " + a.string() + " -o " + (a / "figs").string(), a / "plot.txt");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(test::fs::exists(a / "figs" / "T_vs_gamma.png")) << r.output;
  EXPECT_TRUE(test::fs::exists(a / "figs" / "psi_vs_slip.png")) << r.output;
}

}  // namespace
}  // namespace granflow
