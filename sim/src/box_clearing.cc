#include "graspdb/sim/box_clearing.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "graspdb/grasping/inverse_kinematics.h"
#include "graspdb/schema/enum_names.h"
#include "graspdb/sim/motion_check.h"
#include "graspdb/sim/scan_io.h"
#include "outcome.h"

namespace graspdb::sim {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ClearPick, model, detections, present, selection_s, planning_s, trials, arm,
                                   disturbed)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ClearRun, run, objects, cleared, picks, trials_per_object, selection_s, planning_s,
                                   colliding_plans, wrong_objects, failed_trials_at_end, executed, grasp_successes,
                                   disturbances, lost, pushes, pushes_freed, pushes_force_limited,
                                   push_stroke_peak_force, push_peak_force, camera_scans, camera_corrected,
                                   camera_error, camera_error_rad, link_contacts, tracking_tcp_max, tracking_joint_max,
                                   arm_torque_share, tracking_tcp_per_pick, stop_reason, end, left_recognised, left_unrecognised, left,
                                   blockers, failures)

std::string FailureCause(const ExecutionResult& done) {
  switch (done.status) {
    case ExecutionStatus::kHeld:
      return "";
    case ExecutionStatus::kArmTouched:
      return "the arm touched the scene";
    case ExecutionStatus::kNotConfirmed:
      return "no hold reported after closing (backed out)";
    default:
      break;
  }
  if (!done.hold_confirmed) return "no hold reported after closing";
  if (done.drop_reported_s >= 0) return "dropped in the " + done.drop_reported_in + " (the jaws reported it)";
  return std::string(ExecutionStatusToString(done.status)) + ", the jaws holding";
}

namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The present object of `model` whose centre is nearest to the one X_WO
// places, if within `distance`. The bounding-box centre, not the origin: a
// symmetry of the model (a can's end-over-end flip) maps the centre onto
// itself but may move the origin.
int MatchTruth(const Scene& scene, const std::string& model, const Eigen::Isometry3d& X_WO, double distance) {
  int best = -1;
  double best_d = distance;
  for (size_t i = 0; i < scene.objects().size(); ++i) {
    const SceneObject& o = scene.objects()[i];
    if (!o.present || o.model->name != model) continue;
    const double d = (o.X_WO * o.model->center_O - X_WO * o.model->center_O).norm();
    if (d < best_d) best_d = d, best = int(i);
  }
  return best;
}

int Present(const Scene& scene) {
  return int(
      std::count_if(scene.objects().begin(), scene.objects().end(), [](const SceneObject& o) { return o.present; }));
}

// A run's end when its pick found nothing: which objects left the last
// scan recognised, and why none of theirs had a feasible grasp (the pick's
// diagnosis, tallied into `tally` and kept in the run).
void DiagnoseRunEnd(const Scene& scene, const recognition::RecognitionResult& recognition,
                    const grasping::PickRequest& request, const grasping::PickResult& pick, double match_distance,
                    ClearRun* run, grasping::BlockerTally* tally) {
  std::vector<char> recognised(scene.objects().size(), 0);
  for (const recognition::RecognizedObject& o : recognition.objects)
    if (const int t = MatchTruth(scene, o.model, o.X_WO, match_distance); t >= 0) recognised[size_t(t)] = 1;
  for (size_t i = 0; i < scene.objects().size(); ++i)
    if (scene.objects()[i].present) {
      if (recognised[i])
        ++run->left_recognised;
      else {
        ++run->left_unrecognised;
        run->left.push_back(scene.objects()[i].model->name + ": not recognised");
      }
    }
  if (run->left_recognised == 0) {
    run->end = kRunEndNoneRecognised;
    return;
  }
  if (pick.status != grasping::PickStatus::kNoFeasibleGrasp) {
    run->end = kRunEndOther;
    return;
  }
  run->end = kRunEndNoneGraspable;
  const grasping::PickDiagnosis diagnosis = grasping::DiagnosePick(request, pick);
  tally->Add(diagnosis);
  for (const grasping::ObjectDiagnosis& od : diagnosis.objects) {
    std::string why = od.model + ": ";
    if (od.best >= 0 && !od.candidates[size_t(od.best)].contacts.empty()) {
      const grasping::CandidateDiagnosis& best = od.candidates[size_t(od.best)];
      const grasping::BlockerContact& c = best.contacts.front();
      why += grasping::StageLabel(best) + ", " + (c.body.empty() ? "" : c.body + " on ") +
             grasping::BlockerToString(c.blocker);
    }
    run->left.push_back(why);
    for (const grasping::CandidateDiagnosis& d : od.candidates)
      for (const grasping::BlockerContact& c : d.contacts) ++run->blockers[grasping::BlockerRow(d, c)];
  }
}

// An object the arm put down on the table: the truth (its mesh where it
// lies) for the independent check, and its box for the planner.
struct PlacedObject {
  const compiler::TriangleMesh* mesh = nullptr;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  primitives::OrientedBox box_W;
};

PlacedObject Placed(const SceneObject& o, const Eigen::Isometry3d& X_WO) {
  PlacedObject p;
  p.mesh = &o.model->mesh;
  p.X_WO = X_WO;
  const Eigen::AlignedBox3d bounds_O = o.model->mesh.Bounds();
  p.box_W.X_WB = X_WO * Eigen::Translation3d(bounds_O.center());
  p.box_W.half_extents = bounds_O.sizes() / 2;
  return p;
}

// Where the next object may go down, best first: the points nearest the
// configured place, on a 2 cm grid within ClearRequest::place_search_radius
// of it, that are off the box, farther than `clearance` (the largest
// object's radius, and 2 cm) from every object put down before (their boxes,
// in x and y), and that the arm reaches pointing down both `clearance` +
// 15 cm over them and 5 cm over them; at most `count`, each 5 cm or more from
// the ones before it (the planner tries them in order with the object as
// held: a place this test passes can still be blocked for it). Without such
// a point, the configured place: the planner then finds it blocked and says so.
std::vector<Eigen::Vector3d> FreePlaces(const Eigen::Vector3d& place_W, double search_radius,
                                        const primitives::TransportBox& box, const std::vector<PlacedObject>& placed,
                                        double clearance, const grasping::RobotModel& arm,
                                        const Eigen::Isometry3d& X_WB, const grasping::JointVector& q_start, int count) {
  auto free = [&](const Eigen::Vector3d& p) {
    if (std::abs(p.x()) < box.inner_size.x() / 2 + box.wall_thickness + clearance &&
        std::abs(p.y()) < box.inner_size.y() / 2 + box.wall_thickness + clearance)
      return false;
    for (const PlacedObject& o : placed) {
      const Eigen::Vector3d h = o.box_W.X_WB.linear().cwiseAbs() * o.box_W.half_extents;  // its AABB in W
      const Eigen::Vector3d d = (o.box_W.X_WB.translation() - p).cwiseAbs();
      if (d.x() < h.x() + clearance && d.y() < h.y() + clearance) return false;
    }
    return true;
  };
  // The arm must reach the whole way down: above the place and near the
  // table (the carry ends with a straight line down).
  auto reachable = [&](const Eigen::Vector3d& p) {
    for (const double height : {clearance + 0.15, 0.05}) {
      Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
      X_WG.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
      X_WG.translation() = p + Eigen::Vector3d(0, 0, height);
      if (!grasping::SolveIkFromSeeds(arm, X_WB.inverse() * X_WG, {q_start}, grasping::IkOptions(), nullptr))
        return false;
    }
    return true;
  };
  if (placed.empty()) return {place_W};
  std::vector<Eigen::Vector3d> candidates;
  const int steps = int(std::floor(search_radius / 0.02 + 1e-9));
  for (int i = -steps; i <= steps; ++i)
    for (int j = -steps; j <= steps; ++j) {
      const Eigen::Vector3d c = place_W + Eigen::Vector3d(0.02 * i, 0.02 * j, 0);
      if ((c - place_W).norm() <= search_radius + 1e-9 && free(c)) candidates.push_back(c);
    }
  std::stable_sort(candidates.begin(), candidates.end(), [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return (a - place_W).norm() < (b - place_W).norm() - 1e-9;
  });
  std::vector<Eigen::Vector3d> places;
  for (const Eigen::Vector3d& c : candidates) {
    if (int(places.size()) == count) break;
    const bool apart = std::all_of(places.begin(), places.end(),
                                   [&](const Eigen::Vector3d& p) { return (p - c).norm() >= 0.05 - 1e-9; });
    if (apart && reachable(c)) places.push_back(c);
  }
  if (places.empty()) places.push_back(place_W);
  return places;
}

// Sets an arm's place and further places from FreePlaces.
void SetPlaces(const std::vector<Eigen::Vector3d>& places, Eigen::Vector3d* place_W,
               std::vector<Eigen::Vector3d>* more_places_W) {
  *place_W = places.front();
  more_places_W->assign(places.begin() + 1, places.end());
}

// The rest of the cell as the planner was told it, for the independent
// check of a motion by arm `arm` (0 or 1; `robot` stands in for the other
// arm): the world's obstacles, what was put down, the other arm at its start.
CellObstacles Cell(const ClearRequest& request, const std::vector<PlacedObject>& placed, int arm,
                   const grasping::RobotModel* robot) {
  CellObstacles cell;
  cell.boxes_W = request.world.obstacles_W;
  for (const PlacedObject& o : placed) cell.meshes_W.push_back({o.mesh, o.X_WO});
  if (request.world.second_arm) {
    cell.other_arm = robot;  // the same arm and gripper model
    cell.X_WB_other = arm == 1 ? request.world.X_WB : request.world.second_arm->X_WB;
    cell.q_other = arm == 1 ? request.world.q_start : request.world.second_arm->q_start;
  }
  return cell;
}

// What a push attempt did, for the run's log and report.
struct PushAttempt {
  bool executed = false;  // the run goes on with a fresh scan
  std::string outcome;
};

// The fallback when no recognised object has a feasible grasp: plan a push
// (grasping/push.h), check it independently against the truth, execute it
// in physics and count it in the run.
PushAttempt TryPush(const ClearRequest& request, const grasping::PickRequest& pr, Scene* scene,
                    const std::vector<PlacedObject>& placed, const Gripper& gripper,
                    std::vector<grasping::PushOptions::Tried>* failed, ClearRun* r) {
  PushAttempt a;
  grasping::PushOptions options = request.push_options;
  options.failed.insert(options.failed.end(), failed->begin(), failed->end());
  const grasping::PushResult push = grasping::PlanPush(pr, options);
  if (!push) return a.outcome = std::string("no push: ") + grasping::PushStatusToString(push.status) + ": " + push.message, a;
  const recognition::RecognizedObject& o = pr.recognition->objects[size_t(push.object)];
  const int target = MatchTruth(*scene, o.model, o.X_WO, request.match_distance);
  if (target < 0) return a.outcome = "no push: the " + o.model + " to push is not there", a;
  grasping::RobotModel robot = *request.robot;
  robot.AttachGripper(gripper, 0.0);
  const Eigen::Isometry3d X_WB = push.arm == 1 ? request.world.second_arm->X_WB : request.world.X_WB;
  const CellObstacles cell = Cell(request, placed, push.arm, &robot);
  const MotionCheckResult check = CheckMotion(*scene, target, robot, X_WB, push.segments, 0.004, -1, &cell);
  if (check.colliding) {
    ++r->colliding_plans;
    return a.outcome = "colliding push plan (" + check.contact + ")", a;
  }
  const int before = Present(*scene);
  const PushExecution done = ExecutePush(scene, target, robot, X_WB, push, request.push_execution);
  a.executed = true;
  if (done.outcome == PushOutcome::kArmTouched && scene->has_arm()) ++r->link_contacts;
  ++r->pushes;
  r->pushes_force_limited += done.force_limited;
  r->push_stroke_peak_force = std::max(r->push_stroke_peak_force, done.stroke_peak_force);
  r->push_peak_force = std::max(r->push_peak_force, done.peak_force);
  r->disturbances += int(done.disturbed.size());
  r->lost += before - Present(*scene);
  if (!done) failed->push_back({push.centre_W, push.direction_W});  // not this way again
  char line[240];
  std::snprintf(line, sizeof line,
                "%s %s#%d %.0f mm along (%.2f, %.2f): moved %.0f mm, peak force %.1f N on the stroke%s, %.1f N in all",
                push.kind == grasping::PushKind::kRoll ? "rolled" : "pushed", o.model.c_str(), target,
                push.distance * 1000, push.direction_W.x(), push.direction_W.y(),
                done.moved * 1000, done.stroke_peak_force, done.force_limited ? " (stopped at the limit)" : "",
                done.peak_force);
  a.outcome = line + (done ? std::string() : "; " + done.message);
  return a;
}

// The camera's pose checked against the box (ClearRequest::correct_camera):
// cloud.X_WC corrected, or false (the run stops) when it is beyond the bound.
bool CheckCamera(const ClearRequest& request, const Scan& scan, int run, recognition::ScanCloud* cloud, ClearRun* r) {
  const recognition::CameraCorrectionResult c =
      recognition::CorrectCameraPose(*cloud, request.world.box, request.camera_correction);
  ++r->camera_scans;
  if (c.status == recognition::CameraCorrectionStatus::kCorrected) ++r->camera_corrected;
  // Logged unless the box is where the world says (the table counts every scan).
  if (request.log && c.status != recognition::CameraCorrectionStatus::kWithinTolerance)
    request.log("run " + std::to_string(run) + ": camera " + recognition::CameraCorrectionStatusToString(c.status) +
                ": " + c.message);
  if (!c) {
    r->stop_reason = std::string("camera ") + recognition::CameraCorrectionStatusToString(c.status) + ": " + c.message;
    return false;
  }
  cloud->X_WC = c.X_WC;
  const Eigen::Isometry3d& X_WC_true = scan.camera.X_WC;
  r->camera_error = std::max(r->camera_error, (c.X_WC.translation() - X_WC_true.translation()).norm());
  r->camera_error_rad =
      std::max(r->camera_error_rad, Eigen::AngleAxisd(c.X_WC.linear().transpose() * X_WC_true.linear()).angle());
  return true;
}

}  // namespace

Eigen::Isometry3d Perturb(const Eigen::Isometry3d& X, const PoseError& e, std::mt19937_64& rng) {
  auto direction = [&]() {
    std::normal_distribution<double> n(0.0, 1.0);
    Eigen::Vector3d d;
    do d = Eigen::Vector3d(n(rng), n(rng), n(rng));
    while (d.norm() < 1e-6);
    return d.normalized();
  };
  const Eigen::Vector3d shift = e.metres * direction();
  const Eigen::AngleAxisd turn(e.radians, direction());
  Eigen::Isometry3d out = X;
  // Turned about its own origin, then shifted.
  out.linear() = turn.toRotationMatrix() * X.linear();
  out.translation() += shift;
  return out;
}

ClearReport ClearBoxes(const ClearRequest& request) {
  if (!request.robot) throw SimError("box clearing needs a robot");
  if (request.runs < 1 || request.runs > 1000)
    throw SimError("runs must be in [1, 1000], got " + std::to_string(request.runs));
  std::vector<const recognition::Database*> databases;
  std::map<std::string, size_t> database_index;
  for (const auto& [model, count] : request.objects) {
    const auto it = request.databases.find(model);
    if (it == request.databases.end() || !it->second) throw SimError("no database for model '" + model + "'");
    if (!database_index.count(model)) {
      database_index[model] = databases.size();
      databases.push_back(it->second);
    }
    (void)count;
  }
  std::string error;
  if (!request.execution.IsValid(&error)) throw SimError(error);
  if (request.places < 1 || request.places > grasping::PickWorld::kMaxPlaces)
    throw SimError("places must be in [1, " + std::to_string(grasping::PickWorld::kMaxPlaces) + "]");
  const bool physics = request.execute == ExecuteMode::kPhysics;
  // One gripper for the whole experiment: the physics world holds one.
  const Gripper& gripper = databases.front()->artifact().gripper;
  for (const recognition::Database* d : databases)
    if (d->artifact().gripper.name != gripper.name)
      throw SimError("the databases were compiled for different grippers ('" + gripper.name + "', '" +
                     d->artifact().gripper.name + "'); one box-clearing run uses one");
  if (request.simulate_arm && !physics) throw SimError("a simulated arm needs execution in physics");
  if (request.simulate_arm && request.world.second_arm)
    throw SimError("the simulated arm is one arm: this world has a second one (simulate it kinematically)");
  ClearReport report;
  report.execute = ExecuteModeToString(request.execute);
  report.arm = request.simulate_arm ? "simulated" : "kinematic";
  auto describe = [](const char* what, const PoseError& e) {
    return e.any() ? std::string(what) + " off by " + std::to_string(e.metres * 1000).substr(0, 4) + " mm / " +
                         std::to_string(e.radians * 180 / M_PI).substr(0, 4) + " deg"
                   : std::string();
  };
  report.errors = describe("object poses", request.object_pose_error);
  const std::string camera_error = describe("camera pose", request.camera_pose_error);
  if (!camera_error.empty()) report.errors += (report.errors.empty() ? "" : ", ") + camera_error;
  for (const auto& [model, count] : request.objects)
    report.objects += (report.objects.empty() ? "" : ",") + model + ":" + std::to_string(count);
  // The arm with its gripper, to find places on the table it reaches.
  grasping::RobotModel carrying = *request.robot;
  carrying.AttachGripper(gripper, gripper.max_opening);
  grasping::SegmentFailureModel failures;  // learnt over the whole experiment, as a robot would
  grasping::PickWorkspace pick_workspace;
  recognition::RecognitionWorkspace recognition_workspace;
  for (int run = 1; run <= request.runs; ++run) {
    SceneRequest scene_request;
    scene_request.objects = request.objects;
    scene_request.seed = request.seed * 1000 + uint64_t(run);
    scene_request.catalog = request.catalog;
    scene_request.library = request.library;
    scene_request.box = request.world.box;
    if (physics) {
      scene_request.gripper = gripper;
      scene_request.finger_force = request.finger_force;
    }
    if (request.simulate_arm) scene_request.arm = SceneRequest::Arm{request.robot, request.world.X_WB, request.world.q_start};
    std::mt19937_64 error_rng(scene_request.seed * 31 + 17);
    std::unique_ptr<Scene> scene = Scene::Create(scene_request);
    ClearRun r;
    r.run = run;
    r.objects = Present(*scene);
    int trials = 0, attempts = 0;
    int pushes_in_a_row = 0;  // pushes since the last pick found a grasp
    bool after_push = false;  // the last attempt was a push
    std::vector<grasping::PushOptions::Tried> failed_pushes;  // pushes of this run that moved nothing
    const int max_attempts = 2 * r.objects + 5;
    std::vector<PlacedObject> placed;  // on the table, in this run
    // Objects put down keep the largest one's radius and 2 cm between them:
    // held tilted, an object's footprint is up to its bounding box's half
    // diagonal.
    double place_clearance = 0.02;
    for (const SceneObject& o : scene->objects())
      place_clearance = std::max(place_clearance, 0.02 + o.model->mesh.Bounds().sizes().norm() / 2);
    while (Present(*scene) > 0) {
      if (++attempts > max_attempts) {
        r.stop_reason = "gave up after " + std::to_string(max_attempts) + " attempts";
        break;
      }
      KinectNoise noise;
      const Scan scan = RenderScan(*scene, request.camera, noise, scene_request.seed * 7919 + uint64_t(attempts));
      recognition::ScanCloud cloud = ToScanCloud(scan);
      // A camera calibrated wrongly: the runtime is told this X_WC.
      if (request.camera_pose_error.any()) cloud.X_WC = Perturb(cloud.X_WC, request.camera_pose_error, error_rng);
      if (request.correct_camera && !CheckCamera(request, scan, run, &cloud, &r)) break;
      recognition::RecognitionRequest rr;
      rr.databases = databases;
      rr.scan = &cloud;
      rr.options = request.recognition;
      recognition::RecognitionResult recognition = recognition::Recognize(rr, &recognition_workspace);
      if (request.object_pose_error.any())
        for (recognition::RecognizedObject& o : recognition.objects)
          o.X_WO = Perturb(o.X_WO, request.object_pose_error, error_rng);
      int detections = 0;
      for (const recognition::RecognizedObject& o : recognition.objects)
        if (MatchTruth(*scene, o.model, o.X_WO, request.match_distance) >= 0) ++detections;
      grasping::PickRequest pr;
      pr.databases = databases;
      pr.scan = &cloud;
      pr.recognition = &recognition;
      pr.robot = request.robot;
      // What was put down on the table is in the planning scene, and the
      // next object goes down beside it.
      pr.world = request.world;
      for (const PlacedObject& o : placed) pr.world.obstacles_W.push_back(o.box_W);
      SetPlaces(FreePlaces(request.world.place_W, request.place_search_radius, request.world.box, placed,
                           place_clearance, carrying, request.world.X_WB, request.world.q_start, request.places),
                &pr.world.place_W, &pr.world.more_places_W);
      if (pr.world.second_arm && pr.world.second_arm->place_W)
        SetPlaces(FreePlaces(*request.world.second_arm->place_W, request.place_search_radius, request.world.box,
                             placed, place_clearance, carrying, request.world.second_arm->X_WB,
                             request.world.second_arm->q_start, request.places),
                  &pr.world.second_arm->place_W.value(), &pr.world.second_arm->more_places_W);
      pr.options = request.pick;
      pr.failure_model = &failures;
      pr.workspace = &pick_workspace;
      const grasping::PickResult pick = grasping::Pick(pr);
      // `also_log`: the log says the same, "run R: " + outcome.
      auto attempt_done = [&](const std::string& outcome, bool also_log = false) {
        if (also_log && request.log) request.log("run " + std::to_string(run) + ": " + outcome);
        if (!request.on_attempt) return;
        ClearAttempt a;
        a.run = run;
        a.attempt = attempts;
        a.objects = r.objects;
        a.present_after = Present(*scene);
        a.outcome = outcome;
        a.request = &pr;
        a.pick = &pick;
        request.on_attempt(a);
      };
      if (pick && after_push) ++r.pushes_freed;
      if (pick) pushes_in_a_row = 0;
      after_push = false;
      // Nothing graspable among what was recognised: push one and scan again.
      if (!pick && pick.status == grasping::PickStatus::kNoFeasibleGrasp && physics && request.push &&
          pushes_in_a_row < request.max_pushes_in_a_row && !recognition.objects.empty()) {
        const PushAttempt push = TryPush(request, pr, scene.get(), placed, gripper, &failed_pushes, &r);
        if (request.log) request.log("run " + std::to_string(run) + ": " + push.outcome);
        if (push.executed) {
          ++trials;
          ++pushes_in_a_row;
          after_push = true;
          attempt_done(push.outcome);
          continue;
        }
      }
      if (!pick) {
        attempt_done(std::string("no pick: ") + grasping::PickStatusToString(pick.status) + ": " + pick.message);
        r.stop_reason = std::string(grasping::PickStatusToString(pick.status)) + ": " + pick.message;
        DiagnoseRunEnd(*scene, recognition, pr, pick, request.match_distance, &r, &report.blockers);
        if (!request.failure_dir.empty()) {
          PrepareOutputDirectory(request.failure_dir);
          WriteScanFiles(request.failure_dir + "/run_" + std::to_string(run), scan);
        }
        if (request.log)
          for (const SceneObject& o : scene->objects())
            if (o.present) {
              std::ostringstream where;
              where.precision(3);
              where << o.X_WO.translation().transpose() << ", axis z " << o.X_WO.linear().col(2).transpose();
              request.log("run " + std::to_string(run) + ": left in the box: " + o.model->name + " at " + where.str());
            }
        break;
      }
      ++trials;
      const recognition::RecognizedObject& picked = recognition.objects[pick.object];
      const int target = MatchTruth(*scene, picked.model, picked.X_WO, request.match_distance);
      if (target < 0) {
        ++r.wrong_objects;
        attempt_done("picked a " + picked.model + " that is not there", /*also_log=*/true);
        continue;
      }
      // The independent check, with the gripper opened as the pick opened it.
      grasping::RobotModel robot = *request.robot;
      robot.AttachGripper(gripper, pick.grasp.opening);
      const Eigen::Isometry3d X_WB = pick.arm == 1 ? request.world.second_arm->X_WB : request.world.X_WB;
      const CellObstacles cell = Cell(request, placed, pick.arm, &robot);
      const MotionCheckResult check = CheckMotion(*scene, target, robot, X_WB, pick.segments, 0.004, -1, &cell);
      if (check.colliding) {
        ++r.colliding_plans;
        attempt_done("colliding plan (" + check.contact + ")", /*also_log=*/true);
        continue;
      }
      ClearPick p;
      p.model = picked.model;
      p.detections = detections;
      p.present = Present(*scene);
      p.selection_s = pick.timings.selection_s;
      p.planning_s = pick.timings.planning_s;
      p.arm = pick.arm;
      if (physics) {
        const int before = Present(*scene);
        const ExecutionResult done = ExecutePick(scene.get(), target, robot, X_WB, pick, request.execution);
        ++r.executed;
        if (done.arm_simulated) {
          r.link_contacts += done.status == ExecutionStatus::kArmTouched;
          r.tracking_tcp_max = std::max(r.tracking_tcp_max, done.tracking_tcp_max);
          r.tracking_joint_max = std::max(r.tracking_joint_max, done.tracking_joint_max);
          r.arm_torque_share = std::max(r.arm_torque_share, done.arm_torque_share);
          r.tracking_tcp_per_pick.push_back(done.tracking_tcp_max);
          // A lag beyond what a pad's contact tolerates is worth a line: where, and what held the arm back.
          if (request.log && done.tracking_tcp_max > 0.002)
            request.log("run " + std::to_string(run) + ": the arm lagged " +
                        std::to_string(done.tracking_tcp_max * 1000).substr(0, 5) + " mm behind its plan in the " +
                        done.tracking_worst_in + " at t = " + std::to_string(done.tracking_worst_s).substr(0, 5) +
                        " s (" + (done.tracking_worst_contact.empty() ? "the gripper touching nothing but the target"
                                                                      : done.tracking_worst_contact) +
                        "); 2 mm first in the " + done.tracking_lag_in + " at t = " +
                        std::to_string(done.tracking_lag_s).substr(0, 5) + " s (" +
                        (done.tracking_lag_contact.empty() ? "nothing but the target" : done.tracking_lag_contact) + ")");
        }
        p.disturbed = int(done.disturbed.size());
        r.disturbances += p.disturbed;
        const int left = before - Present(*scene);
        r.lost += left - (bool(done) ? 1 : 0);
        if (!bool(done)) {
          if (request.log)
            request.log("run " + std::to_string(run) + ": grasp of " + picked.model + "#" + std::to_string(target) +
                        " (" + pick.grasp.key + ") failed: " + done.message);
          ++r.failures[FailureCause(done)];
          attempt_done("grasp failed: " + done.message);
          continue;
        }
        ++r.grasp_successes;
        // Where it came to rest on the table (the physics leaves it there;
        // the scene no longer counts it).
        const SceneObject& down = scene->objects()[size_t(target)];
        placed.push_back(Placed(down, down.X_WO));
        attempt_done("held and carried out");
      } else {
        // Where the plan puts it down: as grasped at the end of the approach,
        // carried to the end of the retreat.
        const SceneObject& o = scene->objects()[size_t(target)];
        const grasping::TimedPath* approach = detail::FindSegment(pick.segments, grasping::Segment::kApproach);
        if (approach && !approach->joints.empty()) {
          const Eigen::Isometry3d X_GO = (X_WB * robot.TcpPose(approach->joints.back())).inverse() * o.X_WO;
          placed.push_back(Placed(o, X_WB * robot.TcpPose(pick.segments.back().joints.back()) * X_GO));
        }
        scene->Remove(size_t(target));
        scene->Settle();
        attempt_done("removed (teleport)");
      }
      p.trials = trials;
      r.picks.push_back(p);
      trials = 0;
    }
    r.cleared = Present(*scene) == 0;
    if (r.cleared)
      r.end = kRunEndBoxEmpty;
    else if (r.end.empty())
      r.end = kRunEndOther;
    std::vector<double> selection, planning;
    double trial_sum = 0;
    for (const ClearPick& p : r.picks) {
      selection.push_back(p.selection_s);
      planning.push_back(p.planning_s);
      trial_sum += p.trials;
    }
    // Failed attempts after the last success count against the run too.
    r.failed_trials_at_end = trials;
    r.trials_per_object = r.picks.empty() ? 0.0 : (trial_sum + trials) / double(r.picks.size());
    r.selection_s = Median(selection);
    r.planning_s = Median(planning);
    if (request.log)
      request.log("run " + std::to_string(run) + "/" + std::to_string(request.runs) + ": " +
                  std::to_string(r.picks.size()) + " of " + std::to_string(r.objects) + " picked" +
                  (r.cleared ? "" : " (" + r.stop_reason + ")"));
    report.runs.push_back(std::move(r));
  }
  return report;
}

namespace {

// The whole experiment in numbers, named as table.json names them.
struct Summary {
  int runs = 0, cleared = 0, objects = 0, picked = 0, trials = 0;
  double trials_per_object = 0;
  double detected_per_scan = 0;  // detections / present, over all scans that led to a pick
  double selection_s_median = 0, planning_s_median = 0;
  int colliding_plans = 0, wrong_objects = 0, executed = 0, grasp_successes = 0;
  double grasp_success_rate = 0;
  int disturbances = 0, lost = 0, second_arm_picks = 0;
  int pushes = 0, pushes_freed = 0, pushes_force_limited = 0;
  double push_stroke_peak_force = 0, push_peak_force = 0;  // N
  int camera_scans = 0, camera_corrected = 0;
  double camera_error = 0, camera_error_rad = 0;  // the largest over all runs
  int link_contacts = 0;
  double tracking_tcp_max = 0, tracking_joint_max = 0, arm_torque_share = 0;  // the largest over all runs
  double tracking_tcp_median = 0;  // m: the median over executed picks of each one's largest TCP error
  std::map<std::string, int> ends;      // runs by how they ended (ClearRun::end)
  std::map<std::string, int> failures;  // failed executions by cause (ClearRun::failures)
};

Summary Summarise(const ClearReport& report) {
  Summary s;
  std::vector<double> selection, planning, tracking;
  int detections = 0, present = 0;
  for (const ClearRun& r : report.runs) {
    ++s.runs;
    s.cleared += r.cleared;
    ++s.ends[r.end];
    for (const auto& [cause, count] : r.failures) s.failures[cause] += count;
    s.objects += r.objects;
    s.picked += int(r.picks.size());
    s.colliding_plans += r.colliding_plans;
    s.wrong_objects += r.wrong_objects;
    s.executed += r.executed;
    s.grasp_successes += r.grasp_successes;
    s.disturbances += r.disturbances;
    s.lost += r.lost;
    s.pushes += r.pushes;
    s.pushes_freed += r.pushes_freed;
    s.pushes_force_limited += r.pushes_force_limited;
    s.push_stroke_peak_force = std::max(s.push_stroke_peak_force, r.push_stroke_peak_force);
    s.push_peak_force = std::max(s.push_peak_force, r.push_peak_force);
    s.camera_scans += r.camera_scans;
    s.camera_corrected += r.camera_corrected;
    s.camera_error = std::max(s.camera_error, r.camera_error);
    s.camera_error_rad = std::max(s.camera_error_rad, r.camera_error_rad);
    s.link_contacts += r.link_contacts;
    s.tracking_tcp_max = std::max(s.tracking_tcp_max, r.tracking_tcp_max);
    s.tracking_joint_max = std::max(s.tracking_joint_max, r.tracking_joint_max);
    s.arm_torque_share = std::max(s.arm_torque_share, r.arm_torque_share);
    tracking.insert(tracking.end(), r.tracking_tcp_per_pick.begin(), r.tracking_tcp_per_pick.end());
    for (const ClearPick& p : r.picks) {
      s.second_arm_picks += p.arm == 1;
      selection.push_back(p.selection_s);
      planning.push_back(p.planning_s);
      detections += p.detections;
      present += p.present;
      s.trials += p.trials;
    }
    s.trials += r.failed_trials_at_end;
  }
  s.trials_per_object = s.picked ? double(s.trials) / s.picked : 0.0;
  s.detected_per_scan = present ? double(detections) / present : 0.0;
  s.selection_s_median = Median(selection);
  s.planning_s_median = Median(planning);
  s.tracking_tcp_median = Median(tracking);
  s.grasp_success_rate = s.executed ? double(s.grasp_successes) / s.executed : 0.0;
  return s;
}

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(Summary, runs, cleared, objects, picked, trials, trials_per_object,
                                   detected_per_scan, selection_s_median, planning_s_median, colliding_plans,
                                   wrong_objects, executed, grasp_successes, grasp_success_rate, disturbances, lost,
                                   second_arm_picks, pushes, pushes_freed, pushes_force_limited, push_stroke_peak_force,
                                   push_peak_force, camera_scans, camera_corrected, camera_error, camera_error_rad,
                                   link_contacts, tracking_tcp_max, tracking_joint_max, arm_torque_share,
                                   tracking_tcp_median, ends, failures)

std::string Joined(const std::vector<std::string>& parts, const char* separator) {
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? "" : separator) + p;
  return out;
}

// Every value here is finite: medians of none are 0.
std::string Fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

}  // namespace

ClearTable MakeClearTable(const ClearReport& report) {
  const bool physics = report.execute == "physics";
  ClearTable table;
  table.title = "Box clearing: " + report.objects + " (execution: " + report.execute +
                (report.arm == "simulated" ? ", the arm simulated" : "") +
                (report.errors.empty() ? "" : "; injected errors: " + report.errors) + ")";
  table.columns = {"run",
                   "objects",
                   "cleared",
                   "detected / present per scan",
                   "grasp selection (s, median)",
                   "planning (s, median)",
                   "trials per object",
                   "colliding plans",
                   "left (the best candidate's first blocker)"};
  if (physics)
    table.columns.insert(table.columns.end(),
                         {"grasps succeeded / executed", "pushes (freed)", "disturbances", "lost"});
  for (const ClearRun& r : report.runs) {
    std::string detected;
    for (const ClearPick& p : r.picks)
      detected += (detected.empty() ? "" : " ") + std::to_string(p.detections) + "/" + std::to_string(p.present);
    std::vector<std::string> row = {std::to_string(r.run),
                                    std::to_string(r.objects),
                                    r.cleared ? "yes" : "no, " + r.end + ": " + r.stop_reason,
                                    detected,
                                    Fixed(r.selection_s, 3),
                                    Fixed(r.planning_s, 3),
                                    Fixed(r.trials_per_object, 2),
                                    std::to_string(r.colliding_plans),
                                    Joined(r.left, "; ")};
    if (physics)
      row.insert(row.end(), {std::to_string(r.grasp_successes) + " / " + std::to_string(r.executed),
                             std::to_string(r.pushes) + " (" + std::to_string(r.pushes_freed) + ")",
                             std::to_string(r.disturbances), std::to_string(r.lost)});
    table.rows.push_back(std::move(row));
  }
  const Summary s = Summarise(report);
  std::ostringstream line;
  line << s.cleared << " of " << s.runs << " boxes cleared; " << s.picked << " of " << s.objects
       << " objects picked in " << s.trials << " trials (" << Fixed(s.trials_per_object, 3) << " per object); "
       << Fixed(100.0 * s.detected_per_scan, 1) << " % of present objects detected per scan; grasp selection "
       << Fixed(s.selection_s_median, 3) << " s and planning " << Fixed(s.planning_s_median, 3) << " s (medians); "
       << s.colliding_plans << " colliding plans; " << s.wrong_objects << " picks of objects that were not there";
  if (physics)
    line << "; " << s.grasp_successes << " of " << s.executed << " executed grasps succeeded ("
         << Fixed(100.0 * s.grasp_success_rate, 1) << " %), " << s.disturbances << " disturbances, " << s.lost
         << " objects lost, " << s.second_arm_picks << " picks by the second arm; " << s.pushes << " pushes ("
         << s.pushes_freed << " freed a grasp, " << s.pushes_force_limited << " stopped at the force limit; peak force "
         << Fixed(s.push_stroke_peak_force, 1) << " N on the strokes, " << Fixed(s.push_peak_force, 1) << " N in all)";
  if (report.arm == "simulated")
    line << "; the arm simulated: " << s.link_contacts << " executions ended by a link's contact, TCP tracking error "
         << Fixed(1000 * s.tracking_tcp_median, 2) << " mm (median of each pick's largest), at most "
         << Fixed(1000 * s.tracking_tcp_max, 2) << " mm, joints at most " << Fixed(1000 * s.tracking_joint_max, 2)
         << " mrad, torques at most " << Fixed(100 * s.arm_torque_share, 0) << " % of the effort limits";
  if (s.camera_scans)
    line << "; the camera's pose checked against the box in " << s.camera_scans << " scans, corrected in "
         << s.camera_corrected << ", at most " << Fixed(1000 * s.camera_error, 1) << " mm / "
         << Fixed(s.camera_error_rad * 180 / M_PI, 2) << " deg from the truth after the check";
  bool first = true;
  if (!s.failures.empty()) {
    line << "; failed grasps by cause: ";
    for (const auto& [cause, count] : s.failures) line << (first ? "" : ", ") << count << " " << cause, first = false;
  }
  line << ". Runs ended: ";
  first = true;
  for (const auto& [end, count] : s.ends) line << (first ? "" : ", ") << count << " " << end, first = false;
  line << ".";
  table.summary = line.str();
  return table;
}

std::string ClearTableMarkdown(const ClearReport& report) {
  const ClearTable table = MakeClearTable(report);
  std::ostringstream md;
  md << "# " << table.title << "\n\n|";
  for (const std::string& c : table.columns) md << " " << c << " |";
  md << "\n|";
  for (std::size_t i = 0; i < table.columns.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& row : table.rows) {
    md << "|";
    for (const std::string& cell : row) md << " " << cell << " |";
    md << "\n";
  }
  md << "\n" << table.summary << "\n";
  md << "\n## Why the objects left could not be grasped (every candidate of each, at the run's end)\n\n"
     << report.blockers.Markdown();
  return md.str();
}

std::string ClearTableJson(const ClearReport& report) {
  // The runs and the summary through their to_json (sorted keys), under a
  // top level whose keys keep their order: "format" first.
  const nlohmann::json runs = report.runs, summary = Summarise(report);
  nlohmann::ordered_json table;
  table["format"] = kClearTableFormat.ToString();
  table["objects"] = report.objects;
  table["execute"] = report.execute;
  table["arm"] = report.arm;
  table["errors"] = report.errors;
  table["runs"] = nlohmann::ordered_json(runs);
  table["summary"] = nlohmann::ordered_json(summary);
  return table.dump(1) + "\n";
}

}  // namespace graspdb::sim
