#include "granflow/io/cd_records_io.hpp"

#include <cstring>

#include "granflow/core/error.hpp"

namespace granflow {

namespace {

constexpr std::uint64_t kMagic = 0x31444347'43444331ULL;  // "1CDCGCD1": format 1

template <class T>
void put(std::string& out, const T& v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

void put_list(std::string& out, const std::vector<ImpulseRecord>& list) {
  put<std::uint64_t>(out, list.size());
  for (const ImpulseRecord& r : list) {
    put(out, r.key);
    put(out, r.impulse.x);
    put(out, r.impulse.y);
    put(out, r.impulse.z);
  }
}

struct Reader {
  std::string_view bytes;
  const std::string& where;
  std::size_t at = 0;

  template <class T>
  T get() {
    if (bytes.size() - at < sizeof(T)) throw InputError(where, "contact dynamics records truncated");
    T v;
    std::memcpy(&v, bytes.data() + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  std::uint64_t count(std::size_t entry_bytes) {
    const auto n = get<std::uint64_t>();
    if (n > (bytes.size() - at) / entry_bytes) throw InputError(where, "contact dynamics records: count beyond the data");
    return n;
  }
  std::vector<ImpulseRecord> list() {
    std::vector<ImpulseRecord> out(count(32));
    for (ImpulseRecord& r : out) {
      r.key = get<std::uint64_t>();
      r.impulse.x = get<double>();
      r.impulse.y = get<double>();
      r.impulse.z = get<double>();
    }
    return out;
  }
};

}  // namespace

std::string encode_cd_records(const ContactDynamicsRecords& r) {
  std::string out;
  put(out, kMagic);
  put_list(out, r.pair_impulses);
  put_list(out, r.wall_impulses);
  const CdRunCounters& c = r.counters;
  put(out, c.steps);
  put(out, c.capped_steps);
  put(out, c.total_iterations);
  put(out, c.max_penetration);
  put<std::uint64_t>(out, c.iteration_histogram.size());
  for (const std::uint64_t h : c.iteration_histogram) put(out, h);
  return out;
}

ContactDynamicsRecords decode_cd_records(std::string_view bytes, const std::string& where) {
  Reader in{bytes, where};
  if (in.get<std::uint64_t>() != kMagic) throw InputError(where, "not a contact dynamics record block");
  ContactDynamicsRecords r;
  r.pair_impulses = in.list();
  r.wall_impulses = in.list();
  CdRunCounters& c = r.counters;
  c.steps = in.get<std::uint64_t>();
  c.capped_steps = in.get<std::uint64_t>();
  c.total_iterations = in.get<std::uint64_t>();
  c.max_penetration = in.get<double>();
  c.iteration_histogram.assign(in.count(8), 0);
  for (std::uint64_t& h : c.iteration_histogram) h = in.get<std::uint64_t>();
  if (in.at != bytes.size()) throw InputError(where, "contact dynamics records: trailing bytes");
  return r;
}

}  // namespace granflow
