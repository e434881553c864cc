#include "graspdb/grasping/reach_planning.h"

#include <pthread.h>

#include <cmath>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "graspdb/schema/enum_names.h"

namespace graspdb::grasping {

namespace ob = ompl::base;
namespace og = ompl::geometric;

bool TimingOptions::IsValid(std::string* error) const {
  if (!(max_deviation >= 0 && max_deviation < 1) || !(line_max_deviation >= 0 && line_max_deviation < 1) ||
      !(sample_period >= 1e-3 && sample_period <= 0.1) ||
      !(holding_acceleration_share > 0 && holding_acceleration_share <= 1) ||
      !(check_sagitta >= 1e-6 && check_sagitta <= 0.01))
    return *error =
               "timing options need deviations in [0, 1) rad, sample_period in [0.001, 0.1] s, "
               "holding_acceleration_share in (0, 1] and check_sagitta in [1e-6, 0.01] rad",
           false;
  return trajectory.IsValid(error);
}

bool PlanningOptions::IsValid(std::string* error) const {
  if (!(segment_time_limit > 0 && segment_time_limit <= 600) || max_iterations < 1 || !(max_link_step > 1e-4) ||
      !(projection_cell > 1e-3) || !(range >= 0) || !(line_step > 1e-4) || !(max_joint_jump > 0)) {
    *error = "planning options need segment_time_limit in (0, 600] s, max_iterations >= 1 and positive steps";
    return false;
  }
  return timing.IsValid(error);
}

namespace {

// The quintic between samples a and b (h apart) that matches both's
// position, velocity and acceleration, at u = (t - t_a) / h.
JointVector Quintic(const JointSamples& s, size_t a, double u, double h) {
  const size_t b = a + 1;
  const double u2 = u * u, u3 = u2 * u, u4 = u3 * u, u5 = u4 * u;
  const double h0 = 1 - 10 * u3 + 15 * u4 - 6 * u5, h5 = 1 - h0;
  const double h1 = u - 6 * u3 + 8 * u4 - 3 * u5, h4 = -4 * u3 + 7 * u4 - 3 * u5;
  const double h2 = 0.5 * (u2 - 3 * u3 + 3 * u4 - u5), h3 = 0.5 * (u3 - 2 * u4 + u5);
  return h0 * s.q[a] + h1 * h * s.qd[a] + h2 * h * h * s.qdd[a] + h3 * h * h * s.qdd[b] + h4 * h * s.qd[b] +
         h5 * s.q[b];
}

// The previous timing (before issue 16): rest to rest between waypoints,
// each step as long as its slowest joint's trapezoid.
void StopAtEveryWaypointTrapezoids(const RobotModel& robot, TimedPath* path) {
  path->times.assign(path->joints.size(), 0.0);
  path->samples = {};
  path->max_deviation = 0;
  for (size_t i = 1; i < path->joints.size(); ++i) {
    double slowest = 0.0;
    for (int k = 0; k < robot.dof(); ++k) {
      const double d = std::abs(path->joints[i][k] - path->joints[i - 1][k]);
      const double v = robot.max_velocity()[k], a = robot.max_acceleration()[k];
      slowest = std::max(slowest, d >= v * v / a ? d / v + v / a : 2.0 * std::sqrt(d / a));
    }
    path->times[i] = path->times[i - 1] + slowest;
  }
}

// Appends the trajectory's samples, shifted by `offset` s: every `period`
// and at its end (the first skipped when `skip_first`, a repeat of the last
// one already there).
void AppendSamples(const TimeOptimalTrajectory& trajectory, double period, double offset, bool skip_first,
                   JointSamples* out) {
  const double duration = trajectory.duration();
  auto add = [&](double t) {
    out->t.push_back(offset + t);
    out->q.push_back(trajectory.Position(t));
    out->qd.push_back(trajectory.Velocity(t));
    out->qdd.push_back(trajectory.Acceleration(t));
  };
  const long n = long(std::floor(duration / period - 1e-9));
  for (long k = skip_first ? 1 : 0; k <= n; ++k) add(double(k) * period);
  if (duration > 0 || out->t.empty()) add(duration);
}

// Whether `path_free` accepts the path the motion follows: where its blends
// leave the polyline (each blend from where it leaves its line to where it
// rejoins the next), or all of it (`whole_path`, for a polyline nobody
// checked). The polylines are the path's own, not the motion's samples: a
// slow motion has many samples per link step, and checking the lines
// between them was most of a pick's planning time.
bool MotionPathFree(const TimeOptimalTrajectory& motion, double max_sagitta, bool whole_path,
                    const PathCheck& path_free) {
  for (const std::vector<JointVector>& line : motion.PathPolylines(max_sagitta, whole_path))
    if (!path_free(line)) return false;
  return true;
}

// Rest to rest along each straight step: on the polyline a planner checked.
bool StopAtEveryWaypoint(const RobotModel& robot, const TimingOptions& options, TimedPath* path) {
  TrajectoryOptions line = options.trajectory;
  line.max_deviation = 0;
  JointSamples samples;
  std::vector<double> times{0.0};
  for (size_t i = 1; i < path->joints.size(); ++i) {
    const TimeOptimalTrajectory step = TimeOptimalTrajectory::Compute(
        {path->joints[i - 1], path->joints[i]}, robot.max_velocity(), robot.max_acceleration(), line);
    if (!step) return false;
    AppendSamples(step, options.sample_period, times.back(), i > 1, &samples);
    times.push_back(times.back() + step.duration());
  }
  if (path->joints.size() == 1) samples = {{0.0}, {path->joints[0]}, {JointVector::Zero(robot.dof())}, {JointVector::Zero(robot.dof())}};
  path->times = std::move(times);
  path->samples = std::move(samples);
  path->max_deviation = 0;
  return true;
}

}  // namespace

JointVector JointsAt(const TimedPath& path, double t) {
  const JointSamples& s = path.samples;
  if (!s.empty()) {
    if (t <= s.t.front()) return s.q.front();
    if (t >= s.t.back()) return s.q.back();
    const size_t b = size_t(std::upper_bound(s.t.begin(), s.t.end(), t) - s.t.begin());
    const double h = s.t[b] - s.t[b - 1];
    return h > 0 ? Quintic(s, b - 1, (t - s.t[b - 1]) / h, h) : s.q[b];
  }
  if (t <= 0) return path.joints.front();
  if (t >= path.duration()) return path.joints.back();
  const size_t k = size_t(std::upper_bound(path.times.begin(), path.times.end(), t) - path.times.begin());
  const double span = path.times[k] - path.times[k - 1];
  const double a = span > 0 ? (t - path.times[k - 1]) / span : 1.0;
  return path.joints[k - 1] + a * (path.joints[k] - path.joints[k - 1]);
}

JointVector JointsAt(const std::vector<TimedPath>& segments, double t) {
  const TimedPath* current = &segments.front();
  for (const TimedPath& s : segments)
    if (s.start <= t) current = &s;
  return JointsAt(*current, t - current->start);
}

bool TimeParameterize(const RobotModel& robot, TimedPath* path, const TimingOptions& options, double max_deviation,
                      const PathCheck& path_free, PolylineCheck polyline) {
  bool polyline_free = polyline == PolylineCheck::kDone;
  // The polyline itself, checked once, and only when needed.
  const auto polyline_checked = [&] {
    if (!polyline_free) polyline_free = path_free && path_free(path->joints);
    return polyline_free;
  };
  if (!options.time_optimal || path->joints.empty()) {
    if (!polyline_checked()) return false;
    return StopAtEveryWaypointTrapezoids(robot, path), true;
  }
  if (path_free && max_deviation > 0 && path->joints.size() > 2) {
    // Smaller blends where the blended path collides; slower where the
    // integration's own check refuses the motion (on a straight line's many
    // small blends at the velocity limit, its steps overshoot the
    // acceleration limits by up to 30 %).
    constexpr std::pair<double, double> kTries[] = {{1.0, 1.0}, {0.25, 1.0}, {0.0625, 1.0}, {1.0, 0.8}, {1.0, 0.6}};
    for (const auto& [deviation_share, speed_share] : kTries) {
      TrajectoryOptions blended = options.trajectory;
      blended.max_deviation = deviation_share * max_deviation;
      blended.velocity_share *= speed_share;
      const TimeOptimalTrajectory motion = TimeOptimalTrajectory::Compute(path->joints, robot.max_velocity(),
                                                                          robot.max_acceleration(), blended);
      if (!motion) continue;
      if (!MotionPathFree(motion, options.check_sagitta, !polyline_free, path_free)) {
        // Refused: is the polyline itself free? If not, the path fails, as
        // a line whose polyline collided always did (a smaller blend might
        // cut around the collision, but would not be the line asked for).
        if (!polyline_checked()) return false;
        continue;
      }
      path->times = motion.waypoint_times();
      path->samples = {};
      AppendSamples(motion, options.sample_period, 0.0, false, &path->samples);
      path->max_deviation = blended.max_deviation;
      return true;
    }
  }
  if (!polyline_checked()) return false;
  if (!StopAtEveryWaypoint(robot, options, path)) StopAtEveryWaypointTrapezoids(robot, path);
  return true;
}

void StretchTime(double factor, TimedPath* path) {
  for (double& t : path->times) t *= factor;
  for (double& t : path->samples.t) t *= factor;
  for (JointVector& v : path->samples.qd) v /= factor;
  for (JointVector& a : path->samples.qdd) a /= factor * factor;
}

TimedPath Reversed(const TimedPath& path, double start) {
  TimedPath back;
  back.segment = path.segment;
  back.start = start;
  back.max_deviation = path.max_deviation;
  const double end = path.duration();
  for (size_t i = path.joints.size(); i-- > 0;) {
    back.joints.push_back(path.joints[i]);
    back.times.push_back(end - path.times[i]);
  }
  const JointSamples& s = path.samples;
  const double samples_end = s.empty() ? 0.0 : s.t.back();
  for (size_t i = s.t.size(); i-- > 0;) {
    back.samples.t.push_back(samples_end - s.t[i]);
    back.samples.q.push_back(s.q[i]);
    back.samples.qd.push_back(-s.qd[i]);
    back.samples.qdd.push_back(s.qdd[i]);
  }
  return back;
}

SegmentFailureModel::SegmentFailureModel() {
  // Priors from what fails most in a pile: the straight grasp line runs
  // between neighbours, the pre-grasp sits over the pile, the transfer over
  // the box is almost always free.
  counts_[Segment::kApproach].prior = 0.30;
  counts_[Segment::kToPregrasp].prior = 0.20;
  counts_[Segment::kOverBox].prior = 0.05;
}

double SegmentFailureModel::Probability(Segment segment) const {
  const auto it = counts_.find(segment);
  const Counts c = it == counts_.end() ? Counts() : it->second;
  return (c.failures + c.prior * c.weight) / (c.trials + c.weight);
}

void SegmentFailureModel::Record(Segment segment, bool failed) {
  Counts& c = counts_[segment];
  ++c.trials;
  if (failed) ++c.failures;
}

std::vector<Segment> SegmentFailureModel::Order(std::vector<Segment> segments) const {
  std::stable_sort(segments.begin(), segments.end(),
                   [&](Segment a, Segment b) { return Probability(a) > Probability(b); });
  return segments;
}

namespace {

JointVector FromState(const ob::State* s, int dof) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  return Eigen::Map<const JointVector>(v->values, dof);
}

// Seeded OMPL objects. OMPL seeds every generator it creates from one
// process-wide stream (ompl::RNG::setSeed takes effect once per process), so
// a plan would depend on what was planned before it in the process and, with
// several threads, on their interleaving. Every generator a plan draws from
// is given its own seed from the request instead (PlanningOptions::seed).

// 64-bit mixing (SplitMix64's finaliser): neighbouring inputs give unrelated seeds.
uint32_t MixSeed(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  x ^= x >> 31;
  return uint32_t(x) | 1u;  // never 0
}

class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, uint32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

class SeededRrtConnect : public og::RRTConnect {
 public:
  SeededRrtConnect(const ob::SpaceInformationPtr& si, uint32_t seed) : og::RRTConnect(si) { rng_.setLocalSeed(seed); }
};

class SeededLbkpiece : public og::LBKPIECE1 {
 public:
  SeededLbkpiece(const ob::SpaceInformationPtr& si, uint32_t seed);
  // The type of Discretization's private generator, for the accessor below.
  using TreeRng = ompl::RNG og::Discretization<Motion>::*;
  struct TreeRngTag {
    using type = TreeRng;
    friend TreeRng MemberOf(TreeRngTag);
  };
};

// OMPL 1.5's Discretization (LBKPIECE1's two trees) keeps its generator
// private, with no setter. An explicit template instantiation may name a
// private member ([temp.spec.general]/6), which is the one standard way to
// reach it without patching OMPL.
template <typename Tag, typename Tag::type Member>
struct MemberAccess {
  friend typename Tag::type MemberOf(Tag) { return Member; }
};
template struct MemberAccess<SeededLbkpiece::TreeRngTag, &og::Discretization<og::LBKPIECE1::Motion>::rng_>;

SeededLbkpiece::SeededLbkpiece(const ob::SpaceInformationPtr& si, uint32_t seed) : og::LBKPIECE1(si) {
  const TreeRng tree_rng = MemberOf(TreeRngTag{});
  rng_.setLocalSeed(seed);
  (dStart_.*tree_rng).setLocalSeed(MixSeed(uint64_t(seed) * 3 + 1));
  (dGoal_.*tree_rng).setLocalSeed(MixSeed(uint64_t(seed) * 3 + 2));
}

class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, uint32_t seed) : og::PathSimplifier(si) {
    rng_.setLocalSeed(seed);
  }
};

// The wrist centre's position: a projection that spreads the arm's reachable
// configurations over a 3-D grid of cells (OMPL's default projection for a
// 7-D real vector space keeps only two joint angles, ompl issue 247).
class WristProjection : public ob::ProjectionEvaluator {
 public:
  WristProjection(const ob::StateSpacePtr& space, const RobotModel* robot, double cell)
      : ob::ProjectionEvaluator(space), robot_(robot), cell_(cell) {}
  unsigned int getDimension() const override { return 3; }
  void defaultCellSizes() override { cellSizes_.assign(3, cell_); }
  void project(const ob::State* state, Eigen::Ref<Eigen::VectorXd> projection) const override {
    robot_->JointFrames(FromState(state, robot_->dof()), &frames_);
    projection = frames_[std::max(0, robot_->dof() - 2)].translation();
  }

 private:
  const RobotModel* robot_;
  double cell_;
  mutable std::vector<Eigen::Isometry3d> frames_;
};

// The first of the dense steps from a to b (DESIGN.md §4: bounding the
// displacement of every link point, not joint steps) that collides, in
// 1..steps, or 0 when the motion is free; a itself is not tested.
int FirstCollidingStep(const CollisionWorld& world, const JointVector& a, const JointVector& b, double max_step,
                       bool allow_gripper_target, int* steps) {
  *steps = world.robot().DenseSteps(a, b, max_step);
  for (int i = 1; i <= *steps; ++i)
    if (world.RobotCollides(a + (double(i) / *steps) * (b - a), allow_gripper_target)) return i;
  return 0;
}

// What the first colliding configuration of `joints` meets, found as
// PathValid finds it (FirstCollidingStep): " (link_6 meets solid 2)".
std::string DescribeFirstContact(const CollisionWorld& world, const std::vector<JointVector>& joints, double max_step) {
  static const char* kWhat[] = {"the height map", "solid", "the target", "body", "neighbour"};
  std::optional<JointVector> hit;
  if (!joints.empty() && world.RobotCollides(joints[0], true)) hit = joints[0];
  for (size_t i = 1; i < joints.size() && !hit; ++i) {
    int steps = 0;
    if (const int k = FirstCollidingStep(world, joints[i - 1], joints[i], max_step, true, &steps); k > 0)
      hit = joints[i - 1] + (double(k) / steps) * (joints[i] - joints[i - 1]);
  }
  if (!hit) return "";
  const std::vector<Contact> contacts = world.RobotContacts(*hit, true);
  if (contacts.empty()) return "";
  const Contact& c = contacts.front();
  std::string what = kWhat[int(c.obstacle)];
  if (c.obstacle == Contact::Obstacle::kSolid || c.obstacle == Contact::Obstacle::kNeighbour)
    what += " " + std::to_string(c.index);
  if (c.obstacle == Contact::Obstacle::kSelf) what = world.robot().bodies()[size_t(c.index)].name;
  return " (" + world.robot().bodies()[size_t(c.body)].name + " meets " + what + ")";
}

// A segment being planned, timed from its construction: Finish fills the
// outcome's status, message and time, and a successful path gets its times.
class SegmentInProgress {
 public:
  // The blended motion is checked like the path (`allow_gripper_target`).
  SegmentInProgress(Segment segment, const ReachPlanner& planner, const RobotModel& robot,
                    const TimingOptions& timing, double max_deviation, bool allow_gripper_target)
      : planner_(planner),
        robot_(robot),
        timing_(timing),
        max_deviation_(max_deviation),
        allow_gripper_target_(allow_gripper_target),
        start_(std::chrono::steady_clock::now()) {
    out_.path.segment = segment;
  }
  std::vector<JointVector>& joints() { return out_.path.joints; }
  // With PolylineCheck::kLeftToTiming, an ok path whose polyline collides
  // finishes kInCollision with `collision_message`.
  SegmentOutcome Finish(SegmentStatus status, std::string message = "",
                        PolylineCheck polyline = PolylineCheck::kDone, const std::string& collision_message = "") {
    out_.status = status;
    out_.message = std::move(message);
    if (status == SegmentStatus::kOk &&
        !TimeParameterize(robot_, &out_.path, timing_, max_deviation_,
                          [this](const std::vector<JointVector>& q) { return planner_.PathValid(q, allow_gripper_target_); },
                          polyline)) {
      out_.status = SegmentStatus::kInCollision;
      out_.message =
          collision_message + DescribeFirstContact(planner_.world(), out_.path.joints, planner_.options().max_link_step);
    }
    // The check of the blended motion counts as planning time.
    out_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    return std::move(out_);
  }

 private:
  const ReachPlanner& planner_;
  const RobotModel& robot_;
  const TimingOptions& timing_;
  const double max_deviation_;
  const bool allow_gripper_target_;
  std::chrono::steady_clock::time_point start_;
  SegmentOutcome out_;
};

// Past `*deadline` every motion is invalid without a check: the planner and
// the path simplifier (whose shortcut and vertex-reduction passes have no
// termination condition in OMPL 1.5, and took 115 ms on a long carry) then
// finish at once, keeping only motions checked before it.
class DenseMotionValidator : public ob::MotionValidator {
 public:
  DenseMotionValidator(const ob::SpaceInformationPtr& si, const CollisionWorld* world, double max_step,
                       const std::chrono::steady_clock::time_point* deadline)
      : ob::MotionValidator(si), world_(world), max_step_(max_step), deadline_(deadline) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    std::pair<ob::State*, double> unused{nullptr, 0.0};
    return checkMotion(s1, s2, unused);
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    if (std::chrono::steady_clock::now() > *deadline_) {
      if (last_valid.first) si_->copyState(last_valid.first, s1);
      last_valid.second = 0.0;
      ++invalid_;
      return false;
    }
    const int dof = world_->robot().dof();
    const JointVector a = FromState(s1, dof), b = FromState(s2, dof);
    int n = 0;
    const int hit = FirstCollidingStep(*world_, a, b, max_step_, false, &n);
    if (hit > 0) {
      const double valid_t = double(hit - 1) / n;
      if (last_valid.first) si_->getStateSpace()->interpolate(s1, s2, valid_t, last_valid.first);
      last_valid.second = valid_t;
      ++invalid_;
      return false;
    }
    ++valid_;
    return true;
  }

 private:
  const CollisionWorld* world_;
  double max_step_;
  const std::chrono::steady_clock::time_point* deadline_;
};

// Runs `f` on a thread with a 512 MiB stack (only touched pages cost
// memory). OMPL 1.5's LBKPIECE1 removes invalid subtrees recursively, one
// stack frame per motion, and overflows an 8 MiB stack on long searches.
void RunOnLargeStack(const std::function<void()>& f) {
  struct Call {
    const std::function<void()>* f;
    std::exception_ptr error;
  } call{&f, nullptr};
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setstacksize(&attr, size_t(512) << 20);
  pthread_t thread;
  auto run = [](void* arg) -> void* {
    Call* c = static_cast<Call*>(arg);
    try {
      (*c->f)();
    } catch (...) {
      c->error = std::current_exception();  // rethrown on the caller's thread
    }
    return nullptr;
  };
  const bool started = pthread_create(&thread, &attr, run, &call) == 0;
  pthread_attr_destroy(&attr);
  if (!started) {
    f();  // no thread to be had: run here, on the caller's stack
    return;
  }
  pthread_join(thread, nullptr);
  if (call.error) std::rethrow_exception(call.error);
}

}  // namespace

struct ReachPlanner::Ompl {
  std::shared_ptr<ob::RealVectorStateSpace> space;
  // The seed of the samplers the space allocates next (set per segment).
  uint32_t sampler_seed = 1;
  // The deadline of the segment being planned (DenseMotionValidator).
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  // Given to the planner itself: the space's default projection is replaced
  // by OMPL's random linear one whenever the space is set up.
  ob::ProjectionEvaluatorPtr projection;
  ob::SpaceInformationPtr si;
};

ReachPlanner::ReachPlanner(const CollisionWorld* world, const PlanningOptions& options)
    : world_(world), options_(options), ompl_(std::make_unique<Ompl>()) {
  static std::once_flag quiet;
  // OMPL prints every planner's start and end at INFO; graspdb reports its own outcome.
  std::call_once(quiet, [] { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); });
  const RobotModel& robot = world->robot();
  ompl_->space = std::make_shared<ob::RealVectorStateSpace>(robot.dof());
  ob::RealVectorBounds bounds(robot.dof());
  for (int k = 0; k < robot.dof(); ++k) bounds.setLow(k, robot.lower()[k]), bounds.setHigh(k, robot.upper()[k]);
  ompl_->space->setBounds(bounds);
  Ompl* ompl = ompl_.get();
  ompl_->space->setStateSamplerAllocator(
      [ompl](const ob::StateSpace* space) { return std::make_shared<SeededSampler>(space, ompl->sampler_seed); });
  ompl_->projection = std::make_shared<WristProjection>(ompl_->space, &robot, options.projection_cell);
  ompl_->si = std::make_shared<ob::SpaceInformation>(ompl_->space);
  ompl_->si->setStateValidityChecker(
      [world](const ob::State* s) { return !world->RobotCollides(FromState(s, world->robot().dof()), false); });
  ompl_->si->setMotionValidator(
      std::make_shared<DenseMotionValidator>(ompl_->si, world, options.max_link_step, &ompl_->deadline));
  ompl_->si->setup();
}

ReachPlanner::~ReachPlanner() = default;

long ReachPlanner::states_checked() const { return world_->counters().robot_checks; }

bool ReachPlanner::PathValid(const std::vector<JointVector>& joints, bool allow_gripper_target) const {
  if (joints.empty()) return true;
  if (world_->RobotCollides(joints[0], allow_gripper_target)) return false;
  int steps = 0;
  for (size_t i = 1; i < joints.size(); ++i)
    if (FirstCollidingStep(*world_, joints[i - 1], joints[i], options_.max_link_step, allow_gripper_target, &steps) > 0)
      return false;
  return true;
}

SegmentOutcome ReachPlanner::PlanJoint(Segment segment, const JointVector& q_from, const JointVector& q_to,
                                       std::chrono::steady_clock::time_point deadline) {
  const auto start = std::chrono::steady_clock::now();
  const RobotModel& robot = world_->robot();
  SegmentInProgress out(segment, *this, robot, options_.timing, options_.timing.max_deviation, false);
  if (world_->RobotCollides(q_from, false))
    return out.Finish(SegmentStatus::kStartInCollision, "the segment's start is in collision");
  if (world_->RobotCollides(q_to, false))
    return out.Finish(SegmentStatus::kGoalInCollision, "the segment's goal is in collision");
  // The straight joint-space move first: a planner would only add detours.
  if (options_.straight_first && PathValid({q_from, q_to}, false)) {
    out.joints() = {q_from, q_to};
    return out.Finish(SegmentStatus::kOk);
  }
  ob::ScopedState<ob::RealVectorStateSpace> from(ompl_->space), to(ompl_->space);
  for (int k = 0; k < robot.dof(); ++k) from[k] = q_from[k], to[k] = q_to[k];
  auto pdef = std::make_shared<ob::ProblemDefinition>(ompl_->si);
  pdef->setStartAndGoalStates(from, to);
  // This segment's generators: from the request's seed, the segment and
  // how many segments this planner has planned before it.
  const uint64_t segment_seed = (uint64_t(options_.seed) << 32) ^ (uint64_t(segment) << 24) ^ uint64_t(joint_plans_++);
  ompl_->sampler_seed = MixSeed(segment_seed * 4 + 0);
  ompl_->deadline = deadline;
  ob::PlannerPtr planner;
  if (options_.planner == PlannerKind::kLbkpiece) {
    auto lbkpiece = std::make_shared<SeededLbkpiece>(ompl_->si, MixSeed(segment_seed * 4 + 1));
    if (options_.wrist_projection) lbkpiece->setProjectionEvaluator(ompl_->projection);
    if (options_.range > 0) lbkpiece->setRange(options_.range);
    planner = lbkpiece;
  } else {
    auto rrt = std::make_shared<SeededRrtConnect>(ompl_->si, MixSeed(segment_seed * 4 + 1));
    if (options_.range > 0) rrt->setRange(options_.range);
    planner = rrt;
  }
  planner->setProblemDefinition(pdef);
  planner->setup();
  const double seconds =
      std::min(options_.segment_time_limit, std::max(0.0, std::chrono::duration<double>(deadline - start).count()));
  ob::IterationTerminationCondition iterations(options_.max_iterations);
  ob::PlannerStatus status;
  RunOnLargeStack([&] {
    status =
        planner->solve(ob::plannerOrTerminationCondition(ob::timedPlannerTerminationCondition(seconds), iterations));
  });
  if (status != ob::PlannerStatus::EXACT_SOLUTION)
    return out.Finish(SegmentStatus::kNoPath, std::string(PlannerKindToString(options_.planner)) + " found no path (" +
                                                  status.asString() + ")");
  og::PathGeometric path = *pdef->getSolutionPath()->as<og::PathGeometric>();
  if (options_.simplify) {
    SeededSimplifier simplifier(ompl_->si, MixSeed(segment_seed * 4 + 2));
    simplifier.reduceVertices(path);
    simplifier.shortcutPath(path);
    simplifier.reduceVertices(path);
  }
  for (std::size_t i = 0; i < path.getStateCount(); ++i)
    out.joints().push_back(FromState(path.getState(i), robot.dof()));
  out.joints().front() = q_from;
  out.joints().back() = q_to;
  return out.Finish(SegmentStatus::kOk);
}

SegmentOutcome ReachPlanner::PlanLine(Segment segment, const JointVector& q_from, const Eigen::Isometry3d& X_BG_to,
                                      const IkOptions& ik) {
  const RobotModel& robot = world_->robot();
  SegmentInProgress out(segment, *this, robot, options_.timing, options_.timing.line_max_deviation, true);
  const Eigen::Isometry3d X_BG_from = robot.TcpPose(q_from);
  const Eigen::Quaterniond r0(X_BG_from.linear()), r1(X_BG_to.linear());
  const double angle = r0.angularDistance(r1);
  // A rotation moves points 10 cm from the TCP by angle * 0.1 m.
  const double length = (X_BG_to.translation() - X_BG_from.translation()).norm() + 0.1 * angle;
  const int n = std::max(1, int(std::ceil(length / options_.line_step)));
  out.joints().push_back(q_from);
  JointVector q = q_from;
  for (int i = 1; i <= n; ++i) {
    const double t = double(i) / n;
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = r0.slerp(t, r1).toRotationMatrix();
    X.translation() = (1 - t) * X_BG_from.translation() + t * X_BG_to.translation();
    const IkResult r = SolveIk(robot, X, q, ik);
    if (!r || !robot.WithinLimits(r.q))
      return out.Finish(SegmentStatus::kOutOfReach, "the straight line leaves the arm's reach");
    if ((r.q - q).cwiseAbs().maxCoeff() > options_.max_joint_jump)
      return out.Finish(SegmentStatus::kJointJump, "the straight line needs a joint jump");
    q = r.q;
    out.joints().push_back(q);
  }
  // Checked where the motion goes: the blended line, or the polyline where
  // the blends are refused (one check, not the polyline and then its blends).
  return out.Finish(SegmentStatus::kOk, "", PolylineCheck::kLeftToTiming, "the straight line is in collision");
}

}  // namespace graspdb::grasping
