// Recognition on simulated piles: recall by visibility, precision, pose
// error (ADD minimised over the symmetries, and rotation), time per scan by
// stage; beside it, on the same scenes, OpenCV's PPF detector with its ICP,
// and for the primitive stage CGAL's Efficient RANSAC without
// predetermined radii. Prints Markdown tables.
//   recognition_bench [--scenes N] [--first-seed S] [--drop-area A] [--repeats R]
//                     [--ppf-scenes N] [--ppf-sampling F] [--ppf-scene-step F] [--ppf-time-limit S]
//                     [--stride N] [--noise-off] [--verbose]
//                     [--catalog FILE [--with-shipped]] [--diagnose] [--before-issue17]
//                     [--planes-after-round] [--no-lone-sphere-rotations] [--no-catalog-index]
//                     [--pcl-ghv] [--ghv-inlier M] [--ghv-regularizer F] [--ghv-clutter F]
//                     [--ghv-normal-radius M] [--ghv-no-clutter] [--ghv-on-accepted]
//                     [--min-points N] [--normal-angle DEG] [--radius-tolerance M]
//                     [--normal-smoothing PX] [--normal-depth-change F]
// --catalog: piles mixed from that catalogue's models (e.g. the untuned
// models/test_objects/catalog.json), recognised with artifacts compiled from
// it here; --with-shipped loads the five shipped artifacts beside them.
// --diagnose: why each missed object was missed, and false detections by model.
// --before-issue17: the recognition options as they were before issue 17
// (--planes-after-round, --no-lone-sphere-rotations: one of them).
// --pcl-ghv: beside ours, PCL's GlobalHypothesesVerification deciding
// between every pose that passes verification alone (ghv_peer.h), with
// its inlier threshold, outlier and clutter weights; --ghv-on-accepted:
// GHV given only the objects our acceptance kept (a check of the set-up:
// it should keep them). The
// other flags set one recognition option, for experiments.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>

#include <unistd.h>

#include "bench_cli.h"
#include "ghv_peer.h"
#include "graspdb/compiler/catalog.h"
#include "graspdb/compiler/compile.h"
#include "graspdb/compiler/error.h"
#include "graspdb/recognition/preprocess.h"
#include "graspdb/recognition/recognition.h"
#include "graspdb/report/progress.h"
#include "graspdb/schema/writer.h"
#include "ppf_peer.h"
#include "recognition_eval.h"

namespace {

using namespace graspdb;
using Clock = std::chrono::steady_clock;

struct Args {
  int scenes = 50;
  uint64_t first = 1;
  double drop_area = 0.2;
  Eigen::Vector2d box{0.6, 0.4};  // inner size (m)
  int repeats = 3;
  int ppf_scenes = -1;  // all
  bench::PpfParams ppf;
  int stride = 2;
  bool noise = true, verbose = false;
  std::string catalog;  // empty: the shipped models
  bool with_shipped = false;
  bool diagnose = false;
  bool pcl_ghv = false, ghv_on_accepted = false;
  bench::GhvParams ghv;
  double normal_smoothing = -1, normal_depth_change = -1;  // < 0: the options' defaults
  double normal_angle_deg = -1, radius_tolerance = -1;
  int min_points = -1;
  double face_oversize = -1;  // < 0: the options' default
  // The options issue 17 changed, as before: the round pass's points hidden
  // from planes, no lone-sphere rotations, 40 points a primitive, no scene
  // face larger than the model's.
  bool before_issue17 = false;
  bool planes_after_round = false, no_lone_sphere_rotations = false;  // one of them as before
  bool no_catalog_index = false;  // every pose of every hypothesis verified in full, as before the catalogue index
};

bool Parse(int argc, char** argv, Args* a) {
  for (int i = 1; i < argc; ++i) {
    auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    const char* f = argv[i];
    const char* v = nullptr;
    if (!std::strcmp(f, "--noise-off"))
      a->noise = false;
    else if (!std::strcmp(f, "--verbose"))
      a->verbose = true;
    else if (!std::strcmp(f, "--before-issue17"))
      a->before_issue17 = true;
    else if (!std::strcmp(f, "--planes-after-round"))
      a->planes_after_round = true;
    else if (!std::strcmp(f, "--no-lone-sphere-rotations"))
      a->no_lone_sphere_rotations = true;
    else if (!std::strcmp(f, "--no-catalog-index"))
      a->no_catalog_index = true;
    else if (!std::strcmp(f, "--pcl-ghv"))
      a->pcl_ghv = true;
    else if (!std::strcmp(f, "--ghv-on-accepted"))
      a->ghv_on_accepted = true;
    else if (!std::strcmp(f, "--ghv-no-clutter"))
      a->ghv.detect_clutter = false;
    else if (!std::strcmp(f, "--with-shipped"))
      a->with_shipped = true;
    else if (!std::strcmp(f, "--diagnose"))
      a->diagnose = true;
    else if (!(v = value())) {
      std::cerr << "recognition_bench: " << f << " needs a value\n";
      return false;
    } else if (!std::strcmp(f, "--scenes"))
      a->scenes = std::atoi(v);
    else if (!std::strcmp(f, "--first-seed"))
      a->first = uint64_t(std::atoll(v));
    else if (!std::strcmp(f, "--drop-area"))
      a->drop_area = std::atof(v);
    else if (!std::strcmp(f, "--box")) {
      if (std::sscanf(v, "%lfx%lf", &a->box.x(), &a->box.y()) != 2) {
        std::cerr << "recognition_bench: --box expects WxD in metres, e.g. 0.4x0.3\n";
        return false;
      }
    } else if (!std::strcmp(f, "--repeats"))
      a->repeats = std::max(1, std::atoi(v));
    else if (!std::strcmp(f, "--ppf-scenes"))
      a->ppf_scenes = std::atoi(v);
    else if (!std::strcmp(f, "--ppf-sampling"))
      a->ppf.model_sampling = std::atof(v);
    else if (!std::strcmp(f, "--ppf-scene-step"))
      a->ppf.scene_sample_step = std::atof(v);
    else if (!std::strcmp(f, "--ppf-time-limit"))
      a->ppf.time_limit_s = std::atof(v);
    else if (!std::strcmp(f, "--stride"))
      a->stride = std::atoi(v);
    else if (!std::strcmp(f, "--catalog"))
      a->catalog = v;
    else if (!std::strcmp(f, "--normal-smoothing"))
      a->normal_smoothing = std::atof(v);
    else if (!std::strcmp(f, "--normal-depth-change"))
      a->normal_depth_change = std::atof(v);
    else if (!std::strcmp(f, "--normal-angle"))
      a->normal_angle_deg = std::atof(v);
    else if (!std::strcmp(f, "--radius-tolerance"))
      a->radius_tolerance = std::atof(v);
    else if (!std::strcmp(f, "--min-points"))
      a->min_points = std::atoi(v);
    else if (!std::strcmp(f, "--face-oversize"))
      a->face_oversize = std::atof(v);
    else if (!std::strcmp(f, "--ghv-inlier"))
      a->ghv.inlier_threshold = float(std::atof(v));
    else if (!std::strcmp(f, "--ghv-regularizer"))
      a->ghv.regularizer = float(std::atof(v));
    else if (!std::strcmp(f, "--ghv-normal-radius"))
      a->ghv.normal_radius = float(std::atof(v));
    else if (!std::strcmp(f, "--ghv-clutter"))
      a->ghv.clutter_regularizer = float(std::atof(v));
    else {
      std::cerr << "recognition_bench: unknown flag " << f << "\n";
      return false;
    }
  }
  return true;
}

struct PrimitiveStats {
  std::vector<double> ms, radius_error;
  int found = 0, spurious = 0;
};

std::string F(double v, int decimals = 1) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string Percent(int n, int of) {
  return F(100.0 * n / std::max(1, of)) + " % (" + std::to_string(n) + "/" + std::to_string(of) + ")";
}

// Does scene primitive p lie on model primitive m placed at X_WO (same
// type; axis, centre or plane within 5 mm and 10 degrees)?
bool OnPrimitive(const Primitive& p, const Primitive& m, const Eigen::Isometry3d& X_WO) {
  if (m.type != p.type) return false;
  const Eigen::Vector3d c = X_WO * m.position, a = X_WO.linear() * m.direction;
  if (p.type == PrimitiveType::kCylinder)
    return (p.position - c).cross(a).norm() < 0.005 && std::abs(p.direction.dot(a)) > std::cos(10 * M_PI / 180);
  if (p.type == PrimitiveType::kSphere) return (p.position - c).norm() < 0.005;
  return p.direction.dot(a) > std::cos(10 * M_PI / 180) && std::abs((p.position - c).dot(a)) < 0.005;
}

// Does scene primitive p lie on a primitive of `model` placed at X_WO? Its
// radius error when it does (0 for a plane), else -1.
double OnModelPrimitive(const Primitive& p, const schema::ArtifactView& model, const Eigen::Isometry3d& X_WO) {
  double best = -1;
  for (const Primitive& m : model.primitives) {
    if (!OnPrimitive(p, m, X_WO)) continue;
    const double e = p.type == PrimitiveType::kPlane ? 0.0 : std::abs(p.radius - m.radius);
    best = best < 0 ? e : std::min(best, e);
  }
  return best;
}

const recognition::Database* DatabaseNamed(const std::vector<const recognition::Database*>& dbs,
                                           const std::string& name) {
  for (const auto* x : dbs)
    if (x->name() == name) return x;
  return nullptr;
}

// A scene primitive is genuine when it lies on a primitive of a true object.
void ScorePrimitives(const bench::EvalScene& e, const std::vector<primitives::DetectedPrimitive>& found,
                     const std::vector<const recognition::Database*>& dbs, double ms, PrimitiveStats* s) {
  s->ms.push_back(ms);
  for (const auto& d : found) {
    double best_err = INFINITY;
    bool genuine = false;
    for (const auto& t : e.scan.truth) {
      const recognition::Database* db = DatabaseNamed(dbs, t.model);
      if (!db) continue;
      const double err = OnModelPrimitive(d.primitive, db->artifact(), t.X_WO);
      if (err < 0) continue;
      genuine = true;
      if (d.primitive.type != PrimitiveType::kPlane) best_err = std::min(best_err, err);
    }
    ++s->found;
    if (!genuine) ++s->spurious;
    if (genuine && std::isfinite(best_err)) s->radius_error.push_back(best_err);
  }
}

// Why each object >= 50 % visible was missed (--diagnose): per model, the
// first stage that lost it. "Near the truth" is the scoring's own test
// (ADD within 10 % of the diameter).
struct MissDiagnosis {
  // model -> reason -> objects
  std::map<std::string, std::map<std::string, int>> reasons;
  std::map<std::string, int> false_detections;  // "model on model" -> detections matching no object
};

void DiagnoseScene(const bench::EvalScene& e, const recognition::RecognitionResult& r,
                   const std::vector<const recognition::Database*>& dbs, MissDiagnosis* d) {
  bench::Score one;
  std::vector<bench::Detection> detections;
  for (const auto& o : r.objects) detections.push_back({o.model, o.X_WO});
  std::vector<bool> found, correct;
  bench::ScoreScene(e, detections, dbs, &one, &found, &correct);
  for (size_t i = 0; i < e.scan.truth.size(); ++i) {
    const auto& t = e.scan.truth[i];
    if (t.visible_fraction < 0.5 || found[i]) continue;
    const recognition::Database* db = DatabaseNamed(dbs, t.model);
    if (!db) continue;
    const double limit = 0.1 * bench::Diameter(db->artifact());
    int on_object = 0;
    for (const auto& p : r.scene_primitives) on_object += OnModelPrimitive(p.primitive, db->artifact(), t.X_WO) >= 0;
    std::string reason;
    if (on_object == 0) {
      reason = "no primitive of it detected";
    } else {
      const recognition::CandidateReport* nearest = nullptr;
      double nearest_add = INFINITY;
      bool matched_near = false;
      for (const auto& c : r.candidates) {
        if (dbs[c.database] != db) continue;
        matched_near |= bench::SymmetricAdd(db->artifact(), c.X_WO_matched, t.X_WO) <= limit;
        const double add = bench::SymmetricAdd(db->artifact(), c.X_WO, t.X_WO);
        if (add < nearest_add) nearest_add = add, nearest = &c;
      }
      if (!nearest || nearest_add > limit)
        reason = std::string(matched_near ? "a matched pose near it, ICP moved it off"
                                          : "primitives detected (" + std::string(on_object == 1 ? "1" : "2+") +
                                                "), no pose near it");
      else
        reason = std::string("pose near it refused: ") + recognition::HypothesisOutcomeToString(nearest->outcome);
    }
    ++d->reasons[t.model][reason];
  }
  // A false detection, by the true object whose centroid is nearest its own.
  for (size_t k = 0; k < detections.size(); ++k) {
    if (correct[k]) continue;
    const recognition::Database* db = DatabaseNamed(dbs, detections[k].model);
    const Eigen::Vector3d c = detections[k].X_WO * bench::Centroid(db->artifact());
    std::string on = "nothing";
    double nearest = 0.1;  // m
    size_t nearest_truth = e.scan.truth.size();
    for (size_t i = 0; i < e.scan.truth.size(); ++i) {
      const auto& t = e.scan.truth[i];
      const recognition::Database* tdb = DatabaseNamed(dbs, t.model);
      if (!tdb) continue;
      const double dist = (t.X_WO * bench::Centroid(tdb->artifact()) - c).norm();
      if (dist < nearest) nearest = dist, on = t.model, nearest_truth = i;
    }
    if (nearest_truth < e.scan.truth.size()) on += found[nearest_truth] ? " (found as well)" : " (not found)";
    ++d->false_detections[detections[k].model + " on " + on];
  }
}

// The primitive stage's evidence on each true round primitive of an object
// >= 50 % visible (--diagnose): the prepared points within the inlier band
// of it, the share of those whose normal is within the normal angle, and
// whether a scene primitive lies on it. Keyed by model and primitive.
struct PrimitiveEvidence {
  std::vector<double> points, good_normals, angle_p50, angle_p80;  // angles: normal errors (rad)
  int instances = 0, detected = 0;
};
using EvidenceTable = std::map<std::string, PrimitiveEvidence>;

void CollectEvidence(const bench::EvalScene& e, const recognition::RecognitionResult& r,
                     const recognition::PreparedCloud& prepared, const recognition::RecognitionOptions& o,
                     const std::vector<const recognition::Database*>& dbs, EvidenceTable* table) {
  const double eps = o.epsilon_sigmas * primitives::KinectAxialSigma(1.0) + o.epsilon_extra;  // camera at 1 m
  for (const auto& t : e.scan.truth) {
    const recognition::Database* db = DatabaseNamed(dbs, t.model);
    if (!db || t.visible_fraction < 0.5) continue;
    const auto& prims = db->artifact().primitives;
    for (size_t k = 0; k < prims.size(); ++k) {
      const Primitive& m = prims[k];
      if (m.type == PrimitiveType::kPlane) continue;
      const Eigen::Vector3d c = t.X_WO * m.position, a = t.X_WO.linear() * m.direction;
      int near = 0, good = 0;
      std::vector<double> angles;
      for (size_t i = 0; i < prepared.points_W.size(); ++i) {
        const Eigen::Vector3d p = prepared.points_W.positions[i].cast<double>();
        Eigen::Vector3d radial = p - c;
        if (m.type == PrimitiveType::kCylinder) {
          const double along = radial.dot(a);
          if (std::abs(along) > m.half_length) continue;
          radial -= along * a;
        }
        if (std::abs(radial.norm() - m.radius) > eps) continue;
        ++near;
        const double cosine = std::abs(prepared.points_W.normals[i].cast<double>().dot(radial.normalized()));
        good += cosine > std::cos(o.normal_angle);
        angles.push_back(std::acos(std::min(1.0, cosine)));
      }
      bool detected = false;
      for (const auto& d : r.scene_primitives) detected |= OnPrimitive(d.primitive, m, t.X_WO);
      char key[96];
      std::snprintf(key, sizeof key, "%s p%zu %s r=%.0f mm", t.model.c_str(), k,
                    m.type == PrimitiveType::kSphere ? "sphere" : "cylinder", 1000 * m.radius);
      PrimitiveEvidence& ev = (*table)[key];
      ++ev.instances;
      ev.detected += detected;
      ev.points.push_back(near);
      ev.good_normals.push_back(near ? double(good) / near : 0.0);
      if (!angles.empty()) {
        ev.angle_p50.push_back(bench::Quantile(angles, 0.5));
        ev.angle_p80.push_back(bench::Quantile(angles, 0.8));
      }
    }
  }
}

void PrintEvidence(const EvidenceTable& table, const recognition::RecognitionOptions& o) {
  std::cout << "\nRound primitives of objects >= 50 % visible: the prepared points within the inlier band, the "
               "share of them with normals within "
            << F(o.normal_angle * 180 / M_PI, 0) << " deg, detected:\n\n"
            << "| primitive | instances | points median / p10 | good normals median / p10 | normal error p50 / p80 "
               "(deg, medians) | detected |\n|---|---|---|---|---|---|\n";
  for (const auto& [key, ev] : table)
    std::cout << "| " << key << " | " << ev.instances << " | " << F(bench::Quantile(ev.points, 0.5), 0) << " / "
              << F(bench::Quantile(ev.points, 0.1), 0) << " | " << F(100 * bench::Quantile(ev.good_normals, 0.5), 0)
              << " % / " << F(100 * bench::Quantile(ev.good_normals, 0.1), 0) << " % | "
              << F(bench::Quantile(ev.angle_p50, 0.5) * 180 / M_PI, 0) << " / "
              << F(bench::Quantile(ev.angle_p80, 0.5) * 180 / M_PI, 0) << " | " << Percent(ev.detected, ev.instances)
              << " |\n";
}

void PrintDiagnosis(const MissDiagnosis& d) {
  std::cout << "\nWhy objects >= 50 % visible were missed (objects; the first stage that lost each):\n\n"
               "| model | reason | objects |\n|---|---|---|\n";
  for (const auto& [model, reasons] : d.reasons)
    for (const auto& [reason, n] : reasons) std::cout << "| " << model << " | " << reason << " | " << n << " |\n";
  std::cout << "\nFalse detections, by the true object nearest each (centroids within 10 cm):\n\n"
               "| detected model on | false detections |\n|---|---|\n";
  for (const auto& [model, n] : d.false_detections) std::cout << "| " << model << " | " << n << " |\n";
}

double Median(std::vector<double> v) { return bench::Quantile(std::move(v), 0.5); }

bool SameObjects(const recognition::RecognitionResult& a, const recognition::RecognitionResult& b) {
  if (a.objects.size() != b.objects.size()) return false;
  for (size_t i = 0; i < a.objects.size(); ++i)
    if (a.objects[i].model != b.objects[i].model || !a.objects[i].X_WO.isApprox(b.objects[i].X_WO, 0.0) ||
        a.objects[i].support != b.objects[i].support)
      return false;
  return a.background == b.background;
}

void PrintRecallByVisibility(const std::vector<std::pair<const char*, const bench::Score*>>& scores) {
  std::cout << "\nRecall by visible fraction:\n\n| visible | objects";
  for (const auto& [name, s] : scores) std::cout << " | " << name;
  std::cout << " |\n|---|---";
  for (size_t i = 0; i < scores.size(); ++i) std::cout << "|---";
  std::cout << "|\n";
  for (int b = 0; b < 5; ++b) {
    std::cout << "| " << F(20.0 * b, 0) << "-" << F(20.0 * (b + 1), 0) << " % ";
    bool first = true;
    for (const auto& [name, s] : scores) {
      int n = 0, f = 0;
      for (const auto& [v, found] : s->by_visibility)
        if (v >= 0.2 * b && (v < 0.2 * (b + 1) || (b == 4 && v <= 1.0))) {
          ++n;
          f += found;
        }
      if (first) std::cout << "| " << n << " ";
      first = false;
      std::cout << "| " << (n ? F(100.0 * f / n) + " %" : std::string("-")) << " ";
    }
    std::cout << "|\n";
  }
}

// The artifacts' paths: the shipped ones, or every model of `catalog`
// compiled into a temporary directory `temp_dir` as `graspc build` compiles
// it (plus the shipped ones with `with_shipped`). `names`: the models the
// piles mix. The caller removes `temp_dir` once the artifacts are loaded.
bool ArtifactPaths(const Args& args, const std::string& source, std::vector<std::string>* paths,
                   std::vector<std::string>* names, std::string* temp_dir) {
  if (args.catalog.empty() || args.with_shipped)
    for (const std::string& name : bench::ModelNames()) paths->push_back(source + "/databases/" + name + ".graspdb");
  if (args.catalog.empty()) {
    *names = bench::ModelNames();
    return true;
  }
  char tmpl[] = "/tmp/graspdb_recognition_XXXXXX";
  if (!::mkdtemp(tmpl)) {
    std::cerr << "recognition_bench: cannot create a temporary directory\n";
    return false;
  }
  *temp_dir = tmpl;
  try {
    const compiler::Catalog catalog = compiler::LoadCatalog(args.catalog);
    for (const compiler::CatalogEntry& m : catalog.models) {
      compiler::CompileReport report;
      const Artifact a =
          compiler::CompileModel(m.mesh_path, catalog.gripper_path, compiler::CatalogEntryOptions(m), &report);
      const std::string path = std::string(tmpl) + "/" + m.name + ".graspdb";
      std::string error;
      if (!schema::WriteArtifactFile(path, a, &error)) throw compiler::CompileError(error);
      paths->push_back(path);
      names->push_back(m.name);
    }
  } catch (const compiler::CompileError& e) {
    std::cerr << "recognition_bench: " << e.what() << "\n";
    return false;
  }
  return true;
}

void PrintRecallByModel(const bench::Score& s) {
  std::cout << "\nRecall by model (objects >= 50 % visible):\n\n| model | recall |\n|---|---|\n";
  for (const auto& [model, counts] : s.visible_by_model)
    std::cout << "| " << model << " | " << Percent(counts.second, counts.first) << " |\n";
}

}  // namespace

int main(int argc, char** argv) {
  const bool quiet = bench::TakeFlag(&argc, argv, "--quiet");
  Args args;
  if (!Parse(argc, argv, &args)) return 2;
  const std::string source = GRASPDB_SOURCE_DIR;
  sim::ModelLibrary library(args.catalog.empty() ? source + "/models/objects/catalog.json" : args.catalog);
  std::vector<std::string> paths, names;
  std::string temp_dir;
  const bool compiled = ArtifactPaths(args, source, &paths, &names, &temp_dir);
  std::vector<recognition::Database> databases(paths.size());
  std::vector<const recognition::Database*> dbs;
  bool loaded = compiled;
  for (size_t i = 0; i < databases.size() && loaded; ++i) {
    const auto r = recognition::Database::Load(paths[i], &databases[i]);
    if (!r) std::cerr << r.message << "\n";
    loaded = bool(r);
    dbs.push_back(&databases[i]);
  }
  // Loaded databases keep what they read, so the compiled files can go.
  std::error_code ignored;
  if (!temp_dir.empty()) std::filesystem::remove_all(temp_dir, ignored);
  if (!loaded) return 2;

  // All scenes first: the timed runs below see a warm process, as a robot's
  // recognition service would, and no simulator state in between.
  std::vector<bench::EvalScene> scenes;
  int objects = 0, partly = 0, skipped = 0;
  std::string seeds;
  const auto g0 = Clock::now();
  for (uint64_t seed = args.first; seed < args.first + uint64_t(args.scenes); ++seed) {
    try {
      scenes.push_back(bench::MakeScene(seed, &library, args.drop_area, args.noise, args.box, names));
    } catch (const sim::SimError& err) {
      std::cerr << "seed " << seed << ": " << err.what() << " (skipped)\n";
      ++skipped;
      continue;
    }
    for (const auto& t : scenes.back().scan.truth) {
      ++objects;
      partly += t.visible_fraction >= 0.2 && t.visible_fraction <= 0.8;
    }
  }
  const double generation_s = std::chrono::duration<double>(Clock::now() - g0).count();

  recognition::RecognitionOptions options;
  options.preprocess.stride = args.stride;
  options.report_candidates = args.diagnose;
  if (args.normal_smoothing >= 0) options.preprocess.normal_smoothing = args.normal_smoothing;
  if (args.normal_depth_change >= 0) options.preprocess.normal_depth_change = args.normal_depth_change;
  if (args.before_issue17) {
    options.planes_see_round_points = false;
    options.sample_lone_sphere_rotations = false;
    options.min_points = 40;
    options.face_oversize = 1.0;
  }
  if (args.planes_after_round) options.planes_see_round_points = false;
  if (args.no_lone_sphere_rotations) options.sample_lone_sphere_rotations = false;
  if (args.no_catalog_index) options.coarse_poses_kept = options.models_per_primitive_set = 0;
  if (args.normal_angle_deg >= 0) options.normal_angle = args.normal_angle_deg * M_PI / 180;
  if (args.radius_tolerance >= 0) options.radius_tolerance = args.radius_tolerance;
  if (args.min_points >= 0) options.min_points = size_t(args.min_points);
  if (args.face_oversize >= 0) options.face_oversize = args.face_oversize;
  MissDiagnosis diagnosis;
  EvidenceTable evidence;
  bench::Score ours;
  PrimitiveStats our_primitives, free_radii;
  std::vector<double> total, preprocess, primitives, graph, matching, verification, icp;
  int nondeterministic = 0;
  recognition::RecognitionWorkspace ws;
  // One untimed run: the first call in a process pays for page faults and
  // lazy binding of the PCL libraries (~80 ms).
  if (!scenes.empty()) {
    recognition::RecognitionRequest req;
    req.databases = dbs;
    req.scan = &scenes[0].cloud;
    req.options = options;
    (void)recognition::Recognize(req, &ws);
  }
  bench::Score ghv_score;  // --pcl-ghv
  int ghv_candidates = 0;
  std::vector<double> ghv_ms;
  report::Progress progress("recognition_bench scenes", double(scenes.size()), quiet);
  for (const bench::EvalScene& e : scenes) {
    progress.Update(double(&e - scenes.data()), "seed " + std::to_string(e.seed));
    recognition::RecognitionRequest req;
    req.databases = dbs;
    req.scan = &e.cloud;
    req.options = options;
    std::vector<recognition::RecognitionResult> runs;
    for (int k = 0; k < args.repeats; ++k) runs.push_back(recognition::Recognize(req, &ws));
    const recognition::RecognitionResult& r = runs[0];
    for (const auto& x : runs) nondeterministic += !SameObjects(x, r);
    auto median_of = [&](double recognition::RecognitionTimings::*field) {
      std::vector<double> v;
      for (const auto& x : runs) v.push_back(1000 * x.timings.*field);  // ms
      return Median(v);
    };
    total.push_back(median_of(&recognition::RecognitionTimings::total_s));
    preprocess.push_back(median_of(&recognition::RecognitionTimings::preprocess_s));
    primitives.push_back(median_of(&recognition::RecognitionTimings::primitives_s));
    graph.push_back(median_of(&recognition::RecognitionTimings::graph_s));
    matching.push_back(median_of(&recognition::RecognitionTimings::matching_s));
    verification.push_back(median_of(&recognition::RecognitionTimings::verification_s));
    icp.push_back(median_of(&recognition::RecognitionTimings::icp_s));

    std::vector<bench::Detection> detections;
    for (const auto& o : r.objects) detections.push_back({o.model, o.X_WO});
    const int before = ours.correct, truth_before = ours.truth_visible, found_before = ours.found_visible;
    bench::ScoreScene(e, detections, dbs, &ours);
    ScorePrimitives(e, r.scene_primitives, dbs, primitives.back(), &our_primitives);
    if (args.diagnose) {
      DiagnoseScene(e, r, dbs, &diagnosis);
      CollectEvidence(e, r, recognition::Preprocess(e.cloud, options.preprocess), options, dbs, &evidence);
    }
    // The primitive stage's peer: Efficient RANSAC with free radii (10-100
    // mm) on the same preprocessed points, same tolerances; its time
    // without the preprocessing, as ours is reported.
    {
      recognition::PrimitivesRequest pr;
      pr.scan = &e.cloud;
      pr.options = options;
      const recognition::PrimitivesResult p = recognition::DetectScanPrimitives(pr);
      ScorePrimitives(e, p.primitives, dbs, 1000 * p.detection_s, &free_radii);
    }
    if (args.pcl_ghv) {
      // Every pose that passes verification alone: no points taken, and
      // none refused for passing through another (but for a pose inside
      // several at once: the share is summed over the accepted objects).
      recognition::RecognitionResult all_candidates;
      if (!args.ghv_on_accepted) {
        recognition::RecognitionRequest all = req;
        all.options.max_taken_share = 1.0;
        all.options.max_penetration = 1.0;
        all_candidates = recognition::Recognize(all, &ws);
        if (all_candidates.status != recognition::RecognitionStatus::kOk)
          std::cerr << "seed " << e.seed << ": the candidates' run ended "
                    << recognition::RecognitionStatusToString(all_candidates.status) << "\n";
      }
      const std::vector<recognition::RecognizedObject>& given =
          args.ghv_on_accepted ? r.objects : all_candidates.objects;
      double ms = 0;
      const std::vector<bench::Detection> kept =
          bench::DecideWithPclGhv(e.cloud, options.preprocess.workspace_W, dbs, given, args.ghv, &ms);
      bench::ScoreScene(e, kept, dbs, &ghv_score);
      ghv_candidates += int(given.size());
      ghv_ms.push_back(ms);
    }
    if (args.verbose)
      std::cout << "seed " << e.seed << ": " << e.scan.truth.size() << " objects, " << detections.size()
                << " detections, " << ours.correct - before
                << " correct, visible>=50%: " << ours.found_visible - found_before << "/"
                << ours.truth_visible - truth_before << ", " << F(total.back()) << " ms\n";
  }
  progress.Clear();

  // OpenCV's PPF on the same scenes, from the same preprocessed points.
  bench::Score ppf;
  bench::PpfRun ppf_run;
  const int ppf_scenes = args.ppf_scenes < 0 ? int(scenes.size()) : std::min(args.ppf_scenes, int(scenes.size()));
  if (ppf_scenes > 0) {
    std::vector<bench::PpfScene> inputs;
    for (int s = 0; s < ppf_scenes; ++s) {
      bench::PpfScene in;
      in.points_W = recognition::Preprocess(scenes[size_t(s)].cloud, options.preprocess).points_W;
      for (const auto& t : scenes[size_t(s)].scan.truth) ++in.instances[t.model];
      inputs.push_back(std::move(in));
    }
    ppf_run = bench::RunPpf(dbs, inputs, args.ppf);
    if (!ppf_run.error.empty()) std::cerr << "PPF: " << ppf_run.error << "\n";
    for (int s = 0; s < ppf_run.finished_scenes; ++s) {
      bench::ScoreScene(scenes[size_t(s)], ppf_run.detections[size_t(s)], dbs, &ppf);
      if (args.verbose)
        std::cout << "seed " << scenes[size_t(s)].seed << " PPF: " << F(ppf_run.milliseconds[size_t(s)]) << " ms\n";
    }
  }
  const std::vector<double>& ppf_ms = ppf_run.milliseconds;
  const std::string ppf_status =
      ppf_scenes == 0    ? "not run"
      : !ppf_run.trained ? "training did not finish in " + F(args.ppf.time_limit_s, 0) + " s"
                         : std::to_string(ppf_run.finished_scenes) + " of " + std::to_string(ppf_scenes) +
                               " scenes in " + F(args.ppf.time_limit_s, 0) + " s; sampling " +
                               F(args.ppf.model_sampling, 3) + ", scene step " + F(args.ppf.scene_sample_step, 3);
  const double ppf_training_ms = ppf_run.training_ms;

  std::cout << "\n"
            << scenes.size() << " scenes (seeds " << args.first << ".." << args.first + uint64_t(args.scenes) - 1
            << ", " << skipped << " skipped; generated in " << F(generation_s) << " s), " << objects
            << " objects, drop area " << args.drop_area << " of the floor, noise " << (args.noise ? "on" : "off")
            << "; " << partly << " objects (" << F(100.0 * partly / std::max(1, objects))
            << " %) 20-80 % visible. Times: median over scenes of the median of " << args.repeats
            << " runs each; every run gave " << (nondeterministic ? "DIFFERENT" : "identical") << " results.\n\n";
  std::cout << "| metric | ours | OpenCV PPF + ICP (" << ppf_status << ") | target | paper |\n|---|---|---|---|---|\n";
  std::cout << "| recall, objects >= 50 % visible | " << Percent(ours.found_visible, ours.truth_visible) << " | "
            << Percent(ppf.found_visible, ppf.truth_visible) << " | >= 95 % | 76 % |\n";
  std::cout << "| recall, all objects present | " << Percent(ours.found_all, ours.truth_all) << " | "
            << Percent(ppf.found_all, ppf.truth_all) << " | | |\n";
  std::cout << "| precision | " << Percent(ours.correct, ours.detections) << " | "
            << Percent(ppf.correct, ppf.detections) << " (told the instance counts) | >= 98 % | |\n";
  auto mm = [](const bench::Score& s) {
    return F(1000 * bench::Quantile(s.add, 0.5), 2) + " / " + F(1000 * bench::Quantile(s.add, 0.95), 2) + " mm";
  };
  auto deg = [](const bench::Score& s) {
    return F(bench::Quantile(s.rotation, 0.5) * 180 / M_PI, 2) + " / " +
           F(bench::Quantile(s.rotation, 0.95) * 180 / M_PI, 2) + " deg";
  };
  std::cout << "| pose error (ADD, min over symmetries) median / p95 | " << mm(ours) << " | " << mm(ppf)
            << " | <= 2 mm | |\n";
  std::cout << "| rotation error (symmetry-aware) median / p95 | " << deg(ours) << " | " << deg(ppf)
            << " | <= 1 deg | |\n";
  std::cout << "| time per scan median / p95 | " << F(Median(total)) << " / " << F(bench::Quantile(total, 0.95))
            << " ms | " << F(Median(ppf_ms)) << " / " << F(bench::Quantile(ppf_ms, 0.95))
            << " ms (+ our preprocessing; training " << F(ppf_training_ms / 1000, 1) << " s) | <= 300 ms | 5 s |\n\n";
  if (args.pcl_ghv) {
    std::cout << "The decision between hypotheses: ours (greedy, above) against PCL's GlobalHypothesesVerification on "
              << (args.ghv_on_accepted ? "the objects our acceptance kept ("
                                       : "every pose that passes verification alone (")
              << ghv_candidates << " in all; inlier " << args.ghv.inlier_threshold << " m, regularizer "
              << args.ghv.regularizer << ", clutter " << args.ghv.clutter_regularizer << "):\n\n"
              << "| decision | recall, >= 50 % visible | precision | time of the decision median / p95 |\n"
                 "|---|---|---|---|\n"
              << "| ours | " << Percent(ours.found_visible, ours.truth_visible) << " | "
              << Percent(ours.correct, ours.detections) << " | (in the verification stage) |\n"
              << "| PCL GHV | " << Percent(ghv_score.found_visible, ghv_score.truth_visible) << " | "
              << Percent(ghv_score.correct, ghv_score.detections) << " | " << F(Median(ghv_ms)) << " / "
              << F(bench::Quantile(ghv_ms, 0.95)) << " ms |\n\n";
  }
  std::cout << "| stage (ours) | median (ms) | p95 (ms) |\n|---|---|---|\n";
  const std::pair<const char*, std::vector<double>*> stages[] = {{"preprocess", &preprocess},
                                                                 {"primitives", &primitives},
                                                                 {"graph", &graph},
                                                                 {"matching", &matching},
                                                                 {"verification", &verification},
                                                                 {"icp", &icp},
                                                                 {"total", &total}};
  for (const auto& [name, v] : stages)
    std::cout << "| " << name << " | " << F(Median(*v)) << " | " << F(bench::Quantile(*v, 0.95)) << " |\n";
  PrintRecallByVisibility({{"ours", &ours}, {"PPF", &ppf}});
  PrintRecallByModel(ours);
  if (args.diagnose) PrintDiagnosis(diagnosis), PrintEvidence(evidence, options);
  std::cout
      << "\nPrimitive stage, same scenes and preprocessing:\n\n| detector | time median (ms) | primitives | spurious | "
         "radius error median (mm) |\n|---|---|---|---|---|\n";
  for (const auto& [name, s] :
       {std::pair<const char*, PrimitiveStats*>{"Efficient RANSAC + predetermined radii (ours)", &our_primitives},
        {"CGAL Efficient RANSAC, free radii 10-100 mm", &free_radii}})
    std::cout << "| " << name << " | " << F(Median(s->ms)) << " | " << s->found << " | " << s->spurious << " ("
              << F(100.0 * s->spurious / std::max(1, s->found)) << " %) | "
              << F(1000 * bench::Quantile(s->radius_error, 0.5), 2) << " |\n";
  return nondeterministic ? 1 : 0;
}
