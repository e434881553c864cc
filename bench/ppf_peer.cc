#include "ppf_peer.h"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/surface_matching.hpp>

namespace graspdb::bench {
namespace {

using Clock = std::chrono::steady_clock;

cv::Mat ToMat(const std::vector<Eigen::Vector3f>& positions, const std::vector<Eigen::Vector3f>& normals) {
  cv::Mat m(int(positions.size()), 6, CV_32F);
  for (size_t i = 0; i < positions.size(); ++i) {
    float* row = m.ptr<float>(int(i));
    for (int k = 0; k < 3; ++k) {
      row[k] = positions[i][k];
      row[3 + k] = normals[i][k];
    }
  }
  return m;
}

struct Model {
  std::string name;
  cv::Mat cloud;  // O frame, Nx6
  std::unique_ptr<cv::ppf_match_3d::PPF3DDetector> detector;
  Eigen::Vector3d centroid;
  double diameter = 0;
};

std::vector<Detection> Detect(const std::vector<Model>& models, const PpfScene& s, const PpfParams& p) {
  const cv::Mat scene = ToMat(s.points_W.positions, s.points_W.normals);
  std::vector<Detection> out;
  for (const Model& m : models) {
    const auto count = s.instances.find(m.name);
    if (count == s.instances.end() || count->second <= 0 || scene.rows < 10) continue;
    std::vector<cv::ppf_match_3d::Pose3DPtr> poses;
    m.detector->match(scene, poses, p.scene_sample_step, p.scene_distance);
    if (poses.size() > size_t(p.candidates)) poses.resize(size_t(p.candidates));  // sorted by votes
    if (poses.empty()) continue;
    cv::ppf_match_3d::ICP icp(p.icp_iterations, 0.005f, 2.5f, 8);
    icp.registerModelToScene(m.cloud, scene, poses);
    // Distinct poses, best voted first: a pose whose centre lies within half
    // a diameter of a kept one is the same object again.
    std::vector<Eigen::Vector3d> kept;
    for (const auto& pose : poses) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) X.matrix()(r, c) = pose->pose(r, c);
      const Eigen::Vector3d c = X * m.centroid;
      bool duplicate = false;
      for (const auto& k : kept) duplicate = duplicate || (k - c).norm() < 0.5 * m.diameter;
      if (duplicate) continue;
      kept.push_back(c);
      out.push_back({m.name, X});
      if (int(kept.size()) == count->second) break;
    }
  }
  return out;
}

// The child: trains, then writes one line per event to `fd`:
//   T <ms>                       training done
//   S <ms> <n>                   a scene done, then n lines
//   D <model> <12 numbers>       a detection, X_WO's top 3x4, row-major
void Child(int fd, const std::vector<const recognition::Database*>& dbs, const std::vector<PpfScene>& scenes,
           const PpfParams& p) {
  FILE* out = fdopen(fd, "w");
  auto t0 = Clock::now();
  std::vector<Model> models;
  for (const recognition::Database* db : dbs) {
    const schema::ArtifactView& a = db->artifact();
    std::vector<Eigen::Vector3f> pos, nrm;
    for (size_t i = 0; i < a.surface.size(); ++i) {
      pos.push_back(a.surface[i].position);
      nrm.push_back(a.surface[i].normal);
    }
    Model m;
    m.name = db->name();
    m.cloud = ToMat(pos, nrm);
    m.centroid = Centroid(a);
    m.diameter = Diameter(a);
    m.detector = std::make_unique<cv::ppf_match_3d::PPF3DDetector>(p.model_sampling, 0.05, 30);
    m.detector->setSearchParams(p.cluster_position * m.diameter, p.cluster_rotation, false);
    m.detector->trainModel(m.cloud);
    models.push_back(std::move(m));
  }
  std::fprintf(out, "T %.3f\n", std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  std::fflush(out);
  for (const PpfScene& s : scenes) {
    t0 = Clock::now();
    const std::vector<Detection> d = Detect(models, s, p);
    std::fprintf(out, "S %.3f %zu\n", std::chrono::duration<double, std::milli>(Clock::now() - t0).count(), d.size());
    for (const Detection& x : d) {
      std::fprintf(out, "D %s", x.model.c_str());
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) std::fprintf(out, " %.9g", x.X_WO.matrix()(r, c));
      std::fprintf(out, "\n");
    }
    std::fflush(out);
  }
  std::fclose(out);
}

}  // namespace

PpfRun RunPpf(const std::vector<const recognition::Database*>& models, const std::vector<PpfScene>& scenes,
              const PpfParams& params) {
  PpfRun run;
  int fds[2];
  if (pipe(fds) != 0) {
    run.error = "pipe failed";
    return run;
  }
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid < 0) {
    run.error = "fork failed";
    return run;
  }
  if (pid == 0) {
    close(fds[0]);
    Child(fds[1], models, scenes, params);
    _exit(0);
  }
  close(fds[1]);
  const auto deadline = Clock::now() + std::chrono::duration<double>(params.time_limit_s);
  std::string buffer;
  bool eof = false;
  while (!eof) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) break;
    pollfd pfd{fds[0], POLLIN, 0};
    if (poll(&pfd, 1, int(std::min<long long>(left, 1000))) <= 0) continue;
    char chunk[4096];
    const ssize_t n = read(fds[0], chunk, sizeof chunk);
    if (n <= 0)
      eof = true;
    else
      buffer.append(chunk, size_t(n));
  }
  if (!eof) kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  close(fds[0]);
  if (eof && !(WIFEXITED(status) && WEXITSTATUS(status) == 0)) run.error = "the PPF child process failed";

  // Parse what arrived; a scene counts only when all its lines did.
  std::istringstream in(buffer);
  std::string line;
  std::vector<Detection> pending;
  size_t expected = 0;
  double scene_ms = 0;
  auto complete = [&] {
    if (expected == pending.size() && scene_ms > 0) {
      run.detections.push_back(pending);
      run.milliseconds.push_back(scene_ms);
      ++run.finished_scenes;
      scene_ms = 0;
    }
  };
  while (std::getline(in, line)) {
    if (in.eof() && !eof) break;  // a partial last line
    std::istringstream l(line);
    char tag = 0;
    l >> tag;
    if (tag == 'T') {
      l >> run.training_ms;
      run.trained = true;
    } else if (tag == 'S') {
      l >> scene_ms >> expected;
      pending.clear();
      if (scene_ms <= 0) scene_ms = 1e-3;
      complete();
    } else if (tag == 'D') {
      Detection d;
      l >> d.model;
      d.X_WO = Eigen::Isometry3d::Identity();
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) l >> d.X_WO.matrix()(r, c);
      pending.push_back(d);
      complete();
    }
  }
  return run;
}

}  // namespace graspdb::bench
