// Grasp selection and reach planning on simulated piles (issue 5's targets):
//  - grasp selection time (to the first candidate through the height map and IK);
//  - reach planning, all segments together, and LBKPIECE1 beside RRTConnect on
//    the same joint-space queries (without the straight-move shortcut);
//  - our IK beside KDL's ChainIkSolverPos_LMA on the same pre-grasp targets;
//  - the failure-probability segment order against the fixed path order.
//  - the pick's motion (issue 16, item 5): time-optimal along blended paths
//    against the previous timing (a stop at every waypoint) on the same
//    plans, the limits' largest shares, the blends used, the TCP's distance
//    from the approach line.
// Usage: grasp_bench [--scenes N] [--first-seed S] [--baseline DIR] [--motion-only]
//   --baseline DIR: grasp selection also with the artifacts in DIR (e.g. an
//     earlier commit's databases/), on the same recognition, in the same run.
//   --motion-only: the picks and their motion only (no planner, IK or
//     selection peers).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <kdl/chain.hpp>
#include <kdl/chainiksolverpos_lma.hpp>

#include "bench_cli.h"
#include "graspdb/grasping/pick.h"
#include "graspdb/io/joint_limits_file.h"
#include "graspdb/report/progress.h"
#include "recognition_eval.h"

namespace {

using namespace graspdb;
using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point since) { return std::chrono::duration<double, std::milli>(Clock::now() - since).count(); }

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t i = size_t(pos);
  return i + 1 < v.size() ? v[i] + (pos - i) * (v[i + 1] - v[i]) : v[i];
}

KDL::Frame ToKdl(const Eigen::Isometry3d& X) {
  KDL::Rotation R(X(0, 0), X(0, 1), X(0, 2), X(1, 0), X(1, 1), X(1, 2), X(2, 0), X(2, 1), X(2, 2));
  return KDL::Frame(R, KDL::Vector(X(0, 3), X(1, 3), X(2, 3)));
}

// The same chain in KDL: a fixed segment to each joint, the joint, and the
// flange and TCP offsets at the end.
KDL::Chain ToKdlChain(const grasping::RobotModel& robot) {
  KDL::Chain chain;
  for (int k = 0; k < robot.dof(); ++k) {
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), ToKdl(robot.joint_origins()[k])));
    const Eigen::Vector3d& a = robot.joint_axes()[k];
    chain.addSegment(
        KDL::Segment(KDL::Joint(KDL::Vector::Zero(), KDL::Vector(a.x(), a.y(), a.z()), KDL::Joint::RotAxis),
                     KDL::Frame::Identity()));
  }
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), ToKdl(robot.X_JF() * robot.X_FG())));
  return chain;
}

struct Row {
  explicit Row(std::string n) : name(std::move(n)) {}
  std::string name;
  std::vector<double> ms;
  int solved = 0, total = 0;
};

// A pick's motion: what its segments take, and how close they come to the limits.
struct Motion {
  double total_s = 0, reach_s = 0, approach_s = 0, lift_s = 0, retreat_s = 0;
  double velocity_share = 0, acceleration_share = 0;  // largest |qd| / vmax, |qdd| / amax over the samples
  double approach_off_line = 0;                        // m: the TCP's largest distance from the approach's line
  // Segments at the full deviation, smaller, none (stopping at every
  // waypoint), and single straight moves (two waypoints: nothing to blend).
  int blended = 0, reduced = 0, stopping = 0, straight = 0;
};

Motion Measure(const grasping::PickResult& pick, const grasping::RobotModel& arm, double full_deviation,
               double line_deviation) {
  Motion m;
  for (const grasping::TimedPath& p : pick.segments) {
    const double d = p.duration();
    m.total_s += d;
    switch (p.segment) {
      case grasping::Segment::kApproach: m.approach_s += d; break;
      case grasping::Segment::kLift: m.lift_s += d; break;
      case grasping::Segment::kRetreat: m.retreat_s += d; break;
      default: m.reach_s += d;
    }
    const bool line = p.segment == grasping::Segment::kApproach || p.segment == grasping::Segment::kLift;
    const double full = line ? line_deviation : full_deviation;
    if (p.joints.size() <= 2) ++m.straight;
    else if (p.max_deviation >= full && full > 0) ++m.blended;
    else if (p.max_deviation > 0) ++m.reduced;
    else ++m.stopping;
    for (size_t i = 0; i < p.samples.t.size(); ++i)
      for (int k = 0; k < arm.dof(); ++k) {
        m.velocity_share = std::max(m.velocity_share, std::abs(p.samples.qd[i][k]) / arm.max_velocity()[k]);
        m.acceleration_share = std::max(m.acceleration_share, std::abs(p.samples.qdd[i][k]) / arm.max_acceleration()[k]);
      }
    if (p.segment == grasping::Segment::kApproach && !p.joints.empty()) {
      const Eigen::Vector3d a = arm.TcpPose(p.joints.front()).translation(), b = arm.TcpPose(p.joints.back()).translation();
      for (double t = 0; t <= d; t += 0.002) {
        const Eigen::Vector3d x = arm.TcpPose(grasping::JointsAt(p, t)).translation();
        const double u = std::clamp((x - a).dot(b - a) / std::max((b - a).squaredNorm(), 1e-12), 0.0, 1.0);
        m.approach_off_line = std::max(m.approach_off_line, (x - a - u * (b - a)).norm());
      }
    }
  }
  return m;
}

void Print(const Row& r) {
  std::printf("| %-42s | %5d | %6.1f %% | %9.2f | %9.2f | %9.2f |\n", r.name.c_str(), r.total,
              r.total ? 100.0 * r.solved / r.total : 0.0, Quantile(r.ms, 0.5), Quantile(r.ms, 0.95),
              Quantile(r.ms, 0.99));
}

}  // namespace

int main(int argc, char** argv) {
  const bool quiet = bench::TakeFlag(&argc, argv, "--quiet");
  const bool motion_only = bench::TakeFlag(&argc, argv, "--motion-only");
  int scenes = 30;
  uint64_t first_seed = 1;
  std::string baseline;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string f = argv[i];
    if (f == "--scenes")
      scenes = std::atoi(argv[i + 1]);
    else if (f == "--first-seed")
      first_seed = std::strtoull(argv[i + 1], nullptr, 10);
    else if (f == "--baseline")
      baseline = argv[i + 1];
    else {
      std::fprintf(stderr,
                   "usage: grasp_bench [--scenes N] [--first-seed S] [--baseline DIR] [--motion-only] [--quiet]\n");
      return 2;
    }
  }
  if (argc % 2 == 0) {
    std::fprintf(stderr, "grasp_bench: %s needs a value\n", argv[argc - 1]);
    return 2;
  }
  const std::string source = GRASPDB_SOURCE_DIR;
  sim::ModelLibrary library(source + "/models/objects/catalog.json");
  std::vector<recognition::Database> dbs(bench::ModelNames().size());
  std::vector<const recognition::Database*> db_ptrs;
  for (size_t i = 0; i < dbs.size(); ++i) {
    if (!recognition::Database::Load(source + "/databases/" + bench::ModelNames()[i] + ".graspdb", &dbs[i])) return 1;
    db_ptrs.push_back(&dbs[i]);
  }
  std::vector<recognition::Database> baseline_dbs(baseline.empty() ? 0 : dbs.size());
  std::vector<const recognition::Database*> baseline_ptrs;
  for (size_t i = 0; i < baseline_dbs.size(); ++i) {
    const auto r = recognition::Database::Load(baseline + "/" + bench::ModelNames()[i] + ".graspdb", &baseline_dbs[i]);
    if (!r) {
      std::fprintf(stderr, "grasp_bench: %s\n", r.message.c_str());
      return 1;
    }
    baseline_ptrs.push_back(&baseline_dbs[i]);
  }
  grasping::RobotModel arm;
  std::string error;
  if (!io::LoadRobot(source + "/models/robots/iiwa14_graspdb.urdf", "", &arm, &error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  const grasping::PickWorld world = grasping::DefaultPickWorld(arm.dof());
  const KDL::Chain chain = ToKdlChain(arm);
  KDL::ChainIkSolverPos_LMA kdl(chain);

  Row selection("grasp selection (ms)"), planning("reach planning, all segments (ms)");
  Row selection_columns("  same, neighbours as map columns (ms)");
  Row selection_baseline("  same, the --baseline artifacts (ms)");
  Row planning_fixed("  same, fixed segment order (ms)"), pick_total("pick, recognition excluded (ms)");
  Row lbkpiece("LBKPIECE1 + wrist projection (ms)"), rrt("RRTConnect (ms)");
  Row lbkpiece_default("LBKPIECE1 + OMPL's default projection (ms)");
  Row ik_ours("IK: ours, DLS + 12 restarts (ms)"), ik_kdl("IK: KDL ChainIkSolverPos_LMA (ms)");
  int picked = 0, no_pick = 0, same_paths = 0;
  std::vector<Motion> motion_now, motion_before;
  Row planning_before("  reach planning, previous timing (ms)");
  recognition::RecognitionWorkspace rws;
  grasping::PickWorkspace pws;
  grasping::SegmentFailureModel failures, failures_fixed;
  report::Progress progress("grasp_bench scenes", scenes, quiet);
  for (int s = 0; s < scenes; ++s) {
    progress.Update(s, "seed " + std::to_string(first_seed + uint64_t(s)));
    const uint64_t seed = first_seed + uint64_t(s);
    bench::EvalScene scene = bench::MakeScene(seed, &library, 1.0);
    recognition::RecognitionRequest rr;
    rr.databases = db_ptrs;
    rr.scan = &scene.cloud;
    const recognition::RecognitionResult rec = recognition::Recognize(rr, &rws);
    grasping::PickRequest pr;
    pr.databases = db_ptrs;
    pr.scan = &scene.cloud;
    pr.recognition = &rec;
    pr.robot = &arm;
    pr.world = world;
    pr.failure_model = &failures;
    pr.workspace = &pws;
    const grasping::PickResult pick = grasping::Pick(pr);
    grasping::PickRequest fixed = pr;
    fixed.options.fixed_segment_order = true;
    fixed.failure_model = &failures_fixed;
    const grasping::PickResult pick_fixed = motion_only ? grasping::PickResult() : grasping::Pick(fixed);
    // The same pick made another way, on a copy of the failure model (so
    // that it does not teach the main run), timed into `row`.
    auto select_again = [&](grasping::PickRequest other, Row* row) {
      grasping::SegmentFailureModel own_failures = failures;
      other.failure_model = &own_failures;
      const grasping::PickResult again = grasping::Pick(other);
      row->ms.push_back(1000 * again.timings.selection_s);
      ++row->total;
      row->solved += bool(again);
    };
    // The previous timing on the same request (a copy of the failure model,
    // so the same segment order): the same paths, stopping at every waypoint.
    grasping::PickRequest previous = pr;
    previous.options.planning.timing.time_optimal = false;
    grasping::SegmentFailureModel previous_failures = failures;
    previous.failure_model = &previous_failures;
    const grasping::PickResult pick_previous = grasping::Pick(previous);
    // Before issue 14, side by side: the neighbours as height-map columns.
    grasping::PickRequest columns = pr;
    columns.options.exact_neighbours = false;
    if (!motion_only) select_again(columns, &selection_columns);
    if (!baseline_ptrs.empty() && !motion_only) {
      grasping::PickRequest before = pr;
      before.databases = baseline_ptrs;
      select_again(before, &selection_baseline);
    }
    selection.ms.push_back(1000 * pick.timings.selection_s);
    ++selection.total;
    if (!pick) {
      ++no_pick;
      std::fprintf(stderr, "seed %llu: %s\n", (unsigned long long)seed, pick.message.c_str());
      continue;
    }
    ++picked;
    ++selection.solved;
    planning.ms.push_back(1000 * pick.timings.planning_s);
    planning.total = ++planning.solved;
    pick_total.ms.push_back(1000 * pick.timings.total_s);
    pick_total.total = ++pick_total.solved;
    if (pick_fixed) {
      planning_fixed.ms.push_back(1000 * pick_fixed.timings.planning_s);
      ++planning_fixed.solved;
    }
    planning_fixed.total += !motion_only;
    if (pick_previous) {
      const grasping::TimingOptions& timing = pr.options.planning.timing;
      motion_now.push_back(Measure(pick, arm, timing.max_deviation, timing.line_max_deviation));
      motion_before.push_back(Measure(pick_previous, arm, 0, 0));
      planning_before.ms.push_back(1000 * pick_previous.timings.planning_s);
      planning_before.total = ++planning_before.solved;
      bool same = pick.segments.size() == pick_previous.segments.size();
      for (size_t i = 0; same && i < pick.segments.size(); ++i)
        same = pick.segments[i].joints == pick_previous.segments[i].joints;
      same_paths += same;
    }
    if (motion_only) continue;

    // The same collision world as the pick's, for the peers.
    const recognition::RecognizedObject& object = rec.objects[pick.object];
    const recognition::Database& db = *db_ptrs[object.database];
    std::vector<Eigen::Vector3f> points;
    grasping::WorldPoints(scene.cloud, &points);
    grasping::PickWorkspace workspace;
    const grasping::TargetScene target = grasping::BuildTargetScene(points, pr, size_t(pick.object), world, &workspace);
    grasping::RobotModel robot = arm;
    const Gripper& g = db.artifact().gripper;
    robot.AttachGripper(g, pick.grasp.opening);
    grasping::CollisionWorld check = target.World(&robot, world, pr.options.collision_margin);
    check.SetTarget(db.artifact().distance_grid, object.X_WO);
    const std::vector<std::pair<grasping::JointVector, grasping::JointVector>> queries = {
        {world.q_start, pick.q_over}, {pick.q_over, pick.q_pregrasp}, {world.q_start, pick.q_pregrasp}};
    for (int variant = 0; variant < 3; ++variant) {
      grasping::PlanningOptions po;
      po.planner = variant == 2 ? grasping::PlannerKind::kRrtConnect : grasping::PlannerKind::kLbkpiece;
      po.wrist_projection = variant != 1;
      po.straight_first = false;
      grasping::ReachPlanner planner(&check, po);
      Row& row = variant == 0 ? lbkpiece : variant == 1 ? lbkpiece_default : rrt;
      for (const auto& [from, to] : queries) {
        const grasping::SegmentOutcome o =
            planner.PlanJoint(grasping::Segment::kToPregrasp, from, to, Clock::now() + std::chrono::seconds(2));
        if (!o && getenv("WHY")) std::fprintf(stderr, "%s\n", o.message.c_str());
        ++row.total;
        row.ms.push_back(1000 * o.seconds);
        if (o && o.seconds <= 2.0) ++row.solved;
      }
    }
    // IK on the pre-grasp targets of the candidates that passed the height map.
    int targets = 0;
    for (const grasping::GraspCandidate& c : pick.all_candidates) {
      if (c.object != size_t(pick.object) || c.removed_by == grasping::PickStage::kFromBelow ||
          c.removed_by == grasping::PickStage::kHeightMap)
        continue;
      if (++targets > 40) break;
      const Eigen::Isometry3d X_BPre = world.X_WB.inverse() * c.X_WPre;
      grasping::IkOptions io;
      Clock::time_point t0 = Clock::now();
      const grasping::IkResult ours = grasping::SolveIkFromSeeds(robot, X_BPre, {pick.q_over}, io, nullptr);
      ik_ours.ms.push_back(Ms(t0));
      ++ik_ours.total;
      ik_ours.solved += bool(ours);
      // KDL from the same seeds: q_over, then 12 random ones within the limits.
      t0 = Clock::now();
      bool ok = false;
      std::mt19937 same_seeds(io.seed);  // the random seeds SolveIkFromSeeds draws, in its order
      for (int a = 0; a <= io.random_seeds && !ok; ++a) {
        KDL::JntArray seed_q(7);
        KDL::JntArray out(7);
        for (int k = 0; k < 7; ++k)
          seed_q(k) = a == 0 ? pick.q_over[k]
                             : robot.lower()[k] + (robot.upper()[k] - robot.lower()[k]) *
                                                      (double(same_seeds()) / double(same_seeds.max()));
        if (kdl.CartToJnt(seed_q, ToKdl(X_BPre), out) >= 0) {
          grasping::JointVector q(7);
          for (int k = 0; k < 7; ++k) q[k] = out(k);
          ok = robot.WithinLimits(q);
        }
      }
      ik_kdl.ms.push_back(Ms(t0));
      ++ik_kdl.total;
      ik_kdl.solved += ok;
    }
  }
  progress.Clear();
  std::printf(
      "grasp_bench: %d mixed piles (seeds %llu-%llu, 5-10 objects), shipped arm and world; %d picked, %d without a "
      "pick\n\n",
      scenes, (unsigned long long)first_seed, (unsigned long long)(first_seed + scenes - 1), picked, no_pick);
  std::printf("| measure | n | solved | median | p95 | p99 |\n|---|---|---|---|---|---|\n");
  for (const Row* r :
       {&selection, &selection_baseline, &selection_columns, &planning, &planning_before, &planning_fixed, &pick_total, &lbkpiece,
        &lbkpiece_default, &rrt, &ik_ours, &ik_kdl})
    if (r->total > 0) Print(*r);
  std::printf(
      "\nsolved: selection = the pick found a plan; planners = within 2 s (range 0.3 rad for both, straight-move\n"
      "shortcut off, 3 queries per pick: start-over box, over box-pre-grasp, start-pre-grasp); IK = converged\n"
      "within the joint limits, from the over-box configuration and then the same 12 random seeds.\n");
  if (!motion_before.empty()) {
    auto column = [](const std::vector<Motion>& v, double Motion::*field) {
      std::vector<double> out;
      for (const Motion& m : v) out.push_back(m.*field);
      return out;
    };
    std::printf("\nMotion of the %zu picks planned both ways (%d with the same waypoints), s:\n\n",
                motion_now.size(), same_paths);
    std::printf("| part | previous: median | p95 | time-optimal: median | p95 | ratio of medians |\n|---|---|---|---|---|---|\n");
    for (const auto& [name, field] : std::vector<std::pair<const char*, double Motion::*>>{
             {"whole pick (reach + approach + lift + retreat)", &Motion::total_s},
             {"reach (over the box, to the pre-grasp)", &Motion::reach_s},
             {"approach", &Motion::approach_s},
             {"lift", &Motion::lift_s},
             {"retreat (carry and down)", &Motion::retreat_s}}) {
      const std::vector<double> b = column(motion_before, field), n = column(motion_now, field);
      std::printf("| %s | %.2f | %.2f | %.2f | %.2f | %.2f |\n", name, Quantile(b, 0.5), Quantile(b, 0.95),
                  Quantile(n, 0.5), Quantile(n, 0.95), Quantile(n, 0.5) / std::max(Quantile(b, 0.5), 1e-9));
    }
    int blended = 0, reduced = 0, stopping = 0, straight = 0;
    for (const Motion& m : motion_now)
      blended += m.blended, reduced += m.reduced, stopping += m.stopping, straight += m.straight;
    const std::vector<double> v = column(motion_now, &Motion::velocity_share),
                              a = column(motion_now, &Motion::acceleration_share),
                              off = column(motion_now, &Motion::approach_off_line);
    std::printf(
        "\nTime-optimal segments: %d single straight moves, %d blended at the full deviation, %d with smaller "
        "blends, %d stopping at every waypoint.\nLargest share of a joint's limit over all samples: velocity %.4f, acceleration %.4f.\n"
        "The TCP's largest distance from the approach's straight line: median %.2f mm, max %.2f mm.\n",
        straight, blended, reduced, stopping, *std::max_element(v.begin(), v.end()), *std::max_element(a.begin(), a.end()),
        1000 * Quantile(off, 0.5), 1000 * *std::max_element(off.begin(), off.end()));
  }
  return 0;
}
