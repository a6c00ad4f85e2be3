#include "granflow/io/vtu_writer.hpp"
#include "../support/read_text.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

namespace granflow {
namespace {

namespace fs = std::filesystem;

// Three real grains with values that need all 17 digits, plus one ghost that must not appear.
Particles sample_particles() {
  Particles p;
  p.add(42, {0.1 + 0.2, 1.0 / 3.0, -2.5e-7}, 0.45, reduced_density(), false);
  p.add(7, {7.999999999999999, -2.0 / 3.0, 1e10 / 3.0}, 0.5, reduced_density(), true);
  p.add(1000, {1.0, 2.0, 3.0}, 0.55, reduced_density(), false);
  p.vel[0] = {1.0 / 7.0, -0.5, 2.0};
  p.omega[0] = {0.0, 3.0 / 11.0, -1.0};
  p.ghost_owner.push_back(0);
  p.resize(4);
  p.pos[3] = p.pos[0] - Vec3{8.0, 0.0, 0.0};
  p.id[3] = p.id[0];
  return p;
}

// The text between the opening tag of the DataArray named `name` and its closing tag.
std::string array_body(const std::string& doc, const std::string& name) {
  const auto at = doc.find("Name=\"" + name + "\"");
  if (at == std::string::npos) return "";
  const auto open_end = doc.find('>', at) + 1;
  return doc.substr(open_end, doc.find("</DataArray>", open_end) - open_end);
}

std::vector<double> parse_numbers(const std::string& text) {
  std::vector<double> out;
  const char* s = text.c_str();
  char* end = nullptr;
  for (double v = std::strtod(s, &end); end != s; v = std::strtod(s, &end)) {
    out.push_back(v);
    s = end;
  }
  return out;
}

TEST(Vtu, DocumentHoldsTheRealGrains) {
  const Particles p = sample_particles();
  const std::string doc = vtu_document(p);
  EXPECT_EQ(doc.rfind("<?xml version=\"1.0\"?>", 0), 0u);
  EXPECT_NE(doc.find("<VTKFile type=\"UnstructuredGrid\""), std::string::npos);
  EXPECT_NE(doc.find("NumberOfPoints=\"3\" NumberOfCells=\"3\""), std::string::npos);
  EXPECT_NE(doc.find("<DataArray type=\"UInt32\" Name=\"id\" format=\"ascii\">"), std::string::npos);
  EXPECT_NE(doc.find("<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">"), std::string::npos);
  EXPECT_NE(doc.find("<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">"),
            std::string::npos);
  EXPECT_NE(doc.find("<DataArray type=\"Float64\" Name=\"omega\" NumberOfComponents=\"3\" format=\"ascii\">"),
            std::string::npos);
  EXPECT_NE(doc.find("<DataArray type=\"UInt8\" Name=\"glued\" format=\"ascii\">"), std::string::npos);
  EXPECT_NE(doc.find("</VTKFile>"), std::string::npos);

  const std::vector<double> points = parse_numbers(array_body(doc, "Points"));
  ASSERT_EQ(points.size(), 9u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(points[3 * i], p.pos[i].x);
    EXPECT_EQ(points[3 * i + 1], p.pos[i].y);
    EXPECT_EQ(points[3 * i + 2], p.pos[i].z);
  }
  EXPECT_EQ(parse_numbers(array_body(doc, "id")), (std::vector<double>{42, 7, 1000}));
  EXPECT_EQ(parse_numbers(array_body(doc, "radius")), (std::vector<double>{0.45, 0.5, 0.55}));
  EXPECT_EQ(parse_numbers(array_body(doc, "glued")), (std::vector<double>{0, 1, 0}));
  const std::vector<double> vel = parse_numbers(array_body(doc, "velocity"));
  ASSERT_EQ(vel.size(), 9u);
  EXPECT_EQ(vel[0], p.vel[0].x);
  const std::vector<double> omega = parse_numbers(array_body(doc, "omega"));
  ASSERT_EQ(omega.size(), 9u);
  EXPECT_EQ(omega[1], p.omega[0].y);
  EXPECT_EQ(parse_numbers(array_body(doc, "connectivity")), (std::vector<double>{0, 1, 2}));
  EXPECT_EQ(parse_numbers(array_body(doc, "offsets")), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(parse_numbers(array_body(doc, "types")), (std::vector<double>{1, 1, 1}));  // VTK_VERTEX
}

TEST(Vtu, EmptyParticlesGiveAnEmptyPiece) {
  const std::string doc = vtu_document(Particles{});
  EXPECT_NE(doc.find("NumberOfPoints=\"0\" NumberOfCells=\"0\""), std::string::npos);
  EXPECT_TRUE(parse_numbers(array_body(doc, "Points")).empty());
}

struct DataSet {
  double time;
  std::string file;
};

std::vector<DataSet> parse_pvd(const std::string& doc) {
  std::vector<DataSet> out;
  for (auto at = doc.find("<DataSet "); at != std::string::npos; at = doc.find("<DataSet ", at + 1)) {
    const auto t = doc.find("timestep=\"", at) + 10;
    const auto f = doc.find("file=\"", at) + 6;
    out.push_back({std::strtod(doc.c_str() + t, nullptr), doc.substr(f, doc.find('"', f) - f)});
  }
  return out;
}

TEST(Pvd, ListsTheFilesWithTheirTimes) {
  const std::vector<std::pair<double, std::string>> pairs{
      {0.0, "snap_000000.vtu"}, {0.5, "snap_000001.vtu"}, {1.0 / 3.0, "snaps/a&b.vtu"}};
  const std::string doc = pvd_document(pairs);
  EXPECT_NE(doc.find("<VTKFile type=\"Collection\""), std::string::npos);
  EXPECT_NE(doc.find("file=\"snaps/a&amp;b.vtu\""), std::string::npos);
  const std::vector<DataSet> sets = parse_pvd(doc);
  ASSERT_EQ(sets.size(), 3u);
  EXPECT_EQ(sets[0].time, 0.0);
  EXPECT_EQ(sets[0].file, "snap_000000.vtu");
  EXPECT_EQ(sets[1].time, 0.5);
  EXPECT_EQ(sets[1].file, "snap_000001.vtu");
  EXPECT_EQ(sets[2].time, 1.0 / 3.0);
}

TEST(Vtu, WritersWriteTheDocumentsAtomically) {
  const fs::path dir = fs::temp_directory_path() / ("granflow_vtu_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const Particles p = sample_particles();
  write_vtu(dir / "snap.vtu", p);
  write_vtu(dir / "snap.vtu", p);
  write_pvd(dir / "run.pvd", {{0.0, "snap.vtu"}});
  EXPECT_EQ(test::read_text(dir / "snap.vtu"), vtu_document(p));
  EXPECT_EQ(test::read_text(dir / "run.pvd"), pvd_document({{0.0, "snap.vtu"}}));
  EXPECT_FALSE(fs::exists(dir / "snap.vtu.tmp"));
  EXPECT_FALSE(fs::exists(dir / "run.pvd.tmp"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace granflow
