// Mutated input, read in process: every example config and a LAMMPS data file, each cut,
// flipped, with values replaced, lines dropped, doubled or inserted. Whatever the reader
// makes of it, it either accepts it or refuses it with an InputError that says where
// (a key of the input, or file:line), and nothing else escapes: no other exception, and,
// under the sanitizer build of .ci/run, no out-of-bounds read or undefined behaviour.
// An accepted config must also survive its own round trip (to_toml, io/config.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "granflow/core/error.hpp"
#include "granflow/core/rng.hpp"
#include "granflow/io/config.hpp"
#include "granflow/io/lammps_data.hpp"
#include "granflow/io/read_file.hpp"
#include "../support/random_index.hpp"

namespace granflow {
namespace {

namespace fs = std::filesystem;

const fs::path kData = fs::path(GRANFLOW_TEST_DATA_DIR);
const fs::path kExamples = kData.parent_path().parent_path() / "examples";

using test::random_index;

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t from = 0;
  for (std::size_t at = text.find('\n'); at != std::string::npos; at = text.find('\n', from)) {
    lines.push_back(text.substr(from, at - from));
    from = at + 1;
  }
  lines.push_back(text.substr(from));
  return lines;
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string text;
  for (std::size_t k = 0; k < lines.size(); ++k) text += (k == 0 ? "" : "\n") + lines[k];
  return text;
}

// One to three of: a value replaced (config: the right side of "key = value"; data: one
// token), a line dropped, doubled or a stray line inserted; or the text cut short, or one
// byte set to any value.
std::string mutate(const std::string& text, Rng& rng, bool toml) {
  static const std::vector<std::string> kTomlValues = {
      "-1", "0", "1e308", "nan", "inf", "-inf", "\"abc\"", "true", "[1, 2]", "1e-300", "99999999999", "\"\"",
      "{a = 1}", "2.5", "-0.0", "1", "3", "0.5", "[]", "18446744073709551616", "-99999999999", "1979-05-27"};
  static const std::vector<std::string> kTomlLines = {"bogus_key = 1", "[bogus]", "[run", "x = ", "= 3", "a.b = 2",
                                                      "[[measure]]", "[chute]", "\"q\" = 1"};
  static const std::vector<std::string> kTokens = {"-1", "0", "nan", "inf", "x", "1e308", "99999999999", "2.5", "-5",
                                                   "1e-300", "", "4294967296"};
  static const std::vector<std::string> kDataLines = {"Velocities", "Atoms # sphere", "7 atoms", "1 2", "Bonds", "",
                                                      "# c", "3 atom types", "0 1 xlo xhi"};
  std::vector<std::string> lines = split_lines(text);
  const std::size_t edits = 1 + random_index(rng, 3);
  for (std::size_t e = 0; e < edits && !lines.empty(); ++e) {
    const std::size_t k = random_index(rng, lines.size());
    const double op = rng.uniform();
    std::string& line = lines[k];
    if (op < 0.5) {
      if (toml) {
        const std::size_t eq = line.find('=');
        if (eq != std::string::npos && line.find('#') != 0)
          line = line.substr(0, eq) + "= " + kTomlValues[random_index(rng, kTomlValues.size())];
      } else {
        std::vector<std::string> tokens;
        for (std::size_t at = 0; at < line.size();) {
          const std::size_t end = std::min(line.find(' ', at), line.size());
          if (end > at) tokens.push_back(line.substr(at, end - at));
          at = end + 1;
        }
        if (!tokens.empty()) {
          tokens[random_index(rng, tokens.size())] = kTokens[random_index(rng, kTokens.size())];
          line.clear();
          for (const std::string& t : tokens) line += (line.empty() ? "" : " ") + t;
        }
      }
    } else if (op < 0.62) {
      lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(k));
    } else if (op < 0.72) {
      lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(k), lines[k]);
    } else if (op < 0.82) {
      const std::vector<std::string>& stray = toml ? kTomlLines : kDataLines;
      lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(k), stray[random_index(rng, stray.size())]);
    } else if (op < 0.91) {
      const std::string all = join_lines(lines);
      return all.substr(0, random_index(rng, all.size() + 1));
    } else {
      std::string all = join_lines(lines);
      if (!all.empty()) all[random_index(rng, all.size())] = static_cast<char>(random_index(rng, 256));
      return all;
    }
  }
  return join_lines(lines);
}

// where() of a refusal: source:line (and :column for TOML syntax); for a data file also the
// file alone (a section missing from the whole file); for a config a key path whose first
// name is in the text, as "chute.theta_deg" or "bogus_key".
testing::AssertionResult names_a_place(const InputError& e, const std::string& source, const std::string& text,
                                       bool config) {
  const std::string& where = e.where();
  if (where.empty()) return testing::AssertionFailure() << "empty where(): " << e.what();
  if (where.rfind(source + ":", 0) == 0) {
    const std::string rest = where.substr(source.size() + 1);
    if (!rest.empty() && std::isdigit(static_cast<unsigned char>(rest[0]))) return testing::AssertionSuccess();
    return testing::AssertionFailure() << "no line after the source: " << e.what();
  }
  if (where == source && !config) return testing::AssertionSuccess();
  if (config) {
    const std::string first = where.substr(0, where.find_first_of(".["));
    if (!first.empty() && text.find(first) != std::string::npos) return testing::AssertionSuccess();
  }
  return testing::AssertionFailure() << "where() names no key of the input nor a line: " << e.what();
}

TEST(InputFuzz, MutatedConfigsAreReadOrRefusedWithTheirPlace) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(kExamples))
    if (entry.path().extension() == ".toml") files.push_back(entry.path());
  ASSERT_GE(files.size(), 6u);
  std::sort(files.begin(), files.end());  // the same mutations of each file on any file system
  Rng rng(2026);
  int accepted = 0, refused = 0;
  for (const fs::path& file : files) {
    const std::string base = read_input_file(file, "example config");
    for (int trial = 0; trial < 150; ++trial) {
      const std::string text = mutate(base, rng, true);
      SCOPED_TRACE(::testing::Message() << file.filename() << " trial " << trial << ":\n" << text);
      std::string once;
      try {
        once = to_toml(parse_config(text, "fuzz.toml"));
        ++accepted;
      } catch (const InputError& e) {
        EXPECT_TRUE(names_a_place(e, "fuzz.toml", text, true));
        ++refused;
        continue;
      }
      try {
        EXPECT_EQ(to_toml(parse_config(once, "again.toml")), once) << "an accepted config's round trip";
      } catch (const InputError& e) {
        ADD_FAILURE() << "an accepted config, written out, is refused: " << e.what();
      }
    }
  }
  // Both outcomes are exercised, or the mutations test nothing.
  EXPECT_GT(accepted, 100);
  EXPECT_GT(refused, 300);
}

TEST(InputFuzz, MutatedLammpsDataIsReadOrRefusedWithItsLine) {
  const std::string base = read_input_file(kData / "lammps" / "external_sphere.data", "LAMMPS data file");
  Rng rng(2027);
  int accepted = 0, refused = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const std::string text = mutate(base, rng, false);
    SCOPED_TRACE(::testing::Message() << "trial " << trial << ":\n" << text);
    try {
      parse_lammps_data(text, "fuzz.data");
      ++accepted;
    } catch (const InputError& e) {
      EXPECT_TRUE(names_a_place(e, "fuzz.data", text, false));
      ++refused;
    }
  }
  EXPECT_GT(accepted, 20);
  EXPECT_GT(refused, 100);
}

}  // namespace
}  // namespace granflow
