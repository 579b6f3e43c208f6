// The printable DIY bodies, checked on the STL files as written: closed and consistently wound, outlet axes
// as in the kit file, pocket sizes as in the table of docs/hardware-diy.md ("Printing the parts").
#include "render/part_housings.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <tuple>
#include <unordered_map>

#include "io/kit_json.h"
#include "io/stl_write.h"
#include "test_support.h"

using namespace tangible;
using namespace tangible::render;

namespace {

using Triangle = std::array<Eigen::Vector3f, 3>;

// Reads a binary STL back (what a slicer sees).
std::vector<Triangle> read_stl(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  REQUIRE(in);
  char header[80];
  uint32_t count = 0;
  in.read(header, 80);
  in.read(reinterpret_cast<char*>(&count), 4);
  REQUIRE(std::filesystem::file_size(path) == 84 + 50ull * count);
  std::vector<Triangle> tris(count);
  int disagreeing = 0;
  for (Triangle& t : tris) {
    float r[12];
    uint16_t attribute = 0;
    in.read(reinterpret_cast<char*>(r), sizeof r);
    in.read(reinterpret_cast<char*>(&attribute), 2);
    for (int v = 0; v < 3; ++v) t[v] = Eigen::Vector3f(r[3 + 3 * v], r[4 + 3 * v], r[5 + 3 * v]);
    const Eigen::Vector3f n(r[0], r[1], r[2]);
    disagreeing += n.dot((t[1] - t[0]).cross(t[2] - t[0])) > 0 ? 0 : 1;
  }
  REQUIRE(in);
  CHECK(disagreeing == 0);  // the stored normals agree with the winding
  return tris;
}

struct Closure {
  int triangles = 0, edges = 0;
  int bad_edges = 0;      // an undirected edge not used exactly once each way
  int degenerate = 0;     // repeated vertex or area below 1e-8 mm^2
  double volume_mm3 = 0;  // signed: > 0 when wound counter-clockwise seen from outside
};

// Welds vertices by exact position (the file's floats) and counts each directed edge.
Closure closure(const std::vector<Triangle>& tris) {
  std::map<std::tuple<float, float, float>, int> ids;
  auto id = [&](const Eigen::Vector3f& p) {
    return ids.try_emplace({p.x(), p.y(), p.z()}, static_cast<int>(ids.size())).first->second;
  };
  std::map<std::pair<int, int>, int> directed;
  Closure c;
  c.triangles = static_cast<int>(tris.size());
  for (const Triangle& t : tris) {
    const int a = id(t[0]), b = id(t[1]), d = id(t[2]);
    const double area = 0.5 * (t[1] - t[0]).cast<double>().cross((t[2] - t[0]).cast<double>()).norm();
    if (a == b || b == d || a == d || area < 1e-8) ++c.degenerate;
    ++directed[{a, b}];
    ++directed[{b, d}];
    ++directed[{d, a}];
    c.volume_mm3 += t[0].cast<double>().dot(t[1].cast<double>().cross(t[2].cast<double>())) / 6.0;
  }
  for (const auto& [edge, n] : directed) {
    if (edge.first > edge.second && directed.count({edge.second, edge.first})) continue;  // counted once
    ++c.edges;
    const auto back = directed.find({edge.second, edge.first});
    if (n != 1 || back == directed.end() || back->second != 1) ++c.bad_edges;
  }
  return c;
}

// Distance along `dir` from `from` to the nearest triangle (Moller-Trumbore), or infinity.
double ray_hit(const std::vector<Triangle>& tris, const Eigen::Vector3d& from, const Eigen::Vector3d& dir) {
  double best = std::numeric_limits<double>::infinity();
  for (const Triangle& t : tris) {
    const Eigen::Vector3d a = t[0].cast<double>(), e1 = t[1].cast<double>() - a, e2 = t[2].cast<double>() - a;
    const Eigen::Vector3d p = dir.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-12) continue;
    const Eigen::Vector3d s = from - a;
    const double u = s.dot(p) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = dir.dot(q) / det;
    if (v < 0 || u + v > 1) continue;
    const double d = e2.dot(q) / det;
    if (d > 1e-9 && d < best) best = d;
  }
  return best;
}

struct Measured {
  double width = 0, height = 0, depth = 0, floor = 0, rim = 0;
  double opening_clear = 0;  // from the pocket's middle out through the opening to the next surface
};

// Measures a pocket in the mesh from its frame only (position and axes, not its size): walls by rays from
// the middle, the floor by a ray down, the rim by a ray coming in just outside the pocket's side.
Measured measure(const std::vector<Triangle>& tris, const HousingPocket& k, double guess_depth) {
  const Eigen::Isometry3d& F = k.frame;
  const Eigen::Vector3d mid = F * Eigen::Vector3d(0, 0, guess_depth / 2);
  const Eigen::Vector3d X = F.linear().col(0), Y = F.linear().col(1), Z = F.linear().col(2);
  Measured m;
  if (k.cylinder) {
    double sum = 0;
    for (int i = 0; i < 12; ++i) {
      const double t = 2 * std::numbers::pi * (i + 0.37) / 12;
      sum += ray_hit(tris, mid, std::cos(t) * X + std::sin(t) * Y);
    }
    m.width = m.height = 2 * sum / 12;
  } else {
    m.width = ray_hit(tris, mid, X) + ray_hit(tris, mid, -X);
    m.height = ray_hit(tris, mid, Y) + ray_hit(tris, mid, -Y);
  }
  const double floor = guess_depth / 2 - ray_hit(tris, mid, -Z);  // z of the floor in the frame
  const double beside = m.width / 2 + 0.5;  // a cell away from the rim edge (MT bevels convex edges)
  const Eigen::Vector3d outside = F * Eigen::Vector3d(beside, 0, guess_depth + 3.0);
  const double rim = guess_depth + 3.0 - ray_hit(tris, outside, -Z);
  m.depth = rim - floor;
  m.floor = floor;
  m.rim = rim;
  m.opening_clear = ray_hit(tris, mid, Z);
  return m;
}

std::filesystem::path write(const HousingPiece& p, const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / (p.name + ".stl");
  const Status s = io::write_stl(path.string(), p.mesh.positions, p.mesh.indices, p.name);
  REQUIRE(s.ok());
  return path;
}

void check_closed(const std::vector<Triangle>& tris, const std::string& name) {
  const Closure c = closure(tris);
  INFO(name << ": " << c.triangles << " triangles, " << c.edges << " edges, volume " << c.volume_mm3
            << " mm3");
  CHECK(c.triangles > 100);
  CHECK(c.bad_edges == 0);
  CHECK(c.degenerate == 0);
  CHECK(c.volume_mm3 > 0);
  CHECK(3 * c.triangles == 2 * c.edges);  // closed: every edge has two triangles
}

// The DIY kit's bodies, made once for all the cases below (each takes about a second).
const std::vector<HousingPiece>& diy_pieces();

Kit diy_kit() {
  Result<Kit> kit = io::read_kit((test::source_dir() / "assets/kits/diy.json").string());
  REQUIRE(kit.ok());
  return *kit;
}

const std::vector<HousingPiece>& diy_pieces() {
  static const std::vector<HousingPiece> pieces = [] {
    std::vector<HousingPiece> out = joint_housings();
    for (const SplitterType& type : diy_kit().splitters) {
      Result<HousingPiece> p = splitter_housing(type);
      if (p.ok()) out.push_back(std::move(*p));
    }
    return out;
  }();
  return pieces;
}

}  // namespace

TEST_CASE("part_housings: invalid kits and splitter types are errors naming the type", "[part_housings]") {
  CHECK_FALSE(io::parse_kit("{\"format\": \"tangible-kit\"", "broken.json").ok());
  CHECK_FALSE(io::read_kit((test::source_dir() / "assets/kits/no-such-kit.json").string()).ok());

  SplitterType none{"none", 1, {}, {}};
  Result<HousingPiece> r = splitter_housing(none);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().find("'none'") != std::string::npos);

  SplitterType mismatched{"M", 1, {Eigen::Vector3d::UnitX()}, {}};
  CHECK(splitter_housing(mismatched).error().find("twists") != std::string::npos);
  SplitterType long_dir{"L", 1, {Eigen::Vector3d(2, 0, 0)}, {0.0}};
  CHECK(splitter_housing(long_dir).error().find("unit vector") != std::string::npos);
  SplitterType nan_dir{"N", 1, {Eigen::Vector3d(std::nan(""), 0, 0)}, {0.0}};
  CHECK_FALSE(splitter_housing(nan_dir).ok());
  SplitterType back{"B", 1, {-Eigen::Vector3d::UnitX()}, {0.0}};
  CHECK(splitter_housing(back).error().find("back into the inlet") != std::string::npos);

  // The paper's 5-way points to all four sides: no room for the DIY board.
  Result<Kit> paper = io::read_kit((test::source_dir() / "assets/kits/default.json").string());
  REQUIRE(paper.ok());
  REQUIRE(paper->splitters.at(0).name == "5-way");
  const Result<HousingPiece> five = splitter_housing(paper->splitters[0], {}, 1.0);
  REQUIRE_FALSE(five.ok());
  CHECK(five.error().find("'5-way'") != std::string::npos);
  CHECK(five.error().find("board") != std::string::npos);
}

TEST_CASE("write_stl: unwritable folders and bad indices are errors naming the file", "[part_housings]") {
  const std::filesystem::path dir = test::scratch_dir("stl_write_invalid");
  const std::filesystem::path not_a_folder = dir / "file.txt";
  std::ofstream(not_a_folder) << "x";
  const std::vector<Eigen::Vector3f> p{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::string bad_path = (not_a_folder / "part.stl").string();
  const Status unwritable = io::write_stl(bad_path, p, {0, 1, 2});
  REQUIRE_FALSE(unwritable.ok());
  CHECK(unwritable.error().find(bad_path) != std::string::npos);
  const Status out_of_range = io::write_stl((dir / "a.stl").string(), p, {0, 1, 3});
  REQUIRE_FALSE(out_of_range.ok());
  CHECK(out_of_range.error().find("a.stl") != std::string::npos);
  CHECK_FALSE(io::write_stl((dir / "b.stl").string(), p, {0, 1}).ok());

  // A valid triangle: 84 + 50 bytes, header never read as ASCII STL.
  REQUIRE(io::write_stl((dir / "c.stl").string(), p, {0, 1, 2}, "solid looking header").ok());
  CHECK(std::filesystem::file_size(dir / "c.stl") == 134);
  std::ifstream in(dir / "c.stl", std::ios::binary);
  char head[5];
  in.read(head, 5);
  CHECK(std::string(head, 5) != "solid");
}

// The three cases on the 0.5 mm bodies take minutes under the sanitizers: the sanitized build runs the
// same meshing on a 2 mm grid instead (the next case), the Release suite both.
TEST_CASE("part_housings: on a coarse 2 mm grid every written body is still closed", "[part_housings]") {
  const std::filesystem::path dir = test::scratch_dir("part_housings_coarse");
  std::vector<HousingPiece> pieces = joint_housings({}, 2.0);
  for (const SplitterType& type : diy_kit().splitters) {
    Result<HousingPiece> p = splitter_housing(type, {}, 2.0);
    REQUIRE(p.ok());
    pieces.push_back(std::move(*p));
  }
  REQUIRE(pieces.size() == 4 + 3);
  for (const HousingPiece& p : pieces) check_closed(read_stl(write(p, dir)), p.name);
}

TEST_CASE("part_housings: every written body is closed, consistently wound, of positive volume",
          "[part_housings][release]") {
  const std::filesystem::path dir = test::scratch_dir("part_housings_closed");
  const std::vector<HousingPiece>& pieces = diy_pieces();
  REQUIRE(pieces.size() == 4 + 3);  // every DIY splitter type could be built
  for (const HousingPiece& p : pieces) check_closed(read_stl(write(p, dir)), p.name);
}

TEST_CASE("part_housings: each splitter's outlet faces lie on the kit's outlet axes within 1 degree",
          "[part_housings][release]") {
  const std::filesystem::path dir = test::scratch_dir("part_housings_outlets");
  const PartDimensions dims;
  const Eigen::Vector3d hub(dims.splitter_inlet_to_centre, 0, 0);
  for (const SplitterType& type : diy_kit().splitters) {
    const HousingPiece* p = nullptr;
    for (const HousingPiece& q : diy_pieces())
      if (q.name == "splitter_" + type.name) p = &q;
    REQUIRE(p != nullptr);
    const std::vector<Triangle> tris = read_stl(write(*p, dir));
    // Flat faces whose plane lies splitter_centre_to_outlet from the hub: the outlets' end faces. Their
    // normal is the outlet's axis, recovered from the geometry alone.
    struct Face {
      Eigen::Vector3d normal_sum = Eigen::Vector3d::Zero(), centroid_sum = Eigen::Vector3d::Zero();
      double area = 0;
    };
    std::vector<Face> faces;
    for (const Triangle& t : tris) {
      const Eigen::Vector3d a = t[0].cast<double>(), b = t[1].cast<double>(), c = t[2].cast<double>();
      const Eigen::Vector3d cross = (b - a).cross(c - a);
      const double area = 0.5 * cross.norm();
      if (area <= 0) continue;
      const Eigen::Vector3d n = cross.normalized(), centroid = (a + b + c) / 3;
      if (std::abs((centroid - hub).dot(n) - dims.splitter_centre_to_outlet) > 0.05) continue;
      Face* into = nullptr;
      for (Face& f : faces)
        if (f.normal_sum.normalized().dot(n) > std::cos(2.0 * std::numbers::pi / 180)) into = &f;
      if (!into) into = &faces.emplace_back();
      into->normal_sum += area * n;
      into->centroid_sum += area * centroid;
      into->area += area;
    }
    std::vector<Eigen::Vector3d> axes;
    for (const Face& f : faces)
      if (f.area > 50.0) axes.push_back(f.normal_sum.normalized());  // an end face is ~113 mm^2 (6 mm radius)
    INFO("splitter " << type.name);
    REQUIRE(axes.size() == type.outlet_directions.size());
    for (const Eigen::Vector3d& d : type.outlet_directions) {
      double best = 180;
      for (const Eigen::Vector3d& axis : axes)
        best = std::min(best,
                        std::acos(std::clamp(axis.dot(d.normalized()), -1.0, 1.0)) * 180 / std::numbers::pi);
      INFO("outlet direction " << d.transpose() << ": nearest end-face normal " << best << " degrees");
      CHECK(best < 1.0);
    }
  }
}

TEST_CASE("part_housings: pocket sizes in the mesh match the table of docs/hardware-diy.md",
          "[part_housings][release]") {
  // The table "Pockets" of docs/hardware-diy.md: width x height x depth, mm.
  struct Expected {
    double a, b, depth;
    int count;
  };
  const std::map<std::string, Expected> table = {
      {"board", {12.4, 38.4, 54.4, 4}},  // one per joint (inlet half) and per splitter (3 types)
      {"sensor", {9.4, 9.4, 2.0, 3}},    // AS5600 board (9 x 9 mm), one per joint angle
      {"magnet", {6.2, 6.2, 3.1, 3}},    // diametric magnet 6 x 2.5, face 0.6 mm below the rim
  };
  const std::filesystem::path dir = test::scratch_dir("part_housings_pockets");
  const std::vector<HousingPiece>& pieces = diy_pieces();
  REQUIRE(pieces.size() == 4 + 3);
  std::map<std::string, int> seen;
  for (const HousingPiece& p : pieces) {
    const std::vector<Triangle> tris = read_stl(write(p, dir));
    for (const HousingPocket& k : p.pockets) {
      const std::string kind = k.name.substr(0, k.name.find(' '));
      REQUIRE(table.count(kind) == 1);
      const Expected& e = table.at(kind);
      ++seen[kind];
      const Measured m = measure(tris, k, e.depth);
      INFO(p.name << " / " << k.name << ": measured " << m.width << " x " << m.height << " x " << m.depth
                  << " (floor " << m.floor << ", rim " << m.rim << ")");
      const double lateral_tol = k.cylinder ? 0.1 : 0.01;  // round pockets are polygons of the 0.5 mm grid
      const double lo = std::min(m.width, m.height), hi = std::max(m.width, m.height);
      CHECK(std::abs(lo - std::min(e.a, e.b)) < lateral_tol);
      CHECK(std::abs(hi - std::max(e.a, e.b)) < lateral_tol);
      CHECK(std::abs(m.depth - e.depth) < 0.01);
      CHECK(m.opening_clear > e.depth / 2 + 0.5);  // open: nothing closes it at the rim
    }
  }
  for (const auto& [kind, e] : table) CHECK(seen[kind] == e.count);
}

namespace {

// The joint's pieces placed as core/device/device_layout.cpp places them: the cap in the inlet frame, the
// inlet half turned by Rx(twist1), the cross at the pivot turned by Rz(bend_a), the outlet half by
// Ry(bend_b).
std::map<std::string, Eigen::Isometry3d> joint_piece_placements(const JointAngles& a,
                                                                const PartDimensions& dims) {
  std::map<std::string, Eigen::Isometry3d> at;
  at["joint_inlet_cap"] = Eigen::Isometry3d::Identity();
  at["joint_inlet_half"] = Eigen::Isometry3d(Eigen::AngleAxisd(a.twist1, Eigen::Vector3d::UnitX()));
  at["joint_cross"] = at["joint_inlet_half"] * Eigen::Translation3d(dims.joint_inlet_to_pivot, 0, 0) *
                      Eigen::AngleAxisd(a.bend_a, Eigen::Vector3d::UnitZ());
  at["joint_outlet_half"] = at["joint_cross"] * Eigen::AngleAxisd(a.bend_b, Eigen::Vector3d::UnitY());
  return at;
}

}  // namespace

TEST_CASE(
    "part_housings: every magnet sits 1.0 to 2.0 mm from its sensor's chip, on its axis, straight and at "
    "both stops of each angle",
    "[part_housings]") {
  const Kit kit = diy_kit();
  const PartDimensions dims;
  // Pocket frames do not depend on the grid: a coarse one is enough here.
  const std::vector<HousingPiece> pieces = joint_housings(dims, 2.0);
  struct Found {
    std::string piece;
    HousingPocket pocket;
  };
  std::map<std::string, Found> pockets;  // by pocket name
  for (const HousingPiece& p : pieces)
    for (const HousingPocket& k : p.pockets) pockets[k.name] = {p.name, k};
  // The poses: straight, then each angle of the kit's joint at its two stops with the others at 0.
  std::vector<std::pair<std::string, JointAngles>> poses = {{"straight", {}}};
  const char* names[3] = {"twist1", "bend_a", "bend_b"};
  for (int i = 0; i < 3; ++i) {
    REQUIRE(kit.joint.has_angle[i]);
    REQUIRE(std::isfinite(kit.joint.min_angle[i]));
    REQUIRE(std::isfinite(kit.joint.max_angle[i]));
    for (double stop : {kit.joint.min_angle[i], kit.joint.max_angle[i]}) {
      JointAngles a;
      (i == 0 ? a.twist1 : i == 1 ? a.bend_a : a.bend_b) = stop;
      poses.push_back({std::string(names[i]) + " at " + std::to_string(stop * 180 / std::numbers::pi), a});
    }
  }
  int pairs = 0;
  for (const auto& [pose, angles] : poses) {
    const std::map<std::string, Eigen::Isometry3d> at = joint_piece_placements(angles, dims);
    for (const char* angle : names) {
      const std::string magnet_name = std::string("magnet ") + angle,
                        sensor_name = std::string("sensor ") + angle;
      INFO("pose " << pose << ", " << angle);
      REQUIRE(pockets.count(magnet_name) == 1);
      REQUIRE(pockets.count(sensor_name) == 1);
      const Found& m = pockets[magnet_name];
      const Found& s = pockets[sensor_name];
      CHECK(m.piece != s.piece);  // they move against each other
      // The magnet lies on its pocket's floor; the PCB on the sensor pocket's floor, chip side out.
      const Eigen::Isometry3d mf = at.at(m.piece) * m.pocket.frame, sf = at.at(s.piece) * s.pocket.frame;
      const Eigen::Vector3d magnet_face = mf * Eigen::Vector3d(0, 0, HousingFits::kMagnetThickness);
      const Eigen::Vector3d chip_face =
          sf * Eigen::Vector3d(0, 0, HousingFits::kSensorPcb + HousingFits::kSensorChipHeight);
      const Eigen::Vector3d sensor_out = sf.linear().col(2), magnet_out = mf.linear().col(2);
      const double gap = (magnet_face - chip_face).dot(sensor_out);
      const double off_axis = ((magnet_face - chip_face) - gap * sensor_out).norm();
      INFO("gap " << gap << " mm, off axis " << off_axis << " mm, faces at " << magnet_out.dot(sensor_out));
      CHECK(gap >= 1.0);
      CHECK(gap <= 2.0);
      CHECK(off_axis < 0.25);                       // the AS5600's centring tolerance
      CHECK(magnet_out.dot(sensor_out) < -0.9999);  // face to face
      // The pockets themselves: the magnet fits below its rim, the PCB below the sensor pocket's rim.
      CHECK(m.pocket.size.z() >= HousingFits::kMagnetThickness);
      CHECK(s.pocket.size.z() >= HousingFits::kSensorPcb);
      ++pairs;
    }
  }
  CHECK(pairs == 3 * 7);
}

TEST_CASE(
    "part_housings: each bend's pin bore and insert hole lie on its hinge axis at every stop, measure their "
    "diameters in the mesh, and sit at the arm end opposite the magnet",
    "[part_housings][release]") {
  const Kit kit = diy_kit();
  const PartDimensions dims;
  const JointHousingLayout L;
  const std::vector<HousingPiece> pieces = joint_housings(dims, 0.5);
  std::map<std::string, std::pair<const HousingPiece*, HousingBore>> bores;
  std::map<std::string, std::pair<const HousingPiece*, HousingPocket>> magnets;
  for (const HousingPiece& p : pieces) {
    for (const HousingBore& b : p.bores)
      if (b.name.rfind("wire", 0) != 0) bores[b.name] = {&p, b};
    for (const HousingPocket& k : p.pockets)
      if (k.name.rfind("magnet", 0) == 0) magnets[k.name] = {&p, k};
  }
  REQUIRE(bores.size() == 4);
  const std::filesystem::path dir = test::scratch_dir("part_housings_bores");
  for (const char* angle : {"bend_a", "bend_b"}) {
    INFO(angle);
    const std::string pin_name = std::string("pin ") + angle, insert_name = std::string("insert ") + angle;
    REQUIRE(bores.count(pin_name) == 1);
    REQUIRE(bores.count(insert_name) == 1);
    const auto& [pin_piece, pin] = bores.at(pin_name);
    const auto& [insert_piece, insert] = bores.at(insert_name);
    CHECK(pin_piece->name == (std::string(angle) == "bend_a" ? "joint_inlet_half" : "joint_outlet_half"));
    CHECK(insert_piece->name == "joint_cross");
    CHECK(pin.diameter == L.pin_bore);
    CHECK(insert.diameter == L.insert_hole);
    // Diameters in the written meshes: rays from the axis, half-way down each hole.
    for (const auto& [piece, bore] : {std::pair{pin_piece, pin}, std::pair{insert_piece, insert}}) {
      const std::vector<Triangle> tris = read_stl(write(*piece, dir));
      const Eigen::Vector3d mid = bore.frame * Eigen::Vector3d(0, 0, bore.length / 2);
      double sum = 0;
      for (int i = 0; i < 12; ++i) {
        const double t = 2 * std::numbers::pi * (i + 0.37) / 12;
        sum += ray_hit(tris, mid, bore.frame.linear() * Eigen::Vector3d(std::cos(t), std::sin(t), 0));
      }
      INFO(bore.name << ": measured diameter " << 2 * sum / 12);
      CHECK(std::abs(2 * sum / 12 - bore.diameter) < 0.1);
    }
    // The pin's bore, the washer gap and the insert's hole line up at the straight pose and both stops of
    // both bends (the pin stays on the hinge axis, which both pieces turn about).
    for (double a : {0.0, kit.joint.min_angle[1], kit.joint.max_angle[1]})
      for (double b : {0.0, kit.joint.min_angle[2], kit.joint.max_angle[2]}) {
        const std::map<std::string, Eigen::Isometry3d> at = joint_piece_placements({0, a, b, 0}, dims);
        const Eigen::Isometry3d p = at.at(pin_piece->name) * pin.frame,
                                q = at.at("joint_cross") * insert.frame;
        const Eigen::Vector3d axis = p.linear().col(2), d = q.translation() - p.translation();
        CHECK(axis.dot(q.linear().col(2)) > 1 - 1e-9);  // same direction, into the cross
        CHECK((d - d.dot(axis) * axis).norm() < 1e-6);  // on one line
        // Along it: cheek (pin_cheek), washer gap, then the insert's hole.
        CHECK(d.dot(axis) == Approx(L.pin_cheek + L.washer_gap).margin(1e-9));
      }
    // No magnet where the pin goes: the magnet of this bend sits in the other end of the same arm, and
    // every magnet pocket keeps 1 mm or more of plastic from the insert's hole.
    const auto& [magnet_piece, magnet] = magnets.at(std::string("magnet ") + angle);
    CHECK(magnet_piece->name == "joint_cross");
    const Eigen::Vector3d in_axis = insert.frame.linear().col(2);
    CHECK(magnet.frame.linear().col(2).dot(in_axis) > 0.9999);  // the pocket opens away from the pin
    for (const auto& [name, m] : magnets) {
      if (m.first->name != "joint_cross") continue;
      // Samples of the hole's surface (side and end) against the pocket, a solid cylinder: signed
      // distance, < 0 inside it.
      const Eigen::Vector3d o = m.second.frame.translation(), mz_axis = m.second.frame.linear().col(2);
      const double pocket_depth = m.second.size.z(), pocket_radius = m.second.size.x() / 2;
      auto to_pocket = [&](const Eigen::Vector3d& p) {
        const Eigen::Vector3d r = p - o;
        const double axial = r.dot(mz_axis), radial = (r - axial * mz_axis).norm();
        const double da = std::max(-axial, axial - pocket_depth), dr = radial - pocket_radius;
        return std::hypot(std::max(da, 0.0), std::max(dr, 0.0)) + std::min(std::max(da, dr), 0.0);
      };
      double nearest = 1e9;
      const double R = insert.diameter / 2;
      for (int k = 0; k < 48; ++k) {
        const double t = 2 * std::numbers::pi * k / 48;
        for (int i = 0; i <= 60; ++i)  // side
          nearest =
              std::min(nearest, to_pocket(insert.frame * Eigen::Vector3d(R * std::cos(t), R * std::sin(t),
                                                                         insert.length * i / 60.0)));
        for (int i = 0; i <= 10; ++i)  // end
          nearest = std::min(
              nearest, to_pocket(insert.frame * Eigen::Vector3d(R * i / 10 * std::cos(t),
                                                                R * i / 10 * std::sin(t), insert.length)));
      }
      INFO(insert.name << " to " << name << ": " << nearest << " mm of plastic (at least)");
      CHECK(nearest >= 1.0);
    }
  }
}

namespace {

// Signed clearance between two closed meshes, sampled at the vertices of each against the other: > 0 the
// distance between them (capped at kClearanceReach), < 0 how deep the deepest vertex of one lies inside
// the other. Vertices only: on the 1 mm grid used here an edge can cross a face between vertices by at
// most about a cell's sag, far below the overlaps this finds.
constexpr double kClearanceReach = 1.0;  // mm

struct ClearanceBody {
  std::vector<Eigen::Vector3d> verts;  // piece frame, mm
  std::vector<std::array<Eigen::Vector3d, 3>> tris;
  static constexpr double kCell = 2.0;                   // mm, both grids
  std::unordered_map<int64_t, std::vector<int>> near;    // 3D cells -> triangles within reach
  std::unordered_map<int64_t, std::vector<int>> column;  // (y, z) cells -> triangles over them
  static int64_t cell_id(int i, int j, int k) {
    return ((static_cast<int64_t>(i) + 4096) << 26) | ((static_cast<int64_t>(j) + 4096) << 13) | (k + 4096);
  }

  explicit ClearanceBody(const PartMesh& m) {
    for (const Eigen::Vector3f& p : m.positions) verts.push_back(p.cast<double>());
    for (size_t i = 0; i < m.indices.size(); i += 3)
      tris.push_back({verts[m.indices[i]], verts[m.indices[i + 1]], verts[m.indices[i + 2]]});
    for (int t = 0; t < static_cast<int>(tris.size()); ++t) {
      Eigen::AlignedBox3d b;
      for (const Eigen::Vector3d& p : tris[t]) b.extend(p);
      const Eigen::Vector3i lo = key(b.min() - Eigen::Vector3d::Constant(kClearanceReach));
      const Eigen::Vector3i hi = key(b.max() + Eigen::Vector3d::Constant(kClearanceReach));
      for (int i = lo.x(); i <= hi.x(); ++i)
        for (int j = lo.y(); j <= hi.y(); ++j)
          for (int k = lo.z(); k <= hi.z(); ++k) near[cell_id(i, j, k)].push_back(t);
      const Eigen::Vector3i clo = key(b.min()), chi = key(b.max());
      for (int j = clo.y(); j <= chi.y(); ++j)
        for (int k = clo.z(); k <= chi.z(); ++k) column[cell_id(0, j, k)].push_back(t);
    }
  }
  static Eigen::Vector3i key(const Eigen::Vector3d& p) { return (p / kCell).array().floor().cast<int>(); }

  // Ray parity along +x (the ray's y and z nudged off the grid so that it meets no edge exactly).
  bool inside(Eigen::Vector3d p) const {
    p.y() += 1.234567e-4;
    p.z() += 2.345678e-4;
    const Eigen::Vector3i c = key(p);
    auto it = column.find(cell_id(0, c.y(), c.z()));
    if (it == column.end()) return false;
    int crossings = 0;
    for (int t : it->second) {
      const auto& [a, b, q] = tris[t];
      const double d = (b.y() - a.y()) * (q.z() - a.z()) - (q.y() - a.y()) * (b.z() - a.z());
      if (std::abs(d) < 1e-12) continue;
      const double u = ((p.y() - a.y()) * (q.z() - a.z()) - (q.y() - a.y()) * (p.z() - a.z())) / d;
      const double v = ((b.y() - a.y()) * (p.z() - a.z()) - (p.y() - a.y()) * (b.z() - a.z())) / d;
      if (u < 0 || v < 0 || u + v > 1) continue;
      if (a.x() + u * (b.x() - a.x()) + v * (q.x() - a.x()) > p.x()) ++crossings;
    }
    return crossings % 2 == 1;
  }

  // Distance to the surface, capped at kClearanceReach.
  double distance(const Eigen::Vector3d& p) const {
    const Eigen::Vector3i c = key(p);
    auto it = near.find(cell_id(c.x(), c.y(), c.z()));
    double best = kClearanceReach;
    if (it == near.end()) return best;
    for (int t : it->second) best = std::min(best, (p - closest_on_triangle(p, tris[t])).norm());
    return best;
  }

  // Ericson, Real-Time Collision Detection, 5.1.5.
  static Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p,
                                             const std::array<Eigen::Vector3d, 3>& t) {
    const Eigen::Vector3d &a = t[0], &b = t[1], &c = t[2];
    const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return a;
    const Eigen::Vector3d bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
    const Eigen::Vector3d cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
    const double denom = 1 / (va + vb + vc);
    return a + ab * (vb * denom) + ac * (vc * denom);
  }
};

// Signed clearance between bodies a (placed by `at_a`) and b (by `at_b`), both directions, and where (the
// worst vertex, in the frame both placements map to).
struct Clearance {
  double mm = kClearanceReach;
  Eigen::Vector3d where = Eigen::Vector3d::Zero();
};
Clearance signed_clearance_at(const ClearanceBody& a, const Eigen::Isometry3d& at_a, const ClearanceBody& b,
                              const Eigen::Isometry3d& at_b) {
  Clearance out;
  auto one_way = [&](const ClearanceBody& from, const Eigen::Isometry3d& from_at, const ClearanceBody& to,
                     const Eigen::Isometry3d& to_at) {
    const Eigen::Isometry3d into = to_at.inverse() * from_at;
    for (const Eigen::Vector3d& v : from.verts) {
      const Eigen::Vector3d p = into * v;
      const double d = to.distance(p);
      const double c = to.inside(p) ? -d : d;
      if (c < out.mm) out = {c, from_at * v};
    }
  };
  one_way(a, at_a, b, at_b);
  one_way(b, at_b, a, at_a);
  return out;
}
double signed_clearance(const ClearanceBody& a, const Eigen::Isometry3d& at_a, const ClearanceBody& b,
                        const Eigen::Isometry3d& at_b) {
  return signed_clearance_at(a, at_a, b, at_b).mm;
}

}  // namespace

TEST_CASE("part_housings: the clearance measure finds a known gap and a known overlap between two caps",
          "[part_housings]") {
  // The cap is the cylinder x in [0, 4], radius 8.5: a copy moved along x by 4.5 leaves a 0.5 mm gap between
  // flat faces, one moved by 3.5 sinks 0.5 mm into it, one moved by 6 is out of reach (2 mm > 1 mm).
  const std::vector<HousingPiece> pieces = joint_housings({}, 1.0);
  const ClearanceBody cap(pieces.at(0).mesh);
  REQUIRE(pieces.at(0).name == "joint_inlet_cap");
  const Eigen::Isometry3d here = Eigen::Isometry3d::Identity();
  CHECK(signed_clearance(cap, here, cap, Eigen::Isometry3d(Eigen::Translation3d(4.5, 0, 0))) ==
        Approx(0.5).margin(0.01));
  CHECK(signed_clearance(cap, here, cap, Eigen::Isometry3d(Eigen::Translation3d(3.5, 0, 0))) ==
        Approx(-0.5).margin(0.01));
  CHECK(signed_clearance(cap, here, cap, Eigen::Isometry3d(Eigen::Translation3d(6.0, 0, 0))) ==
        kClearanceReach);
  // Sideways, across the curved face: centres 17.6 mm apart leave 0.6 mm between the two cylinders, within
  // the polygon's sag on a 1 mm grid (1^2 / (8 x 8.5) = 0.015 mm, both sides).
  CHECK(signed_clearance(cap, here, cap, Eigen::Isometry3d(Eigen::Translation3d(0, 17.6, 0))) ==
        Approx(0.6).margin(0.05));
}

namespace {

// The poses the clearance is checked at: straight, both kit stops of each angle, the four corners of the two
// bends, and every 15 degrees of bend a x bend b between the stops (the stops in between too: a piece
// could pass through another between two stops).
std::vector<std::pair<std::string, JointAngles>> clearance_poses(const Kit& kit) {
  std::vector<std::pair<std::string, JointAngles>> poses = {{"straight", {}}};
  const double a_lo = kit.joint.min_angle[1], a_hi = kit.joint.max_angle[1];
  const double b_lo = kit.joint.min_angle[2], b_hi = kit.joint.max_angle[2];
  for (double t : {kit.joint.min_angle[0], kit.joint.max_angle[0]})
    poses.push_back({"twist1 stop", {t, 0, 0, 0}});
  for (double a : {a_lo, a_hi}) poses.push_back({"bend_a stop", {0, a, 0, 0}});
  for (double b : {b_lo, b_hi}) poses.push_back({"bend_b stop", {0, 0, b, 0}});
  for (double a : {a_lo, a_hi})
    for (double b : {b_lo, b_hi}) poses.push_back({"both bends at stops", {0, a, b, 0}});
  const double step = 15 * std::numbers::pi / 180;
  for (double a = a_lo; a <= a_hi + 1e-9; a += step)
    for (double b = b_lo; b <= b_hi + 1e-9; b += step) poses.push_back({"between the stops", {0, a, b, 0}});
  return poses;
}

// The joint's pairs of pieces that move against each other.
constexpr std::pair<const char*, const char*> kMovingPairs[] = {{"joint_inlet_cap", "joint_inlet_half"},
                                                                {"joint_inlet_half", "joint_cross"},
                                                                {"joint_cross", "joint_outlet_half"},
                                                                {"joint_inlet_half", "joint_outlet_half"}};

struct WorstClearance {
  Clearance clearance;
  std::string where;  // pose and pair
  int below = 0;      // checks under 0.2 mm
  int checks = 0;
};

WorstClearance joint_clearance(const std::vector<HousingPiece>& pieces, const Kit& kit,
                               const PartDimensions& dims) {
  std::map<std::string, ClearanceBody> body;
  for (const HousingPiece& p : pieces) body.emplace(p.name, ClearanceBody(p.mesh));
  WorstClearance worst;
  for (const auto& [pose, angles] : clearance_poses(kit)) {
    const std::map<std::string, Eigen::Isometry3d> at = joint_piece_placements(angles, dims);
    for (const auto& [a, b] : kMovingPairs) {
      const Clearance c = signed_clearance_at(body.at(a), at.at(a), body.at(b), at.at(b));
      ++worst.checks;
      if (c.mm < 0.2) ++worst.below;
      if (c.mm < worst.clearance.mm || worst.where.empty()) {
        std::ostringstream text;
        text << pose << " (" << angles.twist1 * 180 / std::numbers::pi << ", "
             << angles.bend_a * 180 / std::numbers::pi << ", " << angles.bend_b * 180 / std::numbers::pi
             << " degrees): " << a << " / " << b << " at (" << c.where.transpose() << ") in the inlet frame";
        worst.clearance = c;
        worst.where = text.str();
      }
    }
  }
  return worst;
}

}  // namespace

// The test issue 31 asks for (docs/hardware-diy.md, "How the joint's pieces clear each other"), on the
// bodies without their printed stops (which touch at the stops by design: the next case).
TEST_CASE(
    "part_housings: the joint's pieces that move against each other keep 0.2 mm, straight, at the stops and "
    "between them, and with the 23 mm sensor modules they do not",
    "[part_housings][release]") {
  const Kit kit = diy_kit();
  const PartDimensions dims;
  JointHousingLayout no_stops;
  no_stops.stops = false;
  // Invalid first: the same fork sized for the 23 x 23 mm modules (the first layout's sensor plates) enters
  // the board bay, as that layout did.
  JointHousingLayout modules = no_stops;
  modules.sensor_side = 23.4;
  modules.cheek_radius = 23.4 / 2 + 1.2;
  const WorstClearance big = joint_clearance(joint_housings(dims, 1.0, modules), kit, dims);
  INFO("23 mm modules: worst " << big.clearance.mm << " mm, " << big.where << "; " << big.below << " of "
                               << big.checks << " checks under 0.2 mm");
  WARN("23 mm modules: worst " << big.clearance.mm << " mm, " << big.where << "; " << big.below << " of "
                               << big.checks << " checks under 0.2 mm");
  CHECK(big.clearance.mm < 0.0);
  CHECK(big.below > 10);

  const WorstClearance w = joint_clearance(joint_housings(dims, 1.0, no_stops), kit, dims);
  INFO("worst " << w.clearance.mm << " mm, " << w.where << "; " << w.below << " of " << w.checks
                << " checks under 0.2 mm");
  CHECK(w.checks == 4 * (1 + 6 + 4 + 11 * 11));
  CHECK(w.below == 0);
  CHECK(w.clearance.mm >= 0.2);
  WARN("joint clearance: worst " << w.clearance.mm << " mm, " << w.where);
}

TEST_CASE(
    "part_housings: the printed stops meet face to face at the kit's limits of both bends, and nothing else "
    "comes within 0.2 mm",
    "[part_housings][release]") {
  const Kit kit = diy_kit();
  const PartDimensions dims;
  const std::vector<HousingPiece> pieces = joint_housings(dims, 1.0);  // with stops
  std::map<std::string, ClearanceBody> body;
  for (const HousingPiece& p : pieces) body.emplace(p.name, ClearanceBody(p.mesh));
  const double deg = std::numbers::pi / 180;
  struct Hinge {
    const char* angle;
    int index;  // in JointAngles / the kit's limits
    const char* a;
    const char* b;
    Eigen::Vector3d axis;  // in the pivot frame
  };
  const Hinge hinges[2] = {{"bend_a", 1, "joint_inlet_half", "joint_cross", Eigen::Vector3d::UnitZ()},
                           {"bend_b", 2, "joint_cross", "joint_outlet_half", Eigen::Vector3d::UnitY()}};
  auto clearance = [&](const Hinge& h, double angle) {
    JointAngles a;
    (h.index == 1 ? a.bend_a : a.bend_b) = angle;
    const std::map<std::string, Eigen::Isometry3d> at = joint_piece_placements(a, dims);
    return signed_clearance_at(body.at(h.a), at.at(h.a), body.at(h.b), at.at(h.b));
  };
  for (const Hinge& h : hinges) {
    for (int side = 0; side < 2; ++side) {
      const double stop = side == 0 ? kit.joint.min_angle[h.index] : kit.joint.max_angle[h.index];
      const double inward = side == 0 ? 1.0 : -1.0;
      const Clearance at_stop = clearance(h, stop), before = clearance(h, stop + 3 * inward * deg),
                      beyond = clearance(h, stop - 2 * inward * deg);
      // Where they touch, in the pivot frame: the stops' radius round the hinge (4.6 to 6.3 mm).
      const Eigen::Vector3d p = at_stop.where - Eigen::Vector3d(dims.joint_inlet_to_pivot, 0, 0);
      const double radius =
          (p - p.dot(h.axis) * h.axis).norm();  // a = 0 or b = 0: the cross frame is the pivot's
      INFO(h.angle << " stop " << stop / deg << " degrees: " << at_stop.mm << " mm at radius " << radius
                   << " (pivot frame " << p.transpose() << "); 3 degrees before " << before.mm
                   << " mm, 2 beyond " << beyond.mm << " mm");
      WARN(h.angle << " stop " << stop / deg << ": " << at_stop.mm << " mm at radius " << radius
                   << ", 3 degrees before " << before.mm << ", 2 beyond " << beyond.mm);
      CHECK(std::abs(at_stop.mm) < 0.05);  // face to face
      CHECK(radius > 4.5);
      CHECK(radius < 6.5);
      CHECK(before.mm >= 0.2);
      CHECK(beyond.mm < -0.05);  // the lug would be in the block
    }
  }
  // Everything else keeps its 0.2 mm: all pairs at every pose of the clearance case, the bends' stops taken
  // 3 degrees in.
  Kit inside = kit;
  for (int i : {1, 2}) {
    inside.joint.min_angle[i] += 3 * deg;
    inside.joint.max_angle[i] -= 3 * deg;
  }
  const WorstClearance w = joint_clearance(pieces, inside, dims);
  INFO("worst " << w.clearance.mm << " mm, " << w.where);
  WARN("with stops, 3 degrees inside them: worst " << w.clearance.mm << " mm, " << w.where);
  CHECK(w.below == 0);
}

TEST_CASE(
    "part_housings: each wire channel of the inlet half runs from its sensor's pocket into the board's, "
    "walled all the way",
    "[part_housings][release]") {
  const std::vector<HousingPiece> pieces = joint_housings({}, 0.5);
  const HousingPiece& in = pieces.at(1);
  REQUIRE(in.name == "joint_inlet_half");
  std::map<std::string, HousingPocket> pocket;
  for (const HousingPocket& k : in.pockets) pocket[k.name] = k;
  // Inside a box pocket (its frame: floor centre, +z out), grown by `margin` mm.
  auto in_pocket = [](const HousingPocket& k, const Eigen::Vector3d& p, double margin = 0.0) {
    const Eigen::Vector3d q = k.frame.inverse() * p;
    return std::abs(q.x()) < k.size.x() / 2 + margin && std::abs(q.y()) < k.size.y() / 2 + margin &&
           q.z() > -margin && q.z() < k.size.z() + margin;
  };
  const ClearanceBody solid(in.mesh);
  int channels = 0;
  for (const HousingBore& b : in.bores) {
    if (b.name.rfind("wire ", 0) != 0) continue;
    ++channels;
    const std::string angle = b.name.substr(5);
    INFO(b.name);
    REQUIRE(pocket.count("sensor " + angle) == 1);
    CHECK(b.diameter >= 3 * 0.6);  // three 28 AWG silicone leads (about 0.9 mm each) side by side... at least
    const Eigen::Vector3d start = b.frame.translation(), end = b.frame * Eigen::Vector3d(0, 0, b.length);
    // The channel opens into the sensor's pocket: its axis, or its side nearest the pocket's floor.
    const HousingPocket& sensor = pocket.at("sensor " + angle);
    CHECK((in_pocket(sensor, start) ||
           in_pocket(sensor, start + b.diameter / 2 * sensor.frame.linear().col(2))));
    CHECK(in_pocket(pocket.at("board"), end));
    // Walled: a ring 0.3 mm outside the channel lies in plastic or in one of the two pockets, along its
    // whole length (no break-out through an outer face). Tried once with the +z cheek's back wall 1.5 mm
    // instead of 2.0 (0.4 mm of wall over the channel, under a 0.5 mm cell): 33 of 656 points outside.
    int open = 0, samples = 0;
    for (int i = 0; i <= 40; ++i)
      for (int k = 0; k < 16; ++k) {
        const double t = 2 * std::numbers::pi * k / 16, r = b.diameter / 2 + 0.3;
        const Eigen::Vector3d p =
            b.frame * Eigen::Vector3d(r * std::cos(t), r * std::sin(t), b.length * i / 40.0);
        ++samples;
        // Within a cell (0.5 mm) of a pocket's face the mesh bevels the channel's mouth: not counted.
        if (!solid.inside(p) && !in_pocket(pocket.at("sensor " + angle), p, 0.5) &&
            !in_pocket(pocket.at("board"), p, 0.5)) {
          ++open;
          UNSCOPED_INFO("outside: " << p.transpose());
        }
      }
    INFO(open << " of " << samples << " points round the channel are outside the piece");
    CHECK(open == 0);
  }
  CHECK(channels == 2);  // twist 1 and bend a; bend b's leads cross both hinges (docs/hardware-diy.md)
}
