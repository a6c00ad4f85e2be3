#include "granflow/io/lammps_data.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iterator>
#include <limits>
#include <optional>
#include <unordered_map>

#include <fmt/format.h>

#include "granflow/io/read_file.hpp"
#include "granflow/io/text_fields.hpp"
#include "granflow/core/atomic_file.hpp"
#include "granflow/core/error.hpp"
#include "granflow/state/domain.hpp"
#include "granflow/state/particles.hpp"

namespace granflow {

namespace {

// One line of the file: its number (1-based), the text before any '#', split on blanks,
// and the comment after '#' (the Atoms header carries the atom style there).
struct Line {
  std::size_t number = 0;
  std::vector<std::string_view> tokens;
  std::string_view comment;
};

std::vector<Line> split_lines(std::string_view text) {
  std::vector<Line> lines;
  std::size_t number = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view raw = text.substr(pos, end - pos);
    const std::size_t hash = raw.find('#');
    Line line;
    line.number = ++number;
    line.tokens = split_fields(raw.substr(0, hash));
    if (hash != std::string_view::npos) line.comment = raw.substr(hash + 1);
    lines.push_back(std::move(line));
    pos = end + 1;
  }
  return lines;
}

class Parser {
 public:
  Parser(std::string_view text, std::string source) : lines_(split_lines(text)), source_(std::move(source)) {}

  LammpsData parse() {
    if (lines_.empty()) fail(1, "empty file: expected a title line, a header and an Atoms section");
    std::size_t k = read_header();
    bool have_atoms = false;
    while (k < lines_.size()) {
      const Line& head = lines_[k];
      if (head.tokens.empty()) {
        ++k;
        continue;
      }
      const std::string name = section_name(head);
      if (name == "Atoms") {
        if (have_atoms) fail(head.number, "a second Atoms section");
        check_atom_style(head);
        k = read_atoms(k + 1, head.number);
        have_atoms = true;
      } else if (name == "Velocities") {
        if (!have_atoms) fail(head.number, "Velocities before Atoms: the atoms must be defined first");
        if (data_.has_velocities) fail(head.number, "a second Velocities section");
        k = read_velocities(k + 1, head.number);
        data_.has_velocities = true;
      } else if (!is_section_word(head.tokens[0])) {
        // A data row where a section header should be: the section before it had more
        // rows than the header's count.
        std::size_t last = k - 1;  // the section's last row: the non-blank line before this one
        while (last > 0 && lines_[last].tokens.empty()) --last;
        fail(head.number, fmt::format("a data row after the section that ended at line {}: the header declares {} "
                                      "atoms ('N atoms'), and that section has more rows",
                                      lines_[last].number, n_atoms_));
      } else {
        fail(head.number, fmt::format("unknown or unsupported section '{}' (granflow reads the Atoms and Velocities "
                                      "sections of an atom_style sphere data file)",
                                      name));
      }
    }
    if (!have_atoms) fail(lines_.back().number, "no Atoms section");
    return std::move(data_);
  }

 private:
  [[noreturn]] void fail(std::size_t line, const std::string& what) const {
    throw InputError(fmt::format("{}:{}", source_, line), what);
  }

  static bool is_section_word(std::string_view w) {
    return !w.empty() && std::isupper(static_cast<unsigned char>(w[0])) != 0;
  }
  // "Atoms", "Velocities", "Pair Coeffs", …: the capitalised words of a section header.
  static std::string section_name(const Line& l) {
    std::string name;
    for (std::string_view t : l.tokens) {
      if (!name.empty()) name += ' ';
      name += t;
    }
    return name;
  }

  template <class T>
  T number(const Line& l, std::size_t col, std::string_view what) const {
    const std::string_view s = l.tokens[col];
    T v{};
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || ptr != s.data() + s.size()) {
      fail(l.number, fmt::format("{} (column {}) is not a{} number: '{}'", what, col + 1,
                                 std::is_integral_v<T> ? "n integer" : "", s));
    }
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(v)) fail(l.number, fmt::format("{} (column {}) is not finite: '{}'", what, col + 1, s));
    }
    return v;
  }

  // Header lines up to the first section; returns the index of that section's line.
  std::size_t read_header() {
    std::optional<std::size_t> atoms, types;
    std::size_t atoms_line = 0, types_line = 0;
    bool have_x = false;
    std::size_t box_line[3] = {0, 0, 0};  // the line of each axis's bounds, 0 before it
    data_.lo = {-0.5, -0.5, -0.5};  // LAMMPS's default box
    data_.hi = {0.5, 0.5, 0.5};
    std::size_t k = 1;  // line 1 is the title
    for (; k < lines_.size(); ++k) {
      const Line& l = lines_[k];
      const auto& t = l.tokens;
      if (t.empty()) continue;
      if (is_section_word(t[0])) break;
      if (t.size() == 2 && t[1] == "atoms") {
        if (atoms) fail(l.number, fmt::format("a second 'N atoms' line (the first is line {})", atoms_line));
        atoms = count(l);
        atoms_line = l.number;
      } else if (t.size() == 3 && t[1] == "atom" && t[2] == "types") {
        if (types) fail(l.number, fmt::format("a second 'T atom types' line (the first is line {})", types_line));
        types = count(l);
        types_line = l.number;
      } else if (t.size() == 4 && t[3].size() == 3 && t[2].size() == 3 && t[2].substr(1) == "lo" &&
                 t[3].substr(1) == "hi" && t[2][0] == t[3][0] && (t[2][0] == 'x' || t[2][0] == 'y' || t[2][0] == 'z')) {
        const double lo = number<double>(l, 0, "box low bound");
        const double hi = number<double>(l, 1, "box high bound");
        if (!(hi > lo)) fail(l.number, fmt::format("box {} bounds must have hi > lo, got {} {}", t[2][0], lo, hi));
        const char axis = t[2][0];
        // Along x the box is the periodic cell (its length becomes L_x).
        if (axis == 'x' && !(hi - lo <= kMaxCellSide))
          fail(l.number, fmt::format("the box is {} long along x (xhi - xlo); at most {:g} <d> (double-precision "
                                     "positions then resolve 1e-8 <d>)",
                                     hi - lo, kMaxCellSide));
        std::size_t& seen = box_line[axis - 'x'];
        if (seen != 0)
          fail(l.number, fmt::format("a second '{}lo {}hi' line (the first is line {})", axis, axis, seen));
        seen = l.number;
        (axis == 'x' ? data_.lo.x : axis == 'y' ? data_.lo.y : data_.lo.z) = lo;
        (axis == 'x' ? data_.hi.x : axis == 'y' ? data_.hi.y : data_.hi.z) = hi;
        have_x = have_x || axis == 'x';
      } else if (t.size() == 6 && t[3] == "xy") {
        fail(l.number, "triclinic boxes are not supported (granflow's domain is orthogonal)");
      } else if (t.size() >= 2) {
        fail(l.number, fmt::format("unknown or unsupported header line '{} {}' (granflow reads 'atoms', 'atom types' "
                                   "and the box bounds of an atom_style sphere data file)",
                                   t[0], t[1]));
      } else {
        fail(l.number, fmt::format("unknown header line '{}'", t[0]));
      }
    }
    const std::size_t at = k < lines_.size() ? lines_[k].number : lines_.back().number;
    if (!atoms) fail(at, "the header does not give the number of atoms ('N atoms')");
    if (!types) fail(at, "the header does not give the number of atom types ('T atom types')");
    if (!have_x) fail(at, "the header does not give the periodic box along x ('xlo xhi xlo xhi')");
    if (*types < 1) fail(at, "the number of atom types must be at least 1");
    if (*atoms == 0) fail(atoms_line, "the file has no atoms ('0 atoms')");
    n_atoms_ = *atoms;
    data_.atom_types = *types;
    return k;
  }

  std::size_t count(const Line& l) const {
    const auto v = number<std::int64_t>(l, 0, "count");
    if (v < 0) fail(l.number, fmt::format("a count must be >= 0, got {}", v));
    return static_cast<std::size_t>(v);
  }

  void check_atom_style(const Line& head) const {
    const std::vector<std::string_view> style = split_fields(head.comment);
    if (!style.empty() && style[0] != "sphere") {
      fail(head.number, fmt::format("the Atoms section is for atom_style {}; granflow reads atom_style sphere "
                                    "(id type diameter density x y z [ix iy iz])",
                                    style[0]));
    }
  }

  // The n entry lines of a section starting after its header: blank lines before the
  // first entry are skipped; a blank line, a section header or the end of the file
  // before n entries means the section is truncated.
  std::size_t section_lines(std::size_t k, std::size_t header_line, std::string_view section,
                            std::vector<const Line*>& out) const {
    while (k < lines_.size() && lines_[k].tokens.empty()) ++k;
    for (std::size_t e = 0; e < n_atoms_; ++e, ++k) {
      if (k >= lines_.size() || lines_[k].tokens.empty() || is_section_word(lines_[k].tokens[0])) {
        const std::size_t at = k < lines_.size() ? lines_[k].number : lines_.back().number;
        fail(at, fmt::format("{} section (line {}) is truncated: {} of {} lines", section, header_line, e, n_atoms_));
      }
      out.push_back(&lines_[k]);
    }
    return k;
  }

  std::size_t read_atoms(std::size_t k, std::size_t header_line) {
    std::vector<const Line*> entries;
    k = section_lines(k, header_line, "Atoms", entries);
    data_.atoms.reserve(entries.size());
    for (const Line* l : entries) {
      const std::size_t cols = l->tokens.size();
      if (cols != 7 && cols != 10) {
        fail(l->number, fmt::format("an atom_style sphere Atoms line has 7 columns (id type diameter density x y z) "
                                    "or 10 (with image flags ix iy iz), found {}",
                                    cols));
      }
      LammpsAtom a;
      a.line = l->number;
      a.id = number<std::int64_t>(*l, 0, "atom id");
      const auto type = number<std::int64_t>(*l, 1, "atom type");
      a.diameter = number<double>(*l, 2, "diameter");
      a.density = number<double>(*l, 3, "density");
      a.pos = {number<double>(*l, 4, "x"), number<double>(*l, 5, "y"), number<double>(*l, 6, "z")};
      if (cols == 10) {
        for (std::size_t c = 7; c < 10; ++c) number<std::int64_t>(*l, c, "image flag");
      }
      constexpr auto max_id = static_cast<std::int64_t>(std::numeric_limits<std::uint32_t>::max()) + 1;
      if (a.id < 1 || a.id > max_id) fail(l->number, fmt::format("atom id must be in [1, {}], got {}", max_id, a.id));
      if (type < 1 || static_cast<std::size_t>(type) > data_.atom_types) {
        fail(l->number, fmt::format("atom type must be in [1, {}] (the header's atom types), got {}", data_.atom_types,
                                    type));
      }
      a.type = static_cast<int>(type);
      if (!(a.diameter > 0)) fail(l->number, fmt::format("diameter must be > 0, got {}", a.diameter));
      if (!(a.density > 0)) fail(l->number, fmt::format("density must be > 0, got {}", a.density));
      const auto [it, inserted] = index_of_id_.emplace(a.id, data_.atoms.size());
      if (!inserted) {
        fail(l->number, fmt::format("duplicate atom id {} (first on line {})", a.id, data_.atoms[it->second].line));
      }
      data_.atoms.push_back(a);
    }
    return k;
  }

  std::size_t read_velocities(std::size_t k, std::size_t header_line) {
    std::vector<const Line*> entries;
    k = section_lines(k, header_line, "Velocities", entries);
    std::vector<std::size_t> seen_on(data_.atoms.size(), 0);
    for (const Line* l : entries) {
      if (l->tokens.size() != 7) {
        fail(l->number, fmt::format("an atom_style sphere Velocities line has 7 columns (id vx vy vz wx wy wz), "
                                    "found {}",
                                    l->tokens.size()));
      }
      const auto id = number<std::int64_t>(*l, 0, "atom id");
      const auto it = index_of_id_.find(id);
      if (it == index_of_id_.end()) fail(l->number, fmt::format("velocity of atom id {}, which Atoms does not define", id));
      if (seen_on[it->second] != 0) {
        fail(l->number, fmt::format("duplicate velocity of atom id {} (first on line {})", id, seen_on[it->second]));
      }
      seen_on[it->second] = l->number;
      LammpsAtom& a = data_.atoms[it->second];
      a.vel = {number<double>(*l, 1, "vx"), number<double>(*l, 2, "vy"), number<double>(*l, 3, "vz")};
      a.velocity_line = l->number;
      a.omega = {number<double>(*l, 4, "wx"), number<double>(*l, 5, "wy"), number<double>(*l, 6, "wz")};
    }
    return k;
  }

  std::vector<Line> lines_;
  std::string source_;
  LammpsData data_;
  std::size_t n_atoms_ = 0;
  std::unordered_map<std::int64_t, std::size_t> index_of_id_;
};

// Position of an axis-aligned plane along its axis (normal . x = offset with normal = +-e_axis).
std::optional<double> plane_position(const PlaneWall& wall, int axis) {
  const double c[3] = {wall.normal.x, wall.normal.y, wall.normal.z};
  for (int a = 0; a < 3; ++a) {
    if (a != axis && c[a] != 0.0) return std::nullopt;
  }
  if (c[axis] == 1.0) return wall.offset;
  if (c[axis] == -1.0) return -wall.offset;
  return std::nullopt;
}

}  // namespace

LammpsData parse_lammps_data(std::string_view text, const std::string& source_name) {
  return Parser(text, source_name).parse();
}

LammpsData read_lammps_data(const std::filesystem::path& file) {
  return parse_lammps_data(read_input_file(file, "LAMMPS data file"), file.string());
}

double exact_density(double radius, double mass) {
  const double reference = reduced_density();
  if (sphere_mass(radius, reference) == mass) return reference;
  const double guess = mass / sphere_mass(radius, 1.0);
  // sphere_mass rounds a few times, so the density giving back `mass` exactly, when there
  // is one, lies within a few ulps of mass / volume.
  double up = guess;
  double down = guess;
  for (int k = 0; k <= 16; ++k) {
    if (sphere_mass(radius, up) == mass) return up;
    if (sphere_mass(radius, down) == mass) return down;
    up = std::nextafter(up, std::numeric_limits<double>::infinity());
    down = std::nextafter(down, 0.0);
  }
  return guess;
}

LammpsBox export_box(const World& w) {
  const Particles& p = w.particles;
  LammpsBox box;
  box.lo = {0.0, std::numeric_limits<double>::infinity(), 0.0};
  box.hi = {w.domain.lx, -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (std::size_t i = 0; i < p.n_real; ++i) {
    box.lo.y = std::min(box.lo.y, p.pos[i].y - p.radius[i]);
    box.hi.y = std::max(box.hi.y, p.pos[i].y + p.radius[i]);
    box.lo.z = std::min(box.lo.z, p.pos[i].z - p.radius[i]);
    box.hi.z = std::max(box.hi.z, p.pos[i].z + p.radius[i]);
  }
  for (const PlaneWall& wall : w.walls) {
    if (const auto y = plane_position(wall, 1)) {
      box.lo.y = std::min(box.lo.y, *y);
      box.hi.y = std::max(box.hi.y, *y);
    }
  }
  if (p.n_real == 0) {
    box.lo.y = std::min(box.lo.y, -0.5);
    box.hi.y = std::max(box.hi.y, 0.5);
    box.hi.z = 0.0;
  }
  box.hi.z += 1.0;  // headroom: LAMMPS shrink-wraps z ('m') and grows it when grains rise
  return box;
}

std::string lammps_data_document(const World& w) {
  const Particles& p = w.particles;
  const LammpsBox box = export_box(w);
  fmt::memory_buffer out;
  auto put = [&out](std::string_view s) { out.append(s); };
  fmt::format_to(std::back_inserter(out),
                 "LAMMPS data file (atom_style sphere) written by granflow: step {}, t = {}; atom id = granflow id + 1, "
                 "type 1 mobile, type 2 glued\n\n",
                 w.step, g17(w.time));
  fmt::format_to(std::back_inserter(out), "{} atoms\n2 atom types\n\n", p.n_real);
  fmt::format_to(std::back_inserter(out), "{} {} xlo xhi\n{} {} ylo yhi\n{} {} zlo zhi\n\n", g17(box.lo.x),
                 g17(box.hi.x), g17(box.lo.y), g17(box.hi.y), g17(box.lo.z), g17(box.hi.z));
  put("Atoms # sphere\n\n");
  for (std::size_t i = 0; i < p.n_real; ++i) {
    const Vec3& x = p.pos[i];
    fmt::format_to(std::back_inserter(out), "{} {} {} {} {} {} {} 0 0 0\n", std::uint64_t{p.id[i]} + 1,
                   p.glued[i] ? 2 : 1, g17(2.0 * p.radius[i]), g17(exact_density(p.radius[i], p.mass[i])), g17(x.x),
                   g17(x.y), g17(x.z));
  }
  put("\nVelocities\n\n");
  for (std::size_t i = 0; i < p.n_real; ++i) {
    const Vec3& v = p.vel[i];
    const Vec3& o = p.omega[i];
    fmt::format_to(std::back_inserter(out), "{} {} {} {} {} {} {}\n", std::uint64_t{p.id[i]} + 1, g17(v.x), g17(v.y),
                   g17(v.z), g17(o.x), g17(o.y), g17(o.z));
  }
  return fmt::to_string(out);
}

void write_lammps_data(const std::filesystem::path& path, const World& w) {
  write_file_atomic(path, lammps_data_document(w));
}

}  // namespace granflow
