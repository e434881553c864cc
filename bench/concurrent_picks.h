// Whole picks (recognition included) on several threads that share one
// loaded database and one robot model, compared with the same picks made on
// one thread: the concurrency test (tests/concurrency/, also under
// ThreadSanitizer in CI) and its benchmark (bench/concurrency_bench.cc).
#pragma once

#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "graspdb/grasping/pick.h"
#include "graspdb/io/joint_limits_file.h"
#include "graspdb/recognition/database.h"

namespace graspdb::bench {

// The shipped arm (models/robots/iiwa14_graspdb.urdf, with its joint limits
// file), as the tools load it; false after printing why.
inline bool LoadShippedArm(const std::string& source_dir, grasping::RobotModel* robot) {
  std::string error;
  if (io::LoadRobot(source_dir + "/models/robots/iiwa14_graspdb.urdf", "", robot, &error)) return true;
  std::fprintf(stderr, "%s\n", error.c_str());
  return false;
}

// The request every pick makes: Pick recognises the objects itself, cropped
// to the default world's box, as grasprt pick does, each pick's own work
// on `inner_threads` threads (RecognitionOptions / PickOptions::threads).
inline grasping::PickRequest ConcurrentPickRequest(const recognition::Database& db, const grasping::RobotModel& robot,
                                                   const recognition::ScanCloud& scan, int inner_threads) {
  grasping::PickRequest r;
  r.databases = {&db};
  r.scan = &scan;
  r.robot = &robot;
  r.world = grasping::DefaultPickWorld(robot.dof());
  r.recognition_options.preprocess.crop = true;
  r.recognition_options.threads = r.options.threads = inner_threads;
  // Results are compared, not times: 8 threads on 2 cores under TSan take
  // longer than the 10 s default budget, and a timeout would differ.
  r.deadline = std::chrono::steady_clock::now() + std::chrono::hours(1);
  return r;
}

// Everything a pick decides, to the last bit: status, the objects' poses
// (when Pick recognised them), the grasp, every waypoint and time.
inline std::string PickFingerprint(const grasping::PickResult& r, bool with_recognition) {
  std::string s = std::string(grasping::PickStatusToString(r.status)) + " " + r.grasp.key + "\n";
  char buffer[64];
  auto add = [&](double v) {
    std::snprintf(buffer, sizeof buffer, "%a ", v);  // exact
    s += buffer;
  };
  if (with_recognition)
    for (const auto& o : r.recognition.objects)
      for (int k = 0; k < 16; ++k) add(o.X_WO.matrix()(k / 4, k % 4));
  for (const grasping::TimedPath& p : r.segments) {
    for (const auto& q : p.joints)
      for (int k = 0; k < q.size(); ++k) add(q[k]);
    for (const double t : p.times) add(t);
    for (const double t : p.samples.t) add(t);
    for (const auto* rows : {&p.samples.q, &p.samples.qd, &p.samples.qdd})
      for (const auto& q : *rows)
        for (int k = 0; k < q.size(); ++k) add(q[k]);
  }
  return s;
}

struct ConcurrentPicksResult {
  int picks = 0;       // on the threads
  int mismatches = 0;  // picks whose fingerprint differs from the single-threaded one
  int failures = 0;    // single-threaded reference picks that found no plan
  std::string first_mismatch;
  std::vector<double> pick_s;  // each threaded pick's time
  double single_s = 0, threaded_s = 0;  // wall time: the reference picks, all threaded picks
};

// One pick per scan on this thread (the reference, one thread inside the
// pick too), then `threads` threads of `per_thread` picks each (each pick
// on `inner_threads` threads: the same results whatever the count), thread t's pick i on scan (t + i) mod n. The
// first `recognising` picks of each thread recognise the objects themselves
// (compared with the reference's poses too); the others are given the
// reference's recognition, which keeps the test short under TSan.
inline ConcurrentPicksResult RunConcurrentPicks(const recognition::Database& db, const grasping::RobotModel& robot,
                                                const std::vector<recognition::ScanCloud>& scans, int threads,
                                                int per_thread, int recognising, int inner_threads = 1) {
  using Clock = std::chrono::steady_clock;
  ConcurrentPicksResult out;
  std::vector<grasping::PickResult> reference;
  const auto single_start = Clock::now();
  for (const recognition::ScanCloud& scan : scans) {
    reference.push_back(grasping::Pick(ConcurrentPickRequest(db, robot, scan, 1)));
    out.failures += !reference.back();
  }
  out.single_s = std::chrono::duration<double>(Clock::now() - single_start).count();
  std::mutex mutex;
  std::vector<std::thread> workers;
  const auto threaded_start = Clock::now();
  for (int t = 0; t < threads; ++t)
    workers.emplace_back([&, t] {
      for (int i = 0; i < per_thread; ++i) {
        const size_t k = size_t(t + i) % scans.size();
        const bool recognise = i < recognising;
        grasping::PickRequest request = ConcurrentPickRequest(db, robot, scans[k], inner_threads);
        if (!recognise) request.recognition = &reference[k].recognition;
        const auto start = Clock::now();
        const std::string fingerprint = PickFingerprint(grasping::Pick(request), recognise);
        const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
        const std::lock_guard<std::mutex> lock(mutex);
        ++out.picks;
        out.pick_s.push_back(seconds);
        if (fingerprint != PickFingerprint(reference[k], recognise) && out.mismatches++ == 0)
          out.first_mismatch = "thread " + std::to_string(t) + ", pick " + std::to_string(i) + " on scan " +
                               std::to_string(k) + ": " + fingerprint.substr(0, 80);
      }
    });
  for (std::thread& w : workers) w.join();
  out.threaded_s = std::chrono::duration<double>(Clock::now() - threaded_start).count();
  return out;
}

}  // namespace graspdb::bench
