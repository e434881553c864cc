// Compiles every shipped model (and the real scanned YCB can, if
// ../shared/data is there) several times and prints, per model, the
// primitives found against the true dimensions, symmetries, grasps, artifact
// size and compile time (median and p95 of the runs) as a Markdown table.
//   compile_bench [--runs N] [--shared-data DIR]
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "graspdb/compiler/compile.h"
#include "graspdb/schema/writer.h"
#include "tools/shipped_truth.h"

namespace {

using namespace graspdb;
const std::string kSource = GRASPDB_SOURCE_DIR;

double Quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const size_t i = size_t(pos);
  return i + 1 < v.size() ? v[i] + (pos - double(i)) * (v[i + 1] - v[i]) : v.back();
}

struct Row {
  std::string name, primitives, truth, radius_err, axis_err, spurious, symmetries, grasps, size, median, p95;
};

std::string Fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string Counts(size_t p, size_t c, size_t s) {
  return std::to_string(p) + " pl / " + std::to_string(c) + " cyl / " + std::to_string(s) + " sph";
}

double AxisDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180 / M_PI;
}

// Compiles `runs` times; returns the artifact of the last run and the times.
Artifact Run(const std::string& mesh, const compiler::CompileOptions& o, int runs, std::vector<double>* seconds,
             compiler::CompileReport* report) {
  Artifact a;
  for (int r = 0; r < runs; ++r) {
    a = compiler::CompileModel(mesh, kSource + "/models/grippers/parallel_jaw.json", o, report);
    seconds->push_back(report->seconds);
  }
  return a;
}

size_t Bytes(const Artifact& a) {
  std::vector<unsigned char> b;
  std::string e;
  return schema::SerializeArtifact(a, &b, &e) ? b.size() : 0;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 5;
  std::string shared = kSource + "/../shared/data";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--runs") == 0) runs = std::max(1, std::atoi(argv[i + 1]));
    if (std::strcmp(argv[i], "--shared-data") == 0) shared = argv[i + 1];
  }
  std::vector<Row> rows;
  for (const models::ShippedModel& m : models::ShippedModels()) {
    compiler::CompileOptions o;
    o.name = m.name;
    o.mesh.scale = m.scale;
    std::vector<double> t;
    compiler::CompileReport rep;
    const Artifact a = Run(kSource + "/models/objects/" + m.file, o, runs, &t, &rep);
    double radius_err = 0, axis_err = 0;
    size_t matched = 0;
    // Each true primitive against its nearest found one of the same type.
    for (const auto& [point, axis, radius] : m.cylinders_at) {
      const Primitive* best = nullptr;
      for (const Primitive& p : a.primitives)
        if (p.type == PrimitiveType::kCylinder &&
            (!best || (p.position - point).cross(axis).norm() < (best->position - point).cross(axis).norm()))
          best = &p;
      if (!best) continue;
      ++matched;
      radius_err = std::max(radius_err, std::abs(best->radius - radius));
      axis_err = std::max(axis_err, AxisDeg(best->direction, axis));
    }
    for (const auto& [centre, radius] : m.spheres_at) {
      const Primitive* best = nullptr;
      for (const Primitive& p : a.primitives)
        if (p.type == PrimitiveType::kSphere &&
            (!best || (p.position - centre).norm() < (best->position - centre).norm()))
          best = &p;
      if (!best) continue;
      ++matched;
      radius_err = std::max(radius_err, std::abs(best->radius - radius));
    }
    for (const Eigen::Vector3d& n : m.plane_normals) {
      double best = 180;
      for (const Primitive& p : a.primitives)
        if (p.type == PrimitiveType::kPlane)
          best = std::min(best, std::acos(std::clamp(p.direction.dot(n), -1.0, 1.0)) * 180 / M_PI);
      if (best < 1) ++matched;
      axis_err = std::max(axis_err, best);
    }
    const size_t truth = m.planes + m.cylinders + m.spheres;
    Row r;
    r.name = m.name;
    r.primitives = Counts(rep.planes, rep.cylinders, rep.spheres);
    r.truth = Counts(m.planes, m.cylinders, m.spheres);
    r.radius_err = Fmt("%.4f", radius_err * 1000);
    r.axis_err = Fmt("%.4f", axis_err);
    r.spurious = std::to_string(a.primitives.size() > matched ? a.primitives.size() - matched : 0) +
                 (matched < truth ? " (" + std::to_string(truth - matched) + " missed)" : "");
    r.symmetries = std::to_string(rep.continuous_symmetries) + "+" + std::to_string(rep.discrete_symmetries) +
                   " (true " + std::to_string(m.continuous_symmetries) + "+" + std::to_string(m.discrete_symmetries) +
                   ")";
    r.grasps = std::to_string(rep.grasps.sampled) + " / " + std::to_string(rep.grasps.kept);
    r.size = Fmt("%.0f", double(Bytes(a)) / 1024);
    r.median = Fmt("%.3f", Quantile(t, 0.5));
    r.p95 = Fmt("%.3f", Quantile(t, 0.95));
    rows.push_back(r);
  }

  const std::string ycb = shared + "/models/ycb/002_master_chef_can/textured_simple_reoriented.obj";
  struct stat st {};
  std::string ycb_note = "YCB can: ../shared/data not found, not measured";
  if (::stat(ycb.c_str(), &st) == 0) {
    compiler::CompileOptions o;
    o.name = "ycb_master_chef_can";
    o.mesh_kind = compiler::MeshKind::kScan;
    std::vector<double> t;
    compiler::CompileReport rep;
    const Artifact a = Run(ycb, o, runs, &t, &rep);
    double body = 0, body_axis = 0;
    for (const Primitive& p : a.primitives)
      if (p.type == PrimitiveType::kCylinder && p.half_length > 0.04) {
        body = p.radius;
        body_axis = AxisDeg(p.direction, Eigen::Vector3d::UnitZ());
      }
    Row r;
    r.name = "ycb_master_chef_can (scan)";
    r.primitives = Counts(rep.planes, rep.cylinders, rep.spheres);
    r.truth = "body: 1 cyl r≈51 mm";
    r.radius_err = body > 0 ? Fmt("%.2f", std::abs(body - 0.051) * 1000) + " (body r " + Fmt("%.2f", body * 1000) + ")"
                            : "body missed";
    r.axis_err = Fmt("%.3f", body_axis);
    r.spurious = "-";
    r.symmetries = std::to_string(rep.continuous_symmetries) + "+" + std::to_string(rep.discrete_symmetries);
    r.grasps = std::to_string(rep.grasps.sampled) + " / " + std::to_string(rep.grasps.kept);
    r.size = Fmt("%.0f", double(Bytes(a)) / 1024);
    r.median = Fmt("%.3f", Quantile(t, 0.5));
    r.p95 = Fmt("%.3f", Quantile(t, 0.95));
    rows.push_back(r);
    ycb_note = "YCB can: epsilon " + Fmt("%.3f", rep.epsilon * 1000) + " mm (scan mode), coverage " +
               Fmt("%.1f", rep.coverage * 100) + " %";
  }

  std::cout << "| model | primitives found | true | max radius error (mm) | max axis/normal error (deg) | spurious | "
               "symmetries cont+disc | grasps sampled / kept | artifact (KiB) | compile median (s) | p95 (s) |\n"
               "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows)
    std::cout << "| " << r.name << " | " << r.primitives << " | " << r.truth << " | " << r.radius_err << " | "
              << r.axis_err << " | " << r.spurious << " | " << r.symmetries << " | " << r.grasps << " | " << r.size
              << " | " << r.median << " | " << r.p95 << " |\n";
  std::cout << "\n" << runs << " runs per model. " << ycb_note << "\n";
  return 0;
}
