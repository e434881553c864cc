// Generates the shipped object models of models/objects/ from their exact
// dimensions (models/README.md). Every model is tessellated procedurally so
// that surfaces which meet share their vertices exactly: no boolean
// operations, no slivers at the junctions.
//   graspdb_make_models OUTPUT_DIR
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "graspdb/compiler/error.h"
#include "graspdb/compiler/mesh.h"
#include "graspdb/schema/file_io.h"

namespace {

using Eigen::Vector3d;
using graspdb::compiler::TriangleMesh;

constexpr int kAround = 128;        // facets around every round surface
constexpr double kRowStep = 0.005;  // ring spacing along cylinder axes (m)

// cos and sin of 2 pi k / kAround, exactly symmetric: c[N/2 - k] = -c[k],
// and exact zeros and ones at the quarter turns, so points computed from
// different surfaces' formulas coincide bit for bit.
struct Circle {
  std::vector<double> c, s;
  Circle() : c(kAround), s(kAround) {
    for (int k = 0; k < kAround; ++k) {
      c[size_t(k)] = std::cos(2 * M_PI * k / kAround);
      s[size_t(k)] = std::sin(2 * M_PI * k / kAround);
    }
    for (int k = 0; k < kAround; ++k) {
      if (k % (kAround / 4) == 0) {
        const int q = k / (kAround / 4);
        c[size_t(k)] = (q == 0) ? 1 : (q == 2) ? -1 : 0;
        s[size_t(k)] = (q == 1) ? 1 : (q == 3) ? -1 : 0;
      }
    }
    for (int k = 1; k < kAround / 4; ++k) {  // mirror the first quadrant
      const double ck = c[size_t(k)], sk = s[size_t(k)];
      c[size_t(kAround / 2 - k)] = -ck;
      s[size_t(kAround / 2 - k)] = sk;
      c[size_t(kAround / 2 + k)] = -ck;
      s[size_t(kAround / 2 + k)] = -sk;
      c[size_t(kAround - k)] = ck;
      s[size_t(kAround - k)] = -sk;
    }
  }
  int Wrap(int k) const { return ((k % kAround) + kAround) % kAround; }
  double C(int k) const { return c[size_t(Wrap(k))]; }
  double S(int k) const { return s[size_t(Wrap(k))]; }
};
const Circle kCircle;

class Builder {
 public:
  int Vertex(const Vector3d& p) {
    auto [it, inserted] = index_.emplace(Key(p), int(mesh_.vertices.size()));
    if (inserted) mesh_.vertices.push_back(p);
    return it->second;
  }
  void Triangle(const Vector3d& a, const Vector3d& b, const Vector3d& c) {
    const int ia = Vertex(a), ib = Vertex(b), ic = Vertex(c);
    if (ia == ib || ib == ic || ia == ic) return;  // collapsed at a pole
    mesh_.faces.emplace_back(ia, ib, ic);
  }
  // Triangulates the strip between two polylines (sorted along the strip).
  void Zipper(const std::vector<Vector3d>& a, const std::vector<Vector3d>& b, const std::vector<double>& ta,
              const std::vector<double>& tb) {
    size_t i = 0, j = 0;
    while (i + 1 < a.size() || j + 1 < b.size()) {
      const bool advance_a = j + 1 >= b.size() || (i + 1 < a.size() && ta[i + 1] <= tb[j + 1]);
      if (advance_a) {
        Triangle(a[i], a[i + 1], b[j]);
        ++i;
      } else {
        Triangle(a[i], b[j + 1], b[j]);
        ++j;
      }
    }
  }
  TriangleMesh Take() { return std::move(mesh_); }

 private:
  // Exact positions identify vertices (the Circle table makes shared points
  // bit-identical); -0 and +0 are one.
  static std::tuple<double, double, double> Key(const Vector3d& p) { return {p.x() + 0.0, p.y() + 0.0, p.z() + 0.0}; }
  TriangleMesh mesh_;
  std::map<std::tuple<double, double, double>, int> index_;
};

// Parameter values of one ring column: both ends and the regular rows between.
std::vector<double> Rows(double from, double to) {
  std::vector<double> t = {from};
  for (int i = int(std::floor(from / kRowStep)) + 1; i * kRowStep < to - 1e-9; ++i)
    if (i * kRowStep > from + 1e-9) t.push_back(i * kRowStep);
  t.push_back(to);
  return t;
}

// A cylinder side along axis `axis` (0 x, 1 y, 2 z) where column k covers
// [from(k), to(k)]; radial coordinates use the two other axes in order.
template <typename From, typename To>
void CylinderSide(Builder* b, int axis, double r, From from, To to) {
  auto point = [&](int k, double t) {
    Vector3d p;
    p[axis] = t;
    p[(axis + 1) % 3] = r * kCircle.C(k);
    p[(axis + 2) % 3] = r * kCircle.S(k);
    return p;
  };
  for (int k = 0; k < kAround; ++k) {
    const std::vector<double> ta = Rows(from(k), to(k)), tb = Rows(from(k + 1), to(k + 1));
    std::vector<Vector3d> a, c;
    for (double t : ta) a.push_back(point(k, t));
    for (double t : tb) c.push_back(point(k + 1, t));
    b->Zipper(a, c, ta, tb);
  }
}

// A flat disc closing a cylinder at axis coordinate t.
void Cap(Builder* b, int axis, double r, double t) {
  Vector3d centre = Vector3d::Zero();
  centre[axis] = t;
  for (int k = 0; k < kAround; ++k) {
    Vector3d p = centre, q = centre;
    p[(axis + 1) % 3] = r * kCircle.C(k);
    p[(axis + 2) % 3] = r * kCircle.S(k);
    q[(axis + 1) % 3] = r * kCircle.C(k + 1);
    q[(axis + 2) % 3] = r * kCircle.S(k + 1);
    b->Triangle(centre, p, q);
  }
}

// Revolves a profile of (axial, radius) points about the x axis.
TriangleMesh Revolve(const std::vector<std::pair<double, double>>& profile) {
  Builder b;
  for (size_t i = 0; i + 1 < profile.size(); ++i) {
    for (int k = 0; k < kAround; ++k) {
      auto P = [&](size_t row, int kk) {
        return Vector3d(profile[row].first, profile[row].second * kCircle.C(kk), profile[row].second * kCircle.S(kk));
      };
      b.Triangle(P(i, k), P(i + 1, k), P(i + 1, k + 1));
      b.Triangle(P(i, k), P(i + 1, k + 1), P(i, k + 1));
    }
  }
  return b.Take();
}

// Dumbbell: a bar of radius 15 mm between two spheres of radius 25 mm whose
// centres are 120 mm apart, along x.
TriangleMesh Dumbbell() {
  const double R = 0.025, r = 0.015, D = 0.06;
  const double junction = std::sqrt(R * R - r * r);  // sphere-centre to junction along x
  const double beta_end = std::acos(-junction / R);  // polar angle of the junction from the outer pole
  std::vector<std::pair<double, double>> profile;
  const int arc = 32;
  for (int i = 0; i <= arc; ++i) {
    const double beta = beta_end * i / arc;
    profile.emplace_back(-D - R * std::cos(beta), i == 0 ? 0.0 : R * std::sin(beta));
  }
  profile.back() = {-D + junction, r};
  for (double x : Rows(-D + junction, D - junction)) profile.emplace_back(x, r);
  for (int i = arc; i >= 0; --i) {
    const double beta = beta_end * i / arc;
    profile.emplace_back(D + R * std::cos(beta), i == 0 ? 0.0 : R * std::sin(beta));
  }
  profile[profile.size() - arc - 1] = {D - junction, r};
  // Remove repeated points where the pieces meet.
  std::vector<std::pair<double, double>> clean;
  for (const auto& p : profile)
    if (clean.empty() || std::abs(clean.back().first - p.first) > 1e-12 ||
        std::abs(clean.back().second - p.second) > 1e-12)
      clean.push_back(p);
  return Revolve(clean);
}

// Can: a cylinder of radius 35 mm and height 100 mm, standing on z = 0.
TriangleMesh Can() {
  const double r = 0.035, h = 0.1;
  Builder b;
  CylinderSide(
      &b, 2, r, [](int) { return 0.0; }, [h](int) { return h; });
  Cap(&b, 2, r, 0.0);
  Cap(&b, 2, r, h);
  return b.Take();
}

// T-shaped pipe connector: a main pipe of radius 20 mm and length 150 mm
// along x, and a branch of the same radius along +y, 75 mm from the main axis.
TriangleMesh PipeTee(double r = 0.02, double half = 0.075, double branch = 0.075) {
  Builder b;
  // Main side minus the hole the branch covers: |x| < r cos(theta) where cos > 0.
  auto hole = [r](int k) { return std::max(0.0, r * kCircle.C(k)); };
  CylinderSide(
      &b, 0, r, [half](int) { return -half; }, [&](int k) { return -hole(k); });
  CylinderSide(
      &b, 0, r, [&](int k) { return hole(k); }, [half](int) { return half; });
  // Branch side, radial axes (z, x): it starts where it leaves the main pipe,
  // y = r |x| / r = |r cos| of its own angle measured from... use a helper.
  for (int k = 0; k < kAround; ++k) {
    // Branch column angle k: point (r c, y, r s), exposed for y >= r |c|.
    auto col = [&](int kk) {
      const double c = kCircle.C(kk), s = kCircle.S(kk);
      std::vector<double> t = Rows(r * std::abs(c), branch);
      std::vector<Vector3d> pts;
      for (double y : t) {
        // The first point lies on the main pipe: write it with the main
        // pipe's formula so the two meshes share it exactly.
        if (y == t.front()) {
          const int km = c >= 0 ? kk : kCircle.Wrap(kAround / 2 - kk);  // main-pipe column with cos = |c|
          pts.emplace_back(c >= 0 ? hole(km) : -hole(km), r * kCircle.C(km), r * kCircle.S(km));
        } else {
          pts.emplace_back(r * c, y, r * s);
        }
      }
      return std::make_pair(t, pts);
    };
    const auto [ta, a] = col(k);
    const auto [tb, c] = col(k + 1);
    b.Zipper(a, c, ta, tb);
  }
  Cap(&b, 0, r, -half);
  Cap(&b, 0, r, half);
  {  // branch cap at y = branch, ring in (x, z) = (r c, r s)
    const Vector3d centre(0, branch, 0);
    for (int k = 0; k < kAround; ++k)
      b.Triangle(centre, Vector3d(r * kCircle.C(k), branch, r * kCircle.S(k)),
                 Vector3d(r * kCircle.C(k + 1), branch, r * kCircle.S(k + 1)));
  }
  return b.Take();
}

// Elbow: two pipes of radius 20 mm along +x and +y, 70 mm long from the
// corner, joined by a sphere of the same radius at the corner.
TriangleMesh PipeElbow() {
  const double r = 0.02, length = 0.07;
  Builder b;
  // Arm along x: column k covers x >= r cos (where cos > 0 the other arm
  // covers it: the mitre x = y).
  auto start = [r](int k) { return std::max(0.0, r * kCircle.C(k)); };
  CylinderSide(&b, 0, r, start, [length](int) { return length; });
  // Arm along y with points (r c, y, r s): write them explicitly so the
  // mitre points equal the x arm's (r c, r c, r s).
  for (int k = 0; k < kAround; ++k) {
    auto col = [&](int kk) {
      const double c = kCircle.C(kk), s = kCircle.S(kk);
      std::vector<double> t = Rows(start(kk), length);
      std::vector<Vector3d> pts;
      for (double y : t) pts.emplace_back(r * c, y, r * s);
      return std::make_pair(t, pts);
    };
    const auto [ta, a] = col(k);
    const auto [tb, c] = col(k + 1);
    b.Zipper(a, c, ta, tb);
  }
  Cap(&b, 0, r, length);
  {
    const Vector3d centre(0, length, 0);
    for (int k = 0; k < kAround; ++k)
      b.Triangle(centre, Vector3d(r * kCircle.C(k), length, r * kCircle.S(k)),
                 Vector3d(r * kCircle.C(k + 1), length, r * kCircle.S(k + 1)));
  }
  // The exposed quarter of the corner sphere (x <= 0, y <= 0): the x arm's
  // boundary half-circle (0, r c, r s), c <= 0, swept about z to the y arm's
  // (r c, 0, r s).
  const int quarter = kAround / 4;
  for (int k = quarter; k < 3 * quarter; ++k) {
    for (int m = 0; m < quarter; ++m) {
      auto Q = [&](int kk, int mm) {
        const double rho = -r * kCircle.C(kk);  // >= 0
        const double z = r * kCircle.S(kk);
        if (mm == 0) return Vector3d(0.0, r * kCircle.C(kk), z);
        if (mm == quarter) return Vector3d(r * kCircle.C(kk), 0.0, z);
        // Longitude from -y (mm = 0) to -x (mm = quarter).
        const double lam = 0.5 * M_PI * mm / quarter;
        return Vector3d(-rho * std::sin(lam), -rho * std::cos(lam), z);
      };
      b.Triangle(Q(k, m), Q(k + 1, m), Q(k + 1, m + 1));
      b.Triangle(Q(k, m), Q(k + 1, m + 1), Q(k, m + 1));
    }
  }
  return b.Take();
}

// A cuboid of half extents h, centred on the origin.
TriangleMesh Cuboid(const Vector3d& h) {
  Builder b;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      auto corner = [&](int su, int sv) {
        Vector3d p;
        p[axis] = sign * h[axis];
        p[u] = su * h[u];
        p[v] = sv * h[v];
        return p;
      };
      b.Triangle(corner(-1, -1), corner(1, -1), corner(1, 1));
      b.Triangle(corner(-1, -1), corner(1, 1), corner(-1, 1));
    }
  }
  return b.Take();
}

// Box: 60 x 40 x 120 mm, centred on the origin.
TriangleMesh Box() { return Cuboid(Vector3d(0.03, 0.02, 0.06)); }

// ---- Test models (models/test_objects/): primitives in proportions the
// recognition parameters were not tuned on (issue 17). Nothing is tuned on
// them; they measure whether recognition finds a user's own model.

// Cylinder side along x from `from` to `to`, with rows every kRowStep.
void BarSide(Builder* b, double r, double from, double to) {
  CylinderSide(
      b, 0, r, [from](int) { return from; }, [to](int) { return to; });
}

// Rod: a thin cylinder of radius 10 mm, 160 mm long, along x, centred.
TriangleMesh Rod(double r = 0.01, double half = 0.08) {
  Builder b;
  BarSide(&b, r, -half, half);
  Cap(&b, 0, r, -half);
  Cap(&b, 0, r, half);
  return b.Take();
}

// Knob: a sphere of radius 35 mm with a stem of radius 10 mm along +x, its
// flat end 85 mm from the sphere's centre. The sphere is the main feature.
TriangleMesh Knob(double R = 0.035, double r = 0.01, double end = 0.085) {
  const double junction = std::sqrt(R * R - r * r);
  const double beta_end = std::acos(-junction / R);  // polar angle of the junction from the -x pole
  std::vector<std::pair<double, double>> profile;
  const int arc = 64;
  for (int i = 0; i <= arc; ++i) {
    const double beta = beta_end * i / arc;
    profile.emplace_back(-R * std::cos(beta), i == 0 ? 0.0 : R * std::sin(beta));
  }
  profile.back() = {junction, r};
  for (double x : Rows(junction, end))
    if (x > junction) profile.emplace_back(x, r);
  profile.emplace_back(end, 0.0);
  return Revolve(profile);
}

// Two coaxial cylinders along +x from x = 0: radius R up to `step`, then
// radius r up to `end` (two end faces and an annular step between them).
TriangleMesh SteppedShaft(double R, double step, double r, double end) {
  std::vector<std::pair<double, double>> profile = {{0.0, 0.0}};
  for (double x : Rows(0.0, step)) profile.emplace_back(x, R);
  for (double x : Rows(step, end)) profile.emplace_back(x, r);
  profile.emplace_back(end, 0.0);
  return Revolve(profile);
}

// Shaft: a stepped shaft, radius 22 mm for 60 mm, then radius 12 mm for 80 mm.
TriangleMesh Shaft() { return SteppedShaft(0.022, 0.06, 0.012, 0.14); }

// Cross: two cylinders of radius 15 mm crossing at right angles, along x
// and y, each 140 mm long, centred on the origin.
TriangleMesh Cross() {
  const double r = 0.015, half = 0.07;
  Builder b;
  // The x bar's point (x, r c, r s) is inside the y bar where |x| < r |c|.
  auto hole = [r](int k) { return r * std::abs(kCircle.C(k)); };
  CylinderSide(
      &b, 0, r, [half](int) { return -half; }, [&](int k) { return -hole(k); });
  CylinderSide(
      &b, 0, r, [&](int k) { return hole(k); }, [half](int) { return half; });
  // The y bar's two halves, points (r c, ±t, r s) for t from r |c| out: the
  // first point is written with the x bar's formula so both share it.
  for (int side = 1; side >= -1; side -= 2) {
    auto col = [&](int kk) {
      const double c = kCircle.C(kk), s = kCircle.S(kk);
      std::vector<double> t = Rows(r * std::abs(c), half);
      std::vector<Vector3d> pts;
      for (double u : t) {
        if (u == t.front()) {
          // x-bar column with cos = side |c| and the same sin.
          const bool same = (side > 0) == (c >= 0);
          const int km = same ? kk : kCircle.Wrap(kAround / 2 - kk);
          pts.emplace_back(c >= 0 ? hole(km) : -hole(km), r * kCircle.C(km), r * kCircle.S(km));
        } else {
          pts.emplace_back(r * c, side * u, r * s);
        }
      }
      return std::make_pair(t, pts);
    };
    for (int k = 0; k < kAround; ++k) {
      const auto [ta, a] = col(k);
      const auto [tb, c] = col(k + 1);
      if (side > 0)
        b.Zipper(a, c, ta, tb);
      else
        b.Zipper(c, a, tb, ta);  // mirrored: the other winding
    }
    const Vector3d centre(0, side * half, 0);
    for (int k = 0; k < kAround; ++k)
      b.Triangle(centre, Vector3d(r * kCircle.C(k), side * half, r * kCircle.S(k)),
                 Vector3d(r * kCircle.C(k + 1), side * half, r * kCircle.S(k + 1)));
  }
  Cap(&b, 0, r, -half);
  Cap(&b, 0, r, half);
  return b.Take();
}

// Plate: a long flat plate, 240 x 80 x 12 mm, centred.
TriangleMesh Plate() { return Cuboid(Vector3d(0.12, 0.04, 0.006)); }

// A prism of `sides` faces along x, centred. Hex bar: a hexagonal prism along x, 30 mm across the flats (faces
// 17.3 mm wide), 140 mm long, centred: many narrow planes.
TriangleMesh Prism(int sides, double across_flats, double length) {
  const double half = 0.5 * length, R = 0.5 * across_flats / std::cos(M_PI / sides);
  Builder b;
  auto corner = [&](int k, double x) {
    const double a = 2 * M_PI / sides * (k % sides);  // corner `sides` is corner 0, bit for bit
    return Vector3d(x, R * std::cos(a), R * std::sin(a));
  };
  for (int k = 0; k < sides; ++k) {
    b.Triangle(corner(k, -half), corner(k + 1, -half), corner(k + 1, half));
    b.Triangle(corner(k, -half), corner(k + 1, half), corner(k, half));
    b.Triangle(Vector3d(-half, 0, 0), corner(k + 1, -half), corner(k, -half));
    b.Triangle(Vector3d(half, 0, 0), corner(k, half), corner(k + 1, half));
  }
  return b.Take();
}
TriangleMesh HexBar() { return Prism(6, 0.03, 0.14); }

// Flange: a disc of radius 40 mm, 15 mm thick, with a coaxial hub of
// radius 15 mm standing 30 mm out of it.
TriangleMesh Flange() { return SteppedShaft(0.04, 0.015, 0.015, 0.045); }

void WriteText(const std::string& path, const std::string& text) {
  std::string error;
  if (!graspdb::schema::WriteFileAtomically(path, text, &error)) throw graspdb::compiler::CompileError(error);
}

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

void WriteObj(const TriangleMesh& m, const std::string& path, const std::string& comment) {
  std::string s = "# " + comment + "\n";
  for (const auto& v : m.vertices) s += "v " + Num(v.x()) + " " + Num(v.y()) + " " + Num(v.z()) + "\n";
  for (const auto& f : m.faces)
    s += "f " + std::to_string(f[0] + 1) + " " + std::to_string(f[1] + 1) + " " + std::to_string(f[2] + 1) + "\n";
  WriteText(path, s);
}

void WritePly(const TriangleMesh& m, const std::string& path, const std::string& comment) {
  std::string s = "ply\nformat ascii 1.0\ncomment " + comment + "\nelement vertex " +
                  std::to_string(m.vertices.size()) +
                  "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                  std::to_string(m.faces.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : m.vertices) s += Num(v.x()) + " " + Num(v.y()) + " " + Num(v.z()) + "\n";
  for (const auto& f : m.faces)
    s += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
  WriteText(path, s);
}

TriangleMesh Checked(const TriangleMesh& m, const std::string& name) {
  return graspdb::compiler::CheckMesh(m, name, graspdb::compiler::MeshLoadOptions{});
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 && argc != 3) {
    std::cerr << "usage: graspdb_make_models OBJECTS_DIR [TEST_OBJECTS_DIR]\n";
    return 2;
  }
  const std::string dir = argv[1];
  try {
    const std::string note = "generated by graspdb_make_models (models/tools/make_models.cc)";
    graspdb::compiler::WriteStl(Checked(Dumbbell(), "dumbbell"), dir + "/dumbbell.stl");
    WriteObj(Checked(PipeTee(), "pipe_tee"), dir + "/pipe_tee.obj", note + "; metres");
    WritePly(Checked(PipeElbow(), "pipe_elbow"), dir + "/pipe_elbow.ply", note + "; metres");
    TriangleMesh can = Checked(Can(), "can");
    for (auto& v : can.vertices) v *= 1000.0;  // shipped in millimetres, to exercise --units mm
    graspdb::compiler::WriteStl(can, dir + "/can_mm.stl");
    WriteObj(Checked(Box(), "box"), dir + "/box.obj", note + "; metres");
    if (argc == 3) {
      const std::string test_dir = argv[2];
      WriteObj(Checked(Rod(), "rod"), test_dir + "/rod.obj", note + "; metres");
      WriteObj(Checked(Knob(), "knob"), test_dir + "/knob.obj", note + "; metres");
      WriteObj(Checked(Shaft(), "shaft"), test_dir + "/shaft.obj", note + "; metres");
      WriteObj(Checked(Cross(), "cross"), test_dir + "/cross.obj", note + "; metres");
      WriteObj(Checked(Plate(), "plate"), test_dir + "/plate.obj", note + "; metres");
      WriteObj(Checked(HexBar(), "hex_bar"), test_dir + "/hex_bar.obj", note + "; metres");
      // Held out (models/README.md): made before any result on them was seen.
      const std::string held = test_dir + "/held_out";
      WriteObj(Checked(Rod(0.013, 0.1), "tube"), held + "/tube.obj", note + "; metres");
      WriteObj(Checked(Knob(0.028, 0.012, 0.09), "ball_joint"), held + "/ball_joint.obj", note + "; metres");
      WriteObj(Checked(PipeTee(0.011, 0.06, 0.08), "t_handle"), held + "/t_handle.obj", note + "; metres");
      WriteObj(Checked(Cuboid(Vector3d(0.08, 0.06, 0.01)), "slab"), held + "/slab.obj", note + "; metres");
      WriteObj(Checked(Prism(8, 0.036, 0.12), "octagon_bar"), held + "/octagon_bar.obj", note + "; metres");
      WriteObj(Checked(Flange(), "flange"), held + "/flange.obj", note + "; metres");
    }
  } catch (const std::exception& e) {
    std::cerr << "graspdb_make_models: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
