#include "granflow/run/run_record.hpp"

#include <sstream>

#include <fmt/format.h>

#include "granflow/core/error.hpp"

namespace granflow {

std::string RunRecord::serialize() const {
  std::string out = fmt::format("logs {} {}\nsnapshots {}\n", thermo_bytes, solver_bytes, snapshots.size());
  for (const auto& [t, file] : snapshots) out += fmt::format("{:.17g} {}\n", t, file);
  if (!measure_state.empty()) out += fmt::format("measure {}\n", measure_state.size()) + measure_state + "\n";
  if (!solver_state.empty()) out += fmt::format("solver {}\n", solver_state.size()) + solver_state + "\n";
  return out + "end\n";
}

namespace {
// A length-prefixed block "<name> <bytes>\n<bytes>\n", then the next section's word.
void read_block(std::istringstream& in, std::size_t limit, std::string& block, std::string& word,
                const std::string& where, const char* name) {
  std::size_t bytes = 0;
  if (!(in >> bytes) || bytes > limit || in.get() != '\n')
    throw InputError(where, fmt::format("run record: {} block unreadable", name));
  block.resize(bytes);
  if (!in.read(block.data(), static_cast<std::streamsize>(bytes)) || in.get() != '\n' || !(in >> word))
    throw InputError(where, fmt::format("run record: {} block truncated", name));
}
}  // namespace

RunRecord RunRecord::parse(std::string_view blob, const std::string& where) {
  RunRecord r;
  std::istringstream in{std::string(blob)};
  std::string word;
  std::size_t n = 0;
  if (!(in >> word) || word != "logs" || !(in >> r.thermo_bytes >> r.solver_bytes))
    throw InputError(where, "run record: missing log lengths (a checkpoint of granflow before the append-only logs "
                            "holds its log rows instead; continue it with that version)");
  if (!(in >> word >> n) || word != "snapshots") throw InputError(where, "run record: missing snapshot list");
  for (std::size_t k = 0; k < n; ++k) {
    double t = 0;
    std::string file;
    if (!(in >> t >> file)) throw InputError(where, fmt::format("run record: snapshot entry {} unreadable", k));
    r.snapshots.emplace_back(t, file);
  }
  if (!(in >> word)) throw InputError(where, "run record: truncated after the snapshot list");
  // The optional blocks, in the order serialize() writes them.
  const std::pair<const char*, std::string*> blocks[] = {{"measure", &r.measure_state}, {"solver", &r.solver_state}};
  for (const auto& [name, block] : blocks)
    if (word == name) read_block(in, blob.size(), *block, word, where, name);
  if (word != "end") throw InputError(where, "run record: unexpected '" + word + "' (or truncated)");
  return r;
}

}  // namespace granflow
