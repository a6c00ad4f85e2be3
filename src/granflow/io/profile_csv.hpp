#pragma once
// Reading and writing the tables of <result_dir>/profiles/ (the measurement observers'
// contract): CSV files of '#' comment lines, one header row, then comma-separated rows;
// plus measure.json, the run's description. Every malformed input raises InputError naming
// "file:line" (CSV) or the JSON parser's line and column.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "granflow/analysis/profiles.hpp"

namespace granflow {

struct CsvTable {
  std::filesystem::path file;
  std::vector<std::string> names;
  std::size_t header_line = 0;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::size_t> lines;  // file line of each row, 1-based

  // Index of a column; InputError "file:header_line: missing column" if absent.
  std::size_t column(const std::string& name) const;
  // A column as numbers (from_chars; "nan" and "inf" accepted); InputError at the first
  // cell that is not a number.
  std::vector<double> numbers(const std::string& name) const;
  // The same, with nan and inf refused too: the measured profiles (profile_z.csv,
  // wall_z.csv) are finite in every bin, so a non-finite cell there is a damaged file.
  std::vector<double> finite_numbers(const std::string& name) const;
  std::vector<std::string> text(const std::string& name) const;
};

// InputError when the file is missing, has no header, or a row's field count differs.
CsvTable read_csv_table(const std::filesystem::path& file);

// Writes atomically: each comment line prefixed with "# ", the header, then the rows.
void write_csv_table(const std::filesystem::path& file, const std::vector<std::string>& comments,
                     const std::vector<std::string>& names, const std::vector<std::vector<double>>& columns);

ProfileZ read_profile_z(const std::filesystem::path& file);
ProfileYZ read_profile_yz(const std::filesystem::path& file);
// The rows of side "both" if any, else of "low". Bins are sorted by z.
WallProfile read_wall_z(const std::filesystem::path& file);

// The parsed document (InputError on a syntax error or a non-object) and its RunInfo
// (geometry required, "chute" or "shear_cell"; mu_pw required, finite and >= 0; bin_width optional).
nlohmann::json read_measure_json(const std::filesystem::path& file);
RunInfo run_info(const nlohmann::json& measure, const std::filesystem::path& file);

}  // namespace granflow
