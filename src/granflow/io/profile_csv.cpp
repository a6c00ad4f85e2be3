#include "granflow/io/profile_csv.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "granflow/core/atomic_file.hpp"
#include "granflow/core/error.hpp"

namespace granflow {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::string where(const std::filesystem::path& file, std::size_t line) { return fmt::format("{}:{}", file.string(), line); }

bool parse_double(const std::string& s, double& v) {
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, v);
  return ec == std::errc() && ptr == end && !s.empty();
}

}  // namespace

std::size_t CsvTable::column(const std::string& name) const {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw InputError(where(file, header_line), "missing column '" + name + "'");
  return static_cast<std::size_t>(it - names.begin());
}

std::vector<double> CsvTable::numbers(const std::string& name) const {
  const std::size_t c = column(name);
  std::vector<double> out(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r)
    if (!parse_double(rows[r][c], out[r]))
      throw InputError(where(file, lines[r]), fmt::format("column '{}': '{}' is not a number", name, rows[r][c]));
  return out;
}

std::vector<double> CsvTable::finite_numbers(const std::string& name) const {
  std::vector<double> out = numbers(name);
  const std::size_t c = column(name);
  for (std::size_t r = 0; r < out.size(); ++r)
    if (!std::isfinite(out[r]))
      throw InputError(where(file, lines[r]), fmt::format("column '{}': '{}' is not a finite number", name, rows[r][c]));
  return out;
}

std::vector<std::string> CsvTable::text(const std::string& name) const {
  const std::size_t c = column(name);
  std::vector<std::string> out;
  for (const auto& row : rows) out.push_back(row[c]);
  return out;
}

CsvTable read_csv_table(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "cannot open the file");
  CsvTable t;
  t.file = file;
  std::string line;
  for (std::size_t n = 1; std::getline(in, line); ++n) {
    const std::string s = trim(line);
    if (s.empty() || s.front() == '#') continue;
    std::vector<std::string> cells = split(s);
    if (t.names.empty()) {
      t.names = std::move(cells);
      t.header_line = n;
      continue;
    }
    if (cells.size() != t.names.size())
      throw InputError(where(file, n), fmt::format("{} fields, the header has {}", cells.size(), t.names.size()));
    t.rows.push_back(std::move(cells));
    t.lines.push_back(n);
  }
  if (t.names.empty()) throw InputError(file.string(), "no header row");
  return t;
}

void write_csv_table(const std::filesystem::path& file, const std::vector<std::string>& comments,
                     const std::vector<std::string>& names, const std::vector<std::vector<double>>& columns) {
  std::string out;
  for (const auto& c : comments) out += "# " + c + "\n";
  out += fmt::format("{}\n", fmt::join(names, ","));
  const std::size_t n = columns.empty() ? 0 : columns.front().size();
  for (std::size_t r = 0; r < n; ++r) {
    for (std::size_t c = 0; c < columns.size(); ++c) out += fmt::format("{}{:.9g}", c == 0 ? "" : ",", columns[c][r]);
    out += "\n";
  }
  write_file_atomic(file, out);
}

namespace {
// A profile the measurement wrote: a table with one row per bin, and at least one bin.
CsvTable read_data_rows(const std::filesystem::path& file) {
  CsvTable t = read_csv_table(file);
  if (t.rows.empty()) throw InputError(file.string(), "no data rows (a run writes its profiles with one bin or more)");
  return t;
}
}  // namespace

ProfileZ read_profile_z(const std::filesystem::path& file) {
  const CsvTable t = read_data_rows(file);
  ProfileZ p;
  p.z = t.finite_numbers("z");
  p.phi = t.finite_numbers("phi");
  p.phi_err = t.finite_numbers("phi_err");
  p.vx = t.finite_numbers("vx");
  p.vx_err = t.finite_numbers("vx_err");
  p.t = t.finite_numbers("T");
  p.t_err = t.finite_numbers("T_err");
  p.gamma_dot = t.finite_numbers("gamma_dot");
  p.gamma_dot_err = t.finite_numbers("gamma_dot_err");
  const auto step_back = std::adjacent_find(p.z.begin(), p.z.end(), std::greater_equal<>());
  if (step_back != p.z.end())
    throw InputError(where(file, t.lines[static_cast<std::size_t>(step_back - p.z.begin()) + 1]),
                     "z does not rise strictly from the row before (each bin is one row)");
  return p;
}

ProfileYZ read_profile_yz(const std::filesystem::path& file) {
  const CsvTable t = read_data_rows(file);
  ProfileYZ p;
  p.y = t.numbers("y");
  p.z = t.numbers("z");
  p.vx_over_mean = t.numbers("vx_over_mean");
  p.vx_over_mean_err = t.numbers("vx_over_mean_err");
  p.t_over_mean = t.numbers("T_over_mean");
  p.t_over_mean_err = t.numbers("T_over_mean_err");
  return p;
}

namespace {
std::vector<double> pick(const std::vector<double>& v, const std::vector<std::size_t>& idx) {
  std::vector<double> out;
  for (std::size_t i : idx) out.push_back(v[i]);
  return out;
}
}  // namespace

WallProfile read_wall_z(const std::filesystem::path& file) {
  // No rows is a run whose grains never touched a sidewall in a sampled bin: its wall
  // friction is then undetermined, not an error.
  const CsvTable t = read_csv_table(file);
  const std::vector<std::string> side = t.text("side");
  const bool has_both = std::find(side.begin(), side.end(), "both") != side.end();
  const std::string wanted = has_both ? "both" : "low";
  const std::vector<double> z = t.finite_numbers("z");
  std::vector<std::size_t> idx;
  for (std::size_t r = 0; r < side.size(); ++r) {
    if (side[r] != "both" && side[r] != "low" && side[r] != "high")
      throw InputError(where(file, t.lines[r]), "side must be low, high or both, not '" + side[r] + "'");
    if (side[r] == wanted) idx.push_back(r);
  }
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return z[a] < z[b]; });
  WallProfile w;
  w.z = pick(z, idx);
  w.mu_tau = pick(t.finite_numbers("mu_tau"), idx);
  w.mu_tau_err = pick(t.finite_numbers("mu_tau_err"), idx);
  w.mu_tau_x = pick(t.finite_numbers("mu_tau_x"), idx);
  w.mu_tau_x_err = pick(t.finite_numbers("mu_tau_x_err"), idx);
  w.slip = pick(t.finite_numbers("slip"), idx);
  w.slip_err = pick(t.finite_numbers("slip_err"), idx);
  w.samples = pick(t.finite_numbers("samples"), idx);
  return w;
}

nlohmann::json read_measure_json(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "cannot open the file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(file.string(), e.what());
  }
  if (!j.is_object()) throw InputError(file.string(), "not a JSON object");
  return j;
}

RunInfo run_info(const nlohmann::json& measure, const std::filesystem::path& file) {
  RunInfo info;
  const auto g = measure.find("geometry");
  if (g == measure.end() || !g->is_string()) throw InputError(file.string() + ": geometry", "missing or not a string");
  info.geometry = g->get<std::string>();
  if (info.geometry != "chute" && info.geometry != "shear_cell")
    throw InputError(file.string() + ": geometry", "must be \"chute\" or \"shear_cell\", not \"" + info.geometry + "\"");
  // A number of the document, or nothing when it is absent or null.
  const auto number = [&](const char* key) -> std::optional<double> {
    const auto it = measure.find(key);
    if (it == measure.end() || it->is_null()) return std::nullopt;
    if (!it->is_number()) throw InputError(file.string() + ": " + key, "not a number");
    return it->get<double>();
  };
  const std::optional<double> mu_pw = number("mu_pw");
  if (!mu_pw) throw InputError(file.string() + ": mu_pw", "missing (the sidewall friction of the run)");
  info.mu_pw = *mu_pw;
  info.bin_width = number("bin_width").value_or(info.bin_width);
  if (!(std::isfinite(info.bin_width) && info.bin_width > 0.0))
    throw InputError(file.string() + ": bin_width", fmt::format("must be finite and > 0, got {}", info.bin_width));
  if (!(std::isfinite(info.mu_pw) && info.mu_pw >= 0.0))
    throw InputError(file.string() + ": mu_pw", fmt::format("must be finite and >= 0, got {}", info.mu_pw));
  return info;
}

}  // namespace granflow
