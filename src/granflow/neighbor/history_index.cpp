#include "granflow/neighbor/history_index.hpp"

namespace granflow {

HistoryIndex::HistoryIndex(const std::vector<HistoryRecord>& records) {
  int bits = 4;
  while ((std::size_t{1} << bits) < 2 * records.size()) ++bits;
  shift_ = 64 - bits;
  mask_ = (std::size_t{1} << bits) - 1;
  keys_.assign(mask_ + 1, kEmpty);
  record_.resize(mask_ + 1);
  for (std::size_t r = 0; r < records.size(); ++r) {
    std::size_t s = slot(records[r].key);
    while (keys_[s] != kEmpty && keys_[s] != records[r].key) s = (s + 1) & mask_;
    if (keys_[s] == kEmpty) {
      keys_[s] = records[r].key;
      record_[s] = r;
    }
  }
}

}  // namespace granflow
