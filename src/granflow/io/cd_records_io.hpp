#pragma once
// The contact dynamics solver's records (warm-start impulses and run counters,
// solver/contact_dynamics/cd_state.hpp) as bytes, for the run record of a checkpoint.
// Little-endian binary: a magic word, then each impulse list as a count and
// (key u64, impulse 3 x f64) entries, then the counters; doubles round-trip bit for bit.
#include <string>
#include <string_view>

#include "granflow/solver/contact_dynamics/cd_state.hpp"

namespace granflow {

std::string encode_cd_records(const ContactDynamicsRecords& r);
// InputError(where, …) on a truncated or foreign block; the lists' order is checked by
// cd_state_from_records.
ContactDynamicsRecords decode_cd_records(std::string_view bytes, const std::string& where);

}  // namespace granflow
