// Kunz & Stilman's time-optimal path following (trajectory.h): the blended
// path, its limit curves in the phase plane, the switching points, and the
// forward and backward integration between them. Section numbers are the
// paper's (RSS 2012).
#include "graspdb/grasping/trajectory.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace graspdb::grasping {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = 1e-6;           // path positions closer than this are the same
constexpr double kSearchStep = 1e-3;    // along s, when searching velocity switching points
constexpr long kMaxIntegrationSteps = 20000000;
// Joint vectors with their storage inline: the integration evaluates the
// path's tangent and curvature tens of thousands of times per segment, and
// a heap allocation each time was most of its cost.
constexpr int kMaxJoints = 16;
using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxJoints, 1>;

// One piece of the path (§III): a straight line, or a circular blend in the
// plane of its corner's two lines.
struct Piece {
  double start = 0, length = 0;  // s along the whole path
  bool circular = false;
  Vec from, to;          // a line's ends
  Vec centre, x, y;      // a blend: centre + r (x cos(s/r) + y sin(s/r))
  double radius = 0;

  Vec Config(double s) const {
    if (!circular) return from + (s / length) * (to - from);
    const double a = s / radius;
    return centre + radius * (x * std::cos(a) + y * std::sin(a));
  }
  Vec Tangent(double s) const {
    if (!circular) return (to - from) / length;
    const double a = s / radius;
    return -x * std::sin(a) + y * std::cos(a);
  }
  Vec Curvature(double s) const {
    if (!circular) return Vec::Zero(from.size());
    const double a = s / radius;
    return -(x * std::cos(a) + y * std::sin(a)) / radius;
  }
  // Where one joint's tangent component crosses zero inside a blend: the
  // velocity limit curve has a kink there (§VI-B).
  std::vector<double> SwitchingPoints() const {
    std::vector<double> points;
    if (!circular) return points;
    for (int i = 0; i < x.size(); ++i) {
      double angle = std::atan2(y[i], x[i]);
      if (angle < 0) angle += M_PI;
      if (angle * radius < length) points.push_back(angle * radius);
    }
    std::sort(points.begin(), points.end());
    return points;
  }
};

Piece Line(const Vec& from, const Vec& to) {
  Piece p;
  p.from = from;
  p.to = to;
  p.length = (to - from).norm();
  return p;
}

// The blend of the corner at `corner` between the lines from `in` and to
// `out` (§III-B), at most `deviation` from the corner; false where the lines
// go on straight (no blend needed) or turn back on themselves (none possible).
bool Blend(const Vec& in, const Vec& corner, const Vec& out, double deviation, Piece* blend,
           bool* straight) {
  *straight = false;
  const Vec d_in = corner - in, d_out = out - corner;
  const Vec u_in = d_in.normalized(), u_out = d_out.normalized();
  const double angle = std::acos(std::clamp(u_in.dot(u_out), -1.0, 1.0));
  if (angle < 1e-9) return *straight = true, false;
  if (angle > M_PI - 1e-6 || deviation <= 0) return false;
  double distance = std::min(d_in.norm(), d_out.norm());
  distance = std::min(distance, deviation * std::sin(0.5 * angle) / (1.0 - std::cos(0.5 * angle)));
  const double radius = distance / std::tan(0.5 * angle);
  if (!(radius > 1e-9)) return false;
  blend->circular = true;
  blend->radius = radius;
  blend->length = angle * radius;
  blend->centre = corner + (u_out - u_in).normalized() * (radius / std::cos(0.5 * angle));
  blend->x = (corner - distance * u_in - blend->centre).normalized();
  blend->y = u_in;
  return true;
}

// The blended path through the waypoints, its switching points (s, and
// whether the curvature jumps there) and the s of each waypoint.
class Path {
 public:
  // False if a corner can be neither blended nor passed straight.
  bool Build(const std::vector<JointVector>& waypoints, double deviation) {
    const size_t n = waypoints.size();
    waypoint_s_.assign(n, 0.0);
    // Skip repeated waypoints: they give no direction.
    std::vector<size_t> kept{0};
    for (size_t i = 1; i < n; ++i)
      if ((waypoints[i] - waypoints[kept.back()]).norm() > 1e-9) kept.push_back(i);
    std::vector<double> kept_s(kept.size(), 0.0);
    Vec start = waypoints[0];
    for (size_t k = 1; k + 1 < kept.size(); ++k) {
      const Vec& prev = waypoints[kept[k - 1]];
      const Vec& corner = waypoints[kept[k]];
      const Vec& next = waypoints[kept[k + 1]];
      Piece blend;
      bool straight = false;
      // Each blend uses at most half of its two lines, so blends never overlap.
      if (Blend(0.5 * (prev + corner), corner, 0.5 * (corner + next), deviation, &blend, &straight)) {
        Add(Line(start, blend.Config(0)));
        kept_s[k] = length_ + 0.5 * blend.length;
        start = blend.Config(blend.length);
        Add(blend);
      } else if (straight) {
        Add(Line(start, corner));
        kept_s[k] = length_;
        start = corner;
      } else {
        return false;
      }
    }
    if (kept.size() > 1) Add(Line(start, waypoints[kept.back()]));
    kept_s.back() = length_;
    // A skipped repeat sits where the waypoint before it does.
    for (size_t k = 0, i = 0; i < n; ++i) {
      while (k + 1 < kept.size() && kept[k + 1] <= i) ++k;
      waypoint_s_[i] = kept_s[k];
    }
    if (!switching_.empty()) switching_.pop_back();  // the path's end is no switching point
    return true;
  }

  double length() const { return length_; }
  const std::vector<double>& waypoint_s() const { return waypoint_s_; }
  // Points along the blends (each from where it leaves its line to where it
  // rejoins the next) or along the whole path, as polylines whose chords
  // stay within `max_sagitta` of the arcs they cut.
  std::vector<std::vector<JointVector>> Polylines(double max_sagitta, bool whole_path) const {
    std::vector<std::vector<JointVector>> out;
    if (whole_path) out.emplace_back();
    for (const Piece& p : pieces_) {
      if (!p.circular && !whole_path) continue;
      std::vector<JointVector>& line = whole_path ? out.back() : out.emplace_back();
      int n = 1;
      if (p.circular) {
        // A chord of angle a departs from its arc by r (1 - cos(a / 2)).
        const double angle = max_sagitta < p.radius ? 2 * std::acos(1 - max_sagitta / p.radius) : M_PI;
        n = std::max(1, int(std::ceil(p.length / (angle * p.radius))));
      }
      for (int i = line.empty() ? 0 : 1; i <= n; ++i) line.push_back(p.Config(p.length * i / n));
    }
    return out;
  }
  const std::vector<std::pair<double, bool>>& switching_points() const { return switching_; }
  int dof() const { return dof_; }

  Vec Config(double s) const {
    const Piece& p = At(&s);
    return p.Config(s);
  }
  Vec Tangent(double s) const {
    const Piece& p = At(&s);
    return p.Tangent(s);
  }
  Vec Curvature(double s) const {
    const Piece& p = At(&s);
    return p.Curvature(s);
  }
  // The radius of curvature at s (infinite on a line).
  double Radius(double s) const {
    const Piece& p = At(&s);
    return p.circular ? p.radius : kInf;
  }
  // The next switching point after s (the path's end if none).
  double NextSwitchingPoint(double s, bool* discontinuity) const {
    auto it = std::upper_bound(switching_.begin(), switching_.end(), s,
                               [](double v, const std::pair<double, bool>& p) { return v < p.first; });
    if (it == switching_.end()) return *discontinuity = true, length_;
    *discontinuity = it->second;
    return it->first;
  }

 private:
  void Add(Piece p) {
    if (p.length < 1e-12) return;
    dof_ = int(p.circular ? p.x.size() : p.from.size());
    p.start = length_;
    for (double local : p.SwitchingPoints()) switching_.emplace_back(length_ + local, false);
    length_ += p.length;
    while (!switching_.empty() && switching_.back().first >= length_) switching_.pop_back();
    switching_.emplace_back(length_, true);
    pieces_.push_back(std::move(p));
  }
  // The piece holding s (clamped to the path), and s made local to it.
  const Piece& At(double* s) const {
    const double clamped = std::clamp(*s, 0.0, length_);
    auto it = std::upper_bound(pieces_.begin(), pieces_.end(), clamped,
                               [](double v, const Piece& p) { return v < p.start; });
    const Piece& p = it == pieces_.begin() ? pieces_.front() : *(it - 1);
    *s = std::clamp(clamped - p.start, 0.0, p.length);
    return p;
  }

  std::vector<Piece> pieces_;
  std::vector<std::pair<double, bool>> switching_;
  std::vector<double> waypoint_s_;
  double length_ = 0;
  int dof_ = 0;
};

struct Step {
  double s = 0, sd = 0, t = 0;
};

// The phase-plane integration (§IV–VI) of one path under the limits.
class Integrator {
 public:
  Integrator(const Path& path, const Vec& vmax, const Vec& amax, double dt)
      : path_(path), vmax_(vmax), amax_(amax), dt_(dt) {}

  // The steps from (0, 0) to (length, 0); false with `error` if it fails.
  bool Run(std::vector<Step>* out, std::string* error) {
    steps_ = {Step{}};
    double after = PathAcceleration(0, 0, true);
    while (valid_ && !IntegrateForward(after) && valid_) {
      double before = 0;
      Step sw;
      if (NextSwitchingPoint(steps_.back().s, &sw, &before, &after)) break;
      IntegrateBackward(sw.s, sw.sd, before);
    }
    if (valid_) IntegrateBackward(path_.length(), 0, PathAcceleration(path_.length(), 0, false));
    if (!valid_) return *error = error_, false;
    // A meeting of the two directions can repeat a step (or nearly): a step
    // without length would carry an arbitrary acceleration.
    std::vector<Step> kept{steps_.front()};
    for (size_t i = 1; i < steps_.size(); ++i)
      if (steps_[i].s - kept.back().s > 1e-9 || i + 1 == steps_.size()) kept.push_back(steps_[i]);
    if (kept.size() > 2 && kept.back().s - kept[kept.size() - 2].s <= 1e-9) kept.erase(kept.end() - 2);
    steps_ = std::move(kept);
    steps_.front().t = 0;
    for (size_t i = 1; i < steps_.size(); ++i) {
      const double mean = 0.5 * (steps_[i].sd + steps_[i - 1].sd);
      const double ds = steps_[i].s - steps_[i - 1].s;
      steps_[i].t = steps_[i - 1].t + (mean > 0 ? ds / mean : 0.0);
    }
    *out = std::move(steps_);
    return true;
  }

 private:
  // The integration step at (s, sd): the configured one, shorter where a
  // tight blend would turn the tangent by more than 0.02 rad within it (a
  // step holds its start's acceleration; on a tight blend at low speed that
  // is what overshoots the joint limits).
  double StepTime(double s, double sd) const {
    return sd > 0 ? std::min(dt_, 0.02 * path_.Radius(s) / sd) : dt_;
  }

  // One step from (s0, sd0) at `acc`, forward (the largest acceleration) or
  // backward (the smallest), not past `bound` (the next curvature jump):
  // its acceleration and length. A step holds one path acceleration, and
  // where the band of feasible ones moves within it (near the acceleration
  // limit curve) the step is halved until its acceleration also lies in the
  // band at its end. A step that ends above the curve is left to the
  // crossing's own handling.
  double StepAcceleration(double s0, double sd0, double acc, bool forward, double bound, double* dt_out) const {
    const double lo0 = PathAcceleration(forward ? s0 : s0 - 1e-9, sd0, false);
    const double hi0 = PathAcceleration(forward ? s0 : s0 - 1e-9, sd0, true);
    double dt = StepTime(forward ? s0 : s0 - 1e-9, sd0);
    for (int halvings = 0;; ++halvings, dt *= 0.5) {
      *dt_out = dt;
      const double sd1 = forward ? sd0 + dt * acc : sd0 - dt * acc;
      const double s1 = forward ? s0 + dt * 0.5 * (sd0 + sd1) : s0 - dt * 0.5 * (sd0 + sd1);
      const double end = std::clamp(forward ? std::min(s1, bound) : std::max(s1, bound), 0.0, path_.length());
      if (sd1 <= 0 || halvings >= 24 || sd1 > AccelerationLimitSpeed(end)) return acc;
      const double lo1 = PathAcceleration(end, sd1, false), hi1 = PathAcceleration(end, sd1, true);
      const double a = forward ? std::min(acc, hi1) : std::max(acc, lo1);
      // (A start on the curve itself may have lo0 a rounding error above hi0.)
      const double tol = 1e-6 * (1 + std::abs(a));
      const bool start_ok = lo0 > hi0 || (a >= lo0 - tol && a <= hi0 + tol);
      if (start_ok && a >= lo1 - tol && a <= hi1 + tol) return a;
    }
  }

  // The largest (or smallest) path acceleration at (s, sd) that keeps every
  // joint's acceleration f'(s) s̈ + f''(s) ṡ² within its limit (§IV).
  double PathAcceleration(double s, double sd, bool max) const {
    const Vec d = path_.Tangent(s), dd = path_.Curvature(s);
    const double sign = max ? 1.0 : -1.0;
    double best = std::numeric_limits<double>::max();
    for (int i = 0; i < d.size(); ++i)
      if (d[i] != 0) best = std::min(best, amax_[i] / std::abs(d[i]) - sign * dd[i] * sd * sd / d[i]);
    return sign * best;
  }
  double PhaseSlope(double s, double sd, bool max) const { return PathAcceleration(s, sd, max) / sd; }

  // The largest ṡ at which some s̈ still satisfies every joint's
  // acceleration limit: the acceleration limit curve (§V-A).
  double AccelerationLimitSpeed(double s) const {
    const Vec d = path_.Tangent(s), dd = path_.Curvature(s);
    double best = kInf;
    for (int i = 0; i < d.size(); ++i) {
      if (d[i] != 0) {
        for (int j = i + 1; j < d.size(); ++j) {
          if (d[j] == 0) continue;
          const double a_ij = dd[i] / d[i] - dd[j] / d[j];
          if (a_ij != 0)
            best = std::min(best,
                            std::sqrt((amax_[i] / std::abs(d[i]) + amax_[j] / std::abs(d[j])) / std::abs(a_ij)));
        }
      } else if (dd[i] != 0) {
        best = std::min(best, std::sqrt(amax_[i] / std::abs(dd[i])));
      }
    }
    return best;
  }
  double AccelerationLimitSlope(double s) const {
    return (AccelerationLimitSpeed(s + kEps) - AccelerationLimitSpeed(s - kEps)) / (2 * kEps);
  }
  // The velocity limit curve (§V-B) and its slope.
  double VelocityLimitSpeed(double s) const {
    const Vec d = path_.Tangent(s);
    double best = kInf;
    for (int i = 0; i < d.size(); ++i) best = std::min(best, vmax_[i] / std::abs(d[i]));
    return best;
  }
  double VelocityLimitSlope(double s) const {
    const Vec d = path_.Tangent(s), dd = path_.Curvature(s);
    double best = kInf;
    int active = 0;
    for (int i = 0; i < d.size(); ++i) {
      const double v = vmax_[i] / std::abs(d[i]);
      if (v < best) best = v, active = i;
    }
    return -(vmax_[active] * dd[active]) / (d[active] * std::abs(d[active]));
  }

  // Forward at the largest acceleration from the last step; true when the
  // path's end is reached (or the integration failed), false where it meets a
  // limit curve it cannot follow (then a switching point is searched).
  bool IntegrateForward(double acceleration) {
    double s = steps_.back().s, sd = steps_.back().sd;
    const auto& switching = path_.switching_points();
    size_t next = 0;
    for (long guard = 0;; ++guard) {
      if (guard > kMaxIntegrationSteps) return Fail("forward integration did not reach the path's end");
      while (next < switching.size() && (switching[next].first <= s || !switching[next].second)) ++next;
      const double s0 = s, sd0 = sd;
      double dt = 0;
      const double end = next < switching.size() ? switching[next].first - 1e-9 : path_.length();
      acceleration = StepAcceleration(s0, sd0, acceleration, true, end, &dt);
      sd += dt * acceleration;
      s += dt * 0.5 * (sd0 + sd);
      if (next < switching.size() && s > switching[next].first) {
        // Land exactly on a curvature jump (a step just past it would be
        // repeated by the next search).
        if (s - switching[next].first < kEps) continue;
        sd = sd0 + (switching[next].first - s0) * (sd - sd0) / (s - s0);
        s = switching[next].first;
      }
      if (s > path_.length()) {
        steps_.push_back({s, sd});
        return true;
      }
      if (sd < 0) return Fail("forward integration: negative path speed");
      if (sd > VelocityLimitSpeed(s) && PhaseSlope(s0, VelocityLimitSpeed(s0), false) <= VelocityLimitSlope(s0))
        sd = VelocityLimitSpeed(s);  // follow the velocity limit curve
      steps_.push_back({s, sd});
      acceleration = PathAcceleration(s, sd, true);
      if (sd > AccelerationLimitSpeed(s) || sd > VelocityLimitSpeed(s)) {
        // Bisect for where the step crossed the limit curve.
        const Step over = steps_.back();
        steps_.pop_back();
        double lo = steps_.back().s, lo_sd = steps_.back().sd, hi = over.s, hi_sd = over.sd;
        while (hi - lo > kEps) {
          const double mid = 0.5 * (lo + hi);
          double mid_sd = 0.5 * (lo_sd + hi_sd);
          if (mid_sd > VelocityLimitSpeed(mid) &&
              PhaseSlope(lo, VelocityLimitSpeed(lo), false) <= VelocityLimitSlope(lo))
            mid_sd = VelocityLimitSpeed(mid);
          if (mid_sd > AccelerationLimitSpeed(mid) || mid_sd > VelocityLimitSpeed(mid))
            hi = mid, hi_sd = mid_sd;
          else
            lo = mid, lo_sd = mid_sd;
        }
        steps_.push_back({lo, lo_sd});
        const Step& last = steps_.back();
        if (AccelerationLimitSpeed(hi) < VelocityLimitSpeed(hi)) {
          if (next < switching.size() && hi > switching[next].first) return false;
          if (PhaseSlope(last.s, last.sd, true) > AccelerationLimitSlope(last.s)) return false;
        } else if (PhaseSlope(last.s, last.sd, false) > VelocityLimitSlope(last.s)) {
          return false;
        }
      }
    }
  }

  // Backward at the smallest acceleration from (s, sd) until the curve meets
  // the forward steps; the steps past the meeting are replaced.
  void IntegrateBackward(double s, double sd, double acceleration) {
    if (steps_.size() < 2) steps_.insert(steps_.begin(), steps_.front());
    size_t i2 = steps_.size() - 1, i1 = i2 - 1;
    std::vector<Step> back;  // decreasing s
    double slope = 0;
    // Like the forward integration, land on each curvature jump passed, so
    // that no step carries one piece's acceleration into the next.
    const auto& switching = path_.switching_points();
    auto jump_before = [&](double at) {
      auto it = std::lower_bound(switching.begin(), switching.end(), at,
                                 [](const std::pair<double, bool>& p, double v) { return p.first < v; });
      while (it != switching.begin()) {
        --it;
        if (it->second) return it->first;
      }
      return -kInf;
    };
    double next_jump = jump_before(s);
    for (long guard = 0; i1 != 0 || s >= 0; ++guard) {
      if (guard > kMaxIntegrationSteps) return void(Fail("backward integration did not meet the forward one"));
      if (steps_[i1].s <= s) {
        back.push_back({s, sd});
        double dt = 0;
        acceleration = StepAcceleration(s, sd, acceleration, false, next_jump + 1e-9, &dt);
        sd -= dt * acceleration;
        s -= dt * 0.5 * (sd + back.back().sd);
        if (s < next_jump && back.back().s - next_jump > kEps) {
          sd = back.back().sd + (next_jump - back.back().s) * (sd - back.back().sd) / (s - back.back().s);
          s = next_jump;
        }
        if (s <= next_jump) next_jump = jump_before(s);
        // Just below s: the piece the next step runs on.
        acceleration = PathAcceleration(s - 1e-9, sd, false);
        slope = (back.back().sd - sd) / (back.back().s - s);
        if (sd < 0) return void(Fail("backward integration: negative path speed"));
      } else {
        --i1, --i2;
      }
      if (back.empty()) continue;
      const double start_slope = (steps_[i2].sd - steps_[i1].sd) / (steps_[i2].s - steps_[i1].s);
      const double meet = (steps_[i1].sd - sd + slope * s - start_slope * steps_[i1].s) / (slope - start_slope);
      if (std::max(steps_[i1].s, s) - kEps <= meet && meet <= kEps + std::min(steps_[i2].s, back.back().s)) {
        const double meet_sd = steps_[i1].sd + start_slope * (meet - steps_[i1].s);
        steps_.resize(i2);
        steps_.push_back({meet, meet_sd});
        steps_.insert(steps_.end(), back.rbegin(), back.rend());
        return;
      }
    }
    Fail("backward integration did not meet the forward one");
  }

  // The next point from s where the optimal curve must touch a limit curve
  // (§VI): true if there is none before the path's end.
  bool NextSwitchingPoint(double s, Step* point, double* before, double* after) const {
    Step acc{s, 0};
    double acc_before = 0, acc_after = 0;
    bool acc_end = false;
    do {
      acc_end = NextAccelerationSwitchingPoint(acc.s, &acc, &acc_before, &acc_after);
    } while (!acc_end && acc.sd > VelocityLimitSpeed(acc.s));
    Step vel{s, 0};
    double vel_before = 0, vel_after = 0;
    bool vel_end = false;
    do {
      vel_end = NextVelocitySwitchingPoint(vel.s, &vel, &vel_before, &vel_after);
    } while (!vel_end && vel.s <= acc.s &&
             (vel.sd > AccelerationLimitSpeed(vel.s - kEps) || vel.sd > AccelerationLimitSpeed(vel.s + kEps)));
    if (acc_end && vel_end) return true;
    if (!acc_end && (vel_end || acc.s <= vel.s)) {
      *point = acc, *before = acc_before, *after = acc_after;
    } else {
      *point = vel, *before = vel_before, *after = vel_after;
    }
    return false;
  }

  // On the acceleration limit curve: at a curvature jump, or where the
  // curve's slope changes sign (§VI-A).
  bool NextAccelerationSwitchingPoint(double s, Step* point, double* before, double* after) const {
    double sd = 0;
    for (;;) {
      bool discontinuity = false;
      s = path_.NextSwitchingPoint(s, &discontinuity);
      if (s > path_.length() - kEps) return true;
      if (discontinuity) {
        const double before_sd = AccelerationLimitSpeed(s - kEps), after_sd = AccelerationLimitSpeed(s + kEps);
        sd = std::min(before_sd, after_sd);
        *before = PathAcceleration(s - kEps, sd, false);
        *after = PathAcceleration(s + kEps, sd, true);
        if ((before_sd > after_sd || PhaseSlope(s - kEps, sd, false) > AccelerationLimitSlope(s - 2 * kEps)) &&
            (before_sd < after_sd || PhaseSlope(s + kEps, sd, true) < AccelerationLimitSlope(s + 2 * kEps)))
          break;
      } else {
        sd = AccelerationLimitSpeed(s);
        *before = *after = 0;
        if (AccelerationLimitSlope(s - kEps) < 0 && AccelerationLimitSlope(s + kEps) > 0) break;
      }
    }
    *point = {s, sd};
    return false;
  }

  // On the velocity limit curve: where the smallest acceleration stops
  // keeping the motion under it (§VI-B), found by a scan and bisection.
  bool NextVelocitySwitchingPoint(double s, Step* point, double* before, double* after) const {
    // Where the smallest acceleration leaves the curve upwards (the motion
    // cannot stay under it), then the first point after where it no longer does.
    auto slope_gap = [&](double p) { return PhaseSlope(p, VelocityLimitSpeed(p), false) - VelocityLimitSlope(p); };
    auto above = [&](double p) { return slope_gap(p) > 0; };
    // The scan's step: short enough not to jump over a tight blend.
    auto step = [&](double p) { return std::min(kSearchStep, 0.05 * path_.Radius(p)); };
    // It may start at s, but must end past it (the search goes on from there).
    bool started = slope_gap(s) >= 0;
    double prev = s;
    do {
      prev = s;
      s += step(s);
      if (slope_gap(s) >= 0) started = true;
    } while ((!started || above(s)) && s < path_.length());
    if (s >= path_.length()) return true;
    double lo = prev, hi = s;
    while (hi - lo > kEps) {
      const double mid = 0.5 * (lo + hi);
      (above(mid) ? lo : hi) = mid;
    }
    *before = PathAcceleration(lo, VelocityLimitSpeed(lo), false);
    *after = PathAcceleration(hi, VelocityLimitSpeed(hi), true);
    *point = {hi, VelocityLimitSpeed(hi)};
    return false;
  }

  bool Fail(std::string why) {
    valid_ = false;
    error_ = std::move(why);
    return true;
  }

  const Path& path_;
  const Vec vmax_, amax_;
  const double dt_;
  std::vector<Step> steps_;
  bool valid_ = true;
  std::string error_;
};

}  // namespace

struct TimeOptimalTrajectory::Motion {
  Path path;
  std::vector<Step> steps;
  std::vector<double> waypoint_times;
  Vec single;  // the only configuration of a path without length

  // s, ṡ and s̈ at time t: each step has a constant s̈ (the integration's).
  void PathState(double t, double* s, double* sd, double* sdd) const {
    if (steps.size() < 2) return void(*s = *sd = *sdd = 0);
    t = std::clamp(t, 0.0, steps.back().t);
    auto it = std::upper_bound(steps.begin(), steps.end(), t, [](double v, const Step& p) { return v < p.t; });
    if (it == steps.end()) --it;
    if (it == steps.begin()) ++it;
    const Step& a = *(it - 1);
    const double h = it->t - a.t;
    // From the speeds, not the positions: over a short step the positions'
    // difference loses its digits (the step's length is h (ṡ_a + ṡ_b) / 2).
    const double acc = h > 0 ? (it->sd - a.sd) / h : 0.0;
    const double u = t - a.t;
    *s = a.s + u * a.sd + 0.5 * u * u * acc;
    *sd = a.sd + u * acc;
    *sdd = acc;
  }
};

bool TrajectoryOptions::IsValid(std::string* error) const {
  if (!(max_deviation >= 0 && std::isfinite(max_deviation)) || !(time_step > 0 && time_step <= 0.1) ||
      !(velocity_share > 0 && velocity_share <= 1) || !(acceleration_share > 0 && acceleration_share <= 1)) {
    *error = "trajectory options need max_deviation >= 0, time_step in (0, 0.1] s and limit shares in (0, 1]";
    return false;
  }
  return true;
}

TimeOptimalTrajectory TimeOptimalTrajectory::Compute(const std::vector<JointVector>& waypoints,
                                                     const JointVector& max_velocity,
                                                     const JointVector& max_acceleration,
                                                     const TrajectoryOptions& options) {
  TimeOptimalTrajectory out;
  const auto fail = [&out](TrajectoryStatus status, std::string message) {
    out.status_ = status;
    out.message_ = std::move(message);
    out.motion_.reset();
    return out;
  };
  std::string error;
  if (!options.IsValid(&error)) return fail(TrajectoryStatus::kBadInput, error);
  if (waypoints.empty()) return fail(TrajectoryStatus::kBadInput, "a trajectory needs at least one waypoint");
  const long dof = max_velocity.size();
  if (dof < 1 || dof > kMaxJoints)
    return fail(TrajectoryStatus::kBadInput, "a trajectory takes 1 to " + std::to_string(kMaxJoints) + " joints, not " +
                                                 std::to_string(dof));
  if (max_acceleration.size() != dof || !(max_velocity.array() > 0).all() ||
      !(max_acceleration.array() > 0).all() || !max_velocity.allFinite() || !max_acceleration.allFinite())
    return fail(TrajectoryStatus::kBadInput, "velocity and acceleration limits must be positive, one per joint");
  for (const JointVector& q : waypoints)
    if (q.size() != dof || !q.allFinite())
      return fail(TrajectoryStatus::kBadInput,
                  "every waypoint needs " + std::to_string(dof) + " finite joint values");
  auto motion = std::make_shared<Motion>();
  motion->single = waypoints.front();
  if (!motion->path.Build(waypoints, options.max_deviation))
    return fail(TrajectoryStatus::kIntegrationFailed, "a corner turns back on itself and cannot be blended");
  if (motion->path.length() > 0) {
    Integrator integrator(motion->path, options.velocity_share * max_velocity,
                          options.acceleration_share * max_acceleration, options.time_step);
    if (!integrator.Run(&motion->steps, &error)) return fail(TrajectoryStatus::kIntegrationFailed, error);
  }
  // The integration is exact only between its steps' ends: where a step
  // bridges a curvature jump or meets the other direction's curve, what it
  // commands can exceed a limit. Every step is checked at five points
  // against the true limits, and a motion that exceeds one is refused (the
  // caller then blends less or stops at the waypoints).
  for (size_t i = 1; i < motion->steps.size(); ++i) {
    const double t0 = motion->steps[i - 1].t, h = motion->steps[i].t - t0;
    for (const double u : {0.0, 0.25, 0.5, 0.75, 1.0}) {
      double s, sd, sdd;
      motion->PathState(t0 + u * h, &s, &sd, &sdd);
      const Vec tangent = motion->path.Tangent(s);
      const Vec qd = tangent * sd, qdd = tangent * sdd + motion->path.Curvature(s) * (sd * sd);
      for (long k = 0; k < dof; ++k)
        if (std::abs(qd[k]) > max_velocity[k] * (1 + 1e-9) || std::abs(qdd[k]) > max_acceleration[k] * (1 + 1e-9)) {
          return fail(TrajectoryStatus::kIntegrationFailed,
                      "the integrated motion exceeds joint " + std::to_string(k) + "'s limits at t = " +
                          std::to_string(t0 + u * h) + " s (velocity " +
                          std::to_string(std::abs(qd[k]) / max_velocity[k]) + ", acceleration " +
                          std::to_string(std::abs(qdd[k]) / max_acceleration[k]) + " of the limit)");
        }
    }
  }
  // Each waypoint's time: the first step at or past its s (steps are
  // increasing in s and t), refined within that step.
  const auto time_at = [&steps = motion->steps](double s_i) {
    if (steps.size() < 2) return 0.0;
    auto it = std::lower_bound(steps.begin(), steps.end(), s_i, [](const Step& p, double v) { return p.s < v; });
    if (it == steps.end()) return steps.back().t;
    if (it == steps.begin()) return 0.0;
    const Step& a = *(it - 1);
    const double span = it->s - a.s;
    return a.t + (span > 0 ? (s_i - a.s) / span : 1.0) * (it->t - a.t);
  };
  for (const double s_i : motion->path.waypoint_s()) motion->waypoint_times.push_back(time_at(s_i));
  out.status_ = TrajectoryStatus::kOk;
  out.motion_ = std::move(motion);
  return out;
}

double TimeOptimalTrajectory::duration() const {
  return motion_ && motion_->steps.size() >= 2 ? motion_->steps.back().t : 0.0;
}

JointVector TimeOptimalTrajectory::Position(double t) const {
  if (motion_->steps.size() < 2) return motion_->single;
  double s, sd, sdd;
  motion_->PathState(t, &s, &sd, &sdd);
  return motion_->path.Config(s);
}

JointVector TimeOptimalTrajectory::Velocity(double t) const {
  if (motion_->steps.size() < 2) return JointVector::Zero(motion_->single.size());
  double s, sd, sdd;
  motion_->PathState(t, &s, &sd, &sdd);
  return motion_->path.Tangent(s) * sd;
}

JointVector TimeOptimalTrajectory::Acceleration(double t) const {
  if (motion_->steps.size() < 2) return JointVector::Zero(motion_->single.size());
  double s, sd, sdd;
  motion_->PathState(t, &s, &sd, &sdd);
  return motion_->path.Tangent(s) * sdd + motion_->path.Curvature(s) * (sd * sd);
}

const std::vector<double>& TimeOptimalTrajectory::waypoint_times() const { return motion_->waypoint_times; }

std::vector<std::vector<JointVector>> TimeOptimalTrajectory::PathPolylines(double max_sagitta, bool whole_path) const {
  if (motion_->steps.size() < 2) return {{JointVector(motion_->single)}};
  return motion_->path.Polylines(max_sagitta, whole_path);
}

}  // namespace graspdb::grasping
