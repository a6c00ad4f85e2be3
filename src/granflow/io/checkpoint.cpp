#include "granflow/io/checkpoint.hpp"

#include "granflow/core/checksum.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <fmt/format.h>

#include "granflow/core/atomic_file.hpp"
#include "granflow/core/error.hpp"
#include "granflow/io/read_file.hpp"
#include "granflow/solver/soft_sphere/neighbor_update.hpp"

namespace granflow {

namespace {

constexpr std::string_view kMagic = "GFCKPT";
constexpr std::uint32_t kVersion = 3;
constexpr std::size_t kSizeOffset = 6 + 4;                // the u64 total size follows magic and version
constexpr std::size_t kHeaderSize = kSizeOffset + 8;
constexpr std::size_t kChecksumSize = 8;
constexpr std::size_t kVec3Size = 3 * 8;
constexpr std::size_t kSettingsSize = 8 + kVec3Size + 6 * 8 + 3 * 8 + 3 * 8 + 8 + 8 + 4;
constexpr std::size_t kCountSize = 8;
constexpr std::size_t kMinWallSize = kCountSize + kVec3Size + 8 + 8 + kVec3Size + kVec3Size;
constexpr std::size_t kMinBodySize = kCountSize + kVec3Size + 5 * 8;
constexpr std::size_t kRecordSize = 8 + kVec3Size;
// An empty world: header, settings, seven zero counts (walls, bodies, grains, ref_pos,
// wall_shear, history, blob length) and the checksum.
constexpr std::size_t kMinFileSize = kHeaderSize + kSettingsSize + 7 * kCountSize + kChecksumSize;


std::uint64_t load_le(std::string_view bytes) {
  std::uint64_t v = 0;
  for (std::size_t k = 0; k < bytes.size(); ++k) v |= std::uint64_t{static_cast<unsigned char>(bytes[k])} << (8 * k);
  return v;
}

// Bytes on disk of one value of each stored type.
template <class T>
constexpr std::size_t encoded_size = sizeof(T);
template <>
constexpr std::size_t encoded_size<Vec3> = kVec3Size;

class ByteWriter {
 public:
  void raw(std::string_view s) { buf_.append(s); }
  void put(std::uint8_t v) { buf_.push_back(static_cast<char>(v)); }
  void put(std::uint32_t v) { little_endian(v, 4); }
  void put(std::uint64_t v) { little_endian(v, 8); }
  void put(std::int64_t v) { put(static_cast<std::uint64_t>(v)); }
  void put(double v) { put(std::bit_cast<std::uint64_t>(v)); }
  void put(const Vec3& v) {
    put(v.x);
    put(v.y);
    put(v.z);
  }
  void put_string(std::string_view s) {
    put(static_cast<std::uint64_t>(s.size()));
    raw(s);
  }
  void patch(std::size_t at, std::uint64_t v) {
    for (std::size_t k = 0; k < 8; ++k) buf_[at + k] = static_cast<char>((v >> (8 * k)) & 0xffU);
  }
  std::size_t size() const { return buf_.size(); }
  const std::string& bytes() const { return buf_; }

 private:
  void little_endian(std::uint64_t v, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) buf_.push_back(static_cast<char>((v >> (8 * k)) & 0xffU));
  }
  std::string buf_;
};

// Reads the body of a checkpoint; every read is bounds-checked and names what it reads.
class ByteReader {
 public:
  ByteReader(std::string_view bytes, const std::string& where) : bytes_(bytes), where_(where) {}

  std::size_t left() const { return bytes_.size() - pos_; }
  [[noreturn]] void fail(const std::string& what) const { throw InputError(where_, what); }

  // Checks that `count` values of `elem` bytes remain, without computing count * elem
  // (a corrupted count must not overflow nor trigger a huge allocation).
  void require(std::uint64_t count, std::size_t elem, std::string_view what) const {
    if (count <= left() / elem) return;
    if (elem == 1) fail(fmt::format("truncated: expected {} bytes for {}, {} left", count, what, left()));
    fail(fmt::format("truncated: expected {} x {} bytes for {}, {} left", count, elem, what, left()));
  }
  std::string_view take(std::uint64_t n, std::string_view what) {
    require(n, 1, what);
    const std::string_view s = bytes_.substr(pos_, n);
    pos_ += n;
    return s;
  }

  void get(std::uint8_t& v, std::string_view what) { v = static_cast<std::uint8_t>(load_le(take(1, what))); }
  void get(std::uint32_t& v, std::string_view what) { v = static_cast<std::uint32_t>(load_le(take(4, what))); }
  void get(std::uint64_t& v, std::string_view what) { v = load_le(take(8, what)); }
  void get(std::int64_t& v, std::string_view what) { v = static_cast<std::int64_t>(load_le(take(8, what))); }
  void get(double& v, std::string_view what) { v = std::bit_cast<double>(load_le(take(8, what))); }
  void get(Vec3& v, std::string_view what) {
    get(v.x, what);
    get(v.y, what);
    get(v.z, what);
  }
  template <class T>
  T read(std::string_view what) {
    T v{};
    get(v, what);
    return v;
  }
  std::string read_string(std::string_view what) { return std::string(take(read<std::uint64_t>(what), what)); }
  // A count of records of at least min_size bytes each, checked against the bytes left.
  std::uint64_t read_count(std::size_t min_size, std::string_view what) {
    const auto n = read<std::uint64_t>(what);
    require(n, min_size, what);
    return n;
  }

 private:
  std::string_view bytes_;
  std::size_t pos_ = 0;
  const std::string& where_;
};

template <class T>
void write_array(ByteWriter& out, const std::vector<T>& v, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out.put(v[i]);
}

template <class T>
std::vector<T> read_array(ByteReader& in, std::uint64_t n, std::string_view what) {
  in.require(n, encoded_size<T>, what);
  std::vector<T> v(n);
  for (T& x : v) in.get(x, what);
  return v;
}

bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

// ---- writing ----

void write_settings(ByteWriter& out, const World& w) {
  out.put(w.domain.lx);
  out.put(w.gravity);
  out.put(w.contact.normal.kn);
  out.put(w.contact.normal.damping_factor);
  out.put(w.contact.tangential.kt);
  out.put(w.contact.mu_pp);
  out.put(w.contact.en);
  out.put(w.contact.lever_overlap_fraction);
  out.put(w.skin);
  out.put(static_cast<std::int64_t>(w.sort_every));
  out.put(w.rebuilds);
  out.put(w.dt);
  out.put(w.time);
  out.put(w.step);
  out.put(static_cast<std::uint64_t>(w.stats.contacts));
  out.put(w.stats.max_overlap);
  out.put(w.stats.max_overlap_grain);
}

void write_walls(ByteWriter& out, const World& w) {
  out.put(static_cast<std::uint64_t>(w.walls.size()));
  for (std::size_t q = 0; q < w.walls.size(); ++q) {
    const PlaneWall& wall = w.walls[q];
    out.put_string(wall.name);
    out.put(wall.normal);
    out.put(wall.offset);
    out.put(wall.mu);
    out.put(wall.velocity);
    // A world never stepped has no wall force yet.
    out.put(q < w.wall_force.size() ? w.wall_force[q] : Vec3{});
  }
}

void write_bodies(ByteWriter& out, const World& w) {
  out.put(static_cast<std::uint64_t>(w.bodies.size()));
  for (const LoadedBody& b : w.bodies) {
    out.put_string(b.name);
    out.put(b.axis);
    out.put(b.mass);
    out.put(b.applied_force);
    out.put(b.velocity);
    out.put(b.displacement);
    out.put(b.contact_force);
  }
}

void write_grains(ByteWriter& out, const Particles& p) {
  const std::size_t n = p.n_real;
  out.put(static_cast<std::uint64_t>(n));
  write_array(out, p.pos, n);
  write_array(out, p.vel, n);
  write_array(out, p.omega, n);
  write_array(out, p.force, n);
  write_array(out, p.torque, n);
  write_array(out, p.radius, n);
  write_array(out, p.mass, n);
  write_array(out, p.inv_mass, n);
  write_array(out, p.inv_inertia, n);
  write_array(out, p.id, n);
  write_array(out, p.glued, n);
}

void write_history_and_blob(ByteWriter& out, const World& w, std::string_view run_blob) {
  out.put(static_cast<std::uint64_t>(w.ref_pos.size()));
  write_array(out, w.ref_pos, w.ref_pos.size());
  out.put(static_cast<std::uint64_t>(w.wall_shear.size()));
  write_array(out, w.wall_shear, w.wall_shear.size());
  const std::vector<HistoryRecord> history = collect_history(w.list, w.particles);
  out.put(static_cast<std::uint64_t>(history.size()));
  for (const HistoryRecord& r : history) {
    out.put(r.key);
    out.put(r.xi);
  }
  out.put_string(run_blob);
}

// ---- reading ----

// Magic, version, declared size and checksum: what can be checked before parsing.
void check_envelope(std::string_view data, const std::string& where) {
  const std::size_t head = std::min(data.size(), kMagic.size());
  if (data.substr(0, head) != kMagic.substr(0, head))
    throw InputError(where, "not a granflow checkpoint (no GFCKPT signature)");
  if (data.size() < kHeaderSize)
    throw InputError(where, fmt::format("truncated: {} bytes, shorter than the {}-byte header", data.size(), kHeaderSize));
  const auto version = static_cast<std::uint32_t>(load_le(data.substr(kMagic.size(), 4)));
  if (version != kVersion)
    throw InputError(where, fmt::format("unsupported checkpoint format version {} (this build reads version {})",
                                        version, kVersion));
  const std::uint64_t declared = load_le(data.substr(kSizeOffset, 8));
  if (data.size() < declared)
    throw InputError(where, fmt::format("truncated: file has {} bytes, its header says {}", data.size(), declared));
  if (data.size() > declared)
    throw InputError(where, fmt::format("{} unexpected bytes after the end of the checkpoint ({} bytes expected)",
                                        data.size() - declared, declared));
  if (data.size() < kMinFileSize)
    throw InputError(where, fmt::format("truncated: {} bytes, a checkpoint has at least {}", data.size(), kMinFileSize));
  const std::size_t body_end = data.size() - kChecksumSize;
  if (load_le(data.substr(body_end)) != fnv1a64(data.substr(0, body_end)))
    throw InputError(where, "checksum mismatch: file is corrupted");
}

void check_settings(const World& w, ByteReader& in) {
  if (!positive_finite(w.domain.lx)) in.fail(fmt::format("domain.lx = {} is not positive and finite", w.domain.lx));
  if (!positive_finite(w.dt)) in.fail(fmt::format("dt = {} is not positive and finite", w.dt));
  if (!std::isfinite(w.skin) || w.skin < 0.0) in.fail(fmt::format("skin = {} is not finite and >= 0", w.skin));
  if (!std::isfinite(w.time) || w.time < 0.0) in.fail(fmt::format("time = {} is not finite and >= 0", w.time));
  if (w.step > (std::uint64_t{1} << 53)) in.fail(fmt::format("step = {} is beyond 2^53", w.step));
  if (!is_finite(w.gravity)) in.fail("gravity is not finite");
  const ContactModel& c = w.contact;
  if (!positive_finite(c.normal.kn)) in.fail(fmt::format("contact kn = {} is not positive and finite", c.normal.kn));
  for (const auto& [what, v] : {std::pair{"contact damping factor", c.normal.damping_factor},
                                std::pair{"contact kt", c.tangential.kt}, std::pair{"contact mu_pp", c.mu_pp}})
    if (!std::isfinite(v) || v < 0.0) in.fail(fmt::format("{} = {} is not finite and >= 0", what, v));
  if (!(c.en >= 0.0 && c.en <= 1.0)) in.fail(fmt::format("contact en = {} is not in [0, 1]", c.en));
  if (!(c.lever_overlap_fraction >= 0.0 && c.lever_overlap_fraction <= 1.0))
    in.fail(fmt::format("contact lever_overlap_fraction = {} is not in [0, 1]", c.lever_overlap_fraction));
}

void read_settings(ByteReader& in, World& w) {
  w.domain.lx = in.read<double>("domain.lx");
  w.gravity = in.read<Vec3>("gravity");
  w.contact.normal.kn = in.read<double>("contact kn");
  w.contact.normal.damping_factor = in.read<double>("contact damping factor");
  w.contact.tangential.kt = in.read<double>("contact kt");
  w.contact.mu_pp = in.read<double>("contact mu_pp");
  w.contact.en = in.read<double>("contact en");
  w.contact.lever_overlap_fraction = in.read<double>("contact lever_overlap_fraction");
  w.skin = in.read<double>("skin");
  const auto sort_every = in.read<std::int64_t>("sort_every");
  if (sort_every < 0 || sort_every > std::numeric_limits<int>::max())
    in.fail(fmt::format("sort_every = {} is out of range", sort_every));
  w.sort_every = static_cast<int>(sort_every);
  w.rebuilds = in.read<std::uint64_t>("rebuild count");
  w.dt = in.read<double>("dt");
  w.time = in.read<double>("time");
  w.step = in.read<std::uint64_t>("step");
  w.stats.contacts = in.read<std::uint64_t>("contact count");
  w.stats.max_overlap = in.read<double>("max overlap");
  w.stats.max_overlap_grain = in.read<std::uint32_t>("max overlap grain");
  check_settings(w, in);
}

void read_walls(ByteReader& in, World& w) {
  const std::uint64_t n = in.read_count(kMinWallSize, "walls");
  w.walls.resize(n);
  w.wall_force.resize(n);
  for (std::size_t q = 0; q < n; ++q) {
    PlaneWall& wall = w.walls[q];
    wall.name = in.read_string("wall name");
    wall.normal = in.read<Vec3>("wall normal");
    wall.offset = in.read<double>("wall offset");
    wall.mu = in.read<double>("wall mu");
    wall.velocity = in.read<Vec3>("wall velocity");
    w.wall_force[q] = in.read<Vec3>("wall force");
    if (!is_finite(wall.normal) || std::abs(norm2(wall.normal) - 1.0) > 1e-12 || !std::isfinite(wall.offset) ||
        !is_finite(wall.velocity) || !is_finite(w.wall_force[q]))
      in.fail(fmt::format("wall '{}' has a non-finite or non-unit normal, or a non-finite offset, velocity or force",
                          wall.name));
    if (!std::isfinite(wall.mu) || wall.mu < 0.0)
      in.fail(fmt::format("wall '{}' has mu = {}, expected finite and >= 0", wall.name, wall.mu));
  }
}

// Glued flags 2 + b name body b (state/loaded_body.hpp): at most 255 - 2 bodies.
void read_bodies(ByteReader& in, World& w) {
  const std::uint64_t n = in.read_count(kMinBodySize, "bodies");
  if (n > 253) in.fail(fmt::format("{} bodies, at most 253 fit the glued flags", n));
  w.bodies.resize(n);
  for (std::size_t b = 0; b < n; ++b) {
    LoadedBody& body = w.bodies[b];
    body.name = in.read_string("body name");
    body.axis = in.read<Vec3>("body axis");
    body.mass = in.read<double>("body mass");
    body.applied_force = in.read<double>("body applied force");
    body.velocity = in.read<double>("body velocity");
    body.displacement = in.read<double>("body displacement");
    body.contact_force = in.read<double>("body contact force");
    if (!positive_finite(body.mass)) in.fail(fmt::format("body '{}' has mass {}, expected positive and finite", body.name, body.mass));
    if (!is_finite(body.axis) || std::abs(norm2(body.axis) - 1.0) > 1e-12)
      in.fail(fmt::format("body '{}' has axis ({}, {}, {}), expected a finite unit vector", body.name, body.axis.x,
                          body.axis.y, body.axis.z));
    for (const double v : {body.applied_force, body.velocity, body.displacement, body.contact_force})
      if (!std::isfinite(v)) in.fail(fmt::format("body '{}' has a non-finite force, velocity or displacement", body.name));
  }
}

void check_grains(const Particles& p, std::size_t bodies, ByteReader& in) {
  for (std::size_t i = 0; i < p.n_real; ++i) {
    const auto bad = [&](std::string_view what, double v) {
      in.fail(fmt::format("grain id {} (index {}) has {} {}, expected positive and finite", p.id[i], i, what, v));
    };
    if (!positive_finite(p.radius[i])) bad("radius", p.radius[i]);
    if (!positive_finite(p.mass[i])) bad("mass", p.mass[i]);
    if (!std::isfinite(p.inv_mass[i]) || p.inv_mass[i] < 0.0) bad("inverse mass", p.inv_mass[i]);
    if (!std::isfinite(p.inv_inertia[i]) || p.inv_inertia[i] < 0.0) bad("inverse inertia", p.inv_inertia[i]);
    if (!is_finite(p.pos[i]) || !is_finite(p.vel[i]) || !is_finite(p.omega[i]) || !is_finite(p.force[i]) ||
        !is_finite(p.torque[i]))
      in.fail(fmt::format("grain id {} (index {}) has a non-finite position, velocity, spin, force or torque", p.id[i], i));
    if (p.glued[i] > body_flag(bodies) - 1)
      in.fail(fmt::format("grain id {} (index {}) has glued flag {}, but the checkpoint has {} bodies (flags 0, 1, "
                          "2 + body index)",
                          p.id[i], i, p.glued[i], bodies));
  }
  std::vector<std::uint32_t> ids(p.id);
  std::sort(ids.begin(), ids.end());
  const auto dup = std::adjacent_find(ids.begin(), ids.end());
  if (dup != ids.end()) in.fail(fmt::format("duplicate grain id {}", *dup));
  if (std::none_of(p.glued.begin(), p.glued.begin() + static_cast<std::ptrdiff_t>(p.n_real),
                   [](std::uint8_t g) { return g == 0; }))
    in.fail("no free grain: every grain is glued or part of a body");
}

void read_grains(ByteReader& in, Particles& p, std::size_t bodies) {
  const auto n = in.read<std::uint64_t>("grain count");
  // List indices are 32-bit (verlet_list.hpp).
  if (n > std::numeric_limits<std::uint32_t>::max()) in.fail(fmt::format("grain count {} exceeds 2^32 - 1", n));
  p.pos = read_array<Vec3>(in, n, "grain positions");
  p.vel = read_array<Vec3>(in, n, "grain velocities");
  p.omega = read_array<Vec3>(in, n, "grain angular velocities");
  p.force = read_array<Vec3>(in, n, "grain forces");
  p.torque = read_array<Vec3>(in, n, "grain torques");
  p.radius = read_array<double>(in, n, "grain radii");
  p.mass = read_array<double>(in, n, "grain masses");
  p.inv_mass = read_array<double>(in, n, "grain inverse masses");
  p.inv_inertia = read_array<double>(in, n, "grain inverse inertias");
  p.id = read_array<std::uint32_t>(in, n, "grain ids");
  p.glued = read_array<std::uint8_t>(in, n, "grain glued flags");
  p.ghost_owner.clear();
  p.n_real = n;
  check_grains(p, bodies, in);
}

// An array whose length is fixed by what was read before it.
std::vector<Vec3> read_sized_vec3s(ByteReader& in, std::uint64_t expected, std::string_view what) {
  const auto n = in.read<std::uint64_t>(what);
  if (n != expected) in.fail(fmt::format("{}: {} entries, expected {}", what, n, expected));
  std::vector<Vec3> out = read_array<Vec3>(in, n, what);
  for (std::size_t k = 0; k < out.size(); ++k)
    if (!is_finite(out[k])) in.fail(fmt::format("{}: entry {} is not finite", what, k));
  return out;
}

std::vector<HistoryRecord> read_history(ByteReader& in) {
  const std::uint64_t n = in.read_count(kRecordSize, "contact history records");
  std::vector<HistoryRecord> records(n);
  for (std::size_t k = 0; k < n; ++k) {
    records[k].key = in.read<std::uint64_t>("contact history key");
    records[k].xi = in.read<Vec3>("contact history");
    if (!is_finite(records[k].xi)) in.fail(fmt::format("contact history record {} is not finite", k));
    // One record per pair, in the order collect_history writes them: a repeated key would
    // leave which spring a pair gets to the order of the file.
    if (k > 0 && records[k].key <= records[k - 1].key)
      in.fail(fmt::format("contact history record {} is out of key order", k));
  }
  return records;
}

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const World& w, std::string_view run_blob) {
  assert(w.ref_pos.size() == w.particles.n_real);
  assert(w.wall_shear.size() == w.particles.n_real * w.walls.size());
  ByteWriter out;
  out.raw(kMagic);
  out.put(kVersion);
  out.put(std::uint64_t{0});  // total size, patched below
  write_settings(out, w);
  write_walls(out, w);
  write_bodies(out, w);
  write_grains(out, w.particles);
  write_history_and_blob(out, w, run_blob);
  out.patch(kSizeOffset, out.size() + kChecksumSize);
  out.put(fnv1a64(out.bytes()));
  write_file_atomic(path, out.bytes());
}

LoadedCheckpoint read_checkpoint(const std::filesystem::path& path) {
  const std::string where = path.string();
  const std::string data = read_input_file(path, "checkpoint file");
  check_envelope(data, where);
  ByteReader in(std::string_view(data).substr(kHeaderSize, data.size() - kHeaderSize - kChecksumSize), where);
  LoadedCheckpoint out;
  World& w = out.world;
  read_settings(in, w);
  read_walls(in, w);
  read_bodies(in, w);
  read_grains(in, w.particles, w.bodies.size());
  const std::size_t n = w.particles.n_real;
  w.ref_pos = read_sized_vec3s(in, n, "reference positions");
  w.wall_shear = read_sized_vec3s(in, n * w.walls.size(), "wall shear");
  const std::vector<HistoryRecord> history = read_history(in);
  out.run_blob = in.read_string("run blob");
  if (in.left() != 0) in.fail(fmt::format("{} unexpected bytes before the checksum", in.left()));
  rebuild_from_reference(w, history);
  return out;
}

}  // namespace granflow
