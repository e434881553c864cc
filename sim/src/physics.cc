// MuJoCo world built from MJCF text in a virtual file system.
#include "physics.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

namespace graspdb::sim::detail {
namespace {

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string Vec(const Eigen::Vector3d& v) { return Num(v.x()) + " " + Num(v.y()) + " " + Num(v.z()); }

std::string Quat(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return Num(q.w()) + " " + Num(q.x()) + " " + Num(q.y()) + " " + Num(q.z());
}

std::string StaticBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return "    <geom type=\"box\" pos=\"" + Vec((lo + hi) / 2) + "\" size=\"" + Vec((hi - lo) / 2) + "\"/>\n";
}

std::string SceneXml(const TransportBox& box, const std::vector<const ObjectModel*>& objects,
                     const std::vector<Eigen::Isometry3d>& X_WO, const PhysicsOptions& o) {
  std::string x = "<mujoco model=\"graspdb_box\">\n  <compiler angle=\"radian\" inertiafromgeom=\"true\"/>\n";
  x += "  <option timestep=\"" + Num(o.timestep) + "\" gravity=\"0 0 -9.81\" cone=\"elliptic\">\n";
  // Several contact points between convex shapes, or cylinders on a floor rock.
  x += "    <flag multiccd=\"enable\"/>\n  </option>\n";
  x += "  <default><geom solref=\"" + Num(o.solref_timeconst) + " 1\" solimp=\"0.99 0.999 0.0005 0.5 2\" friction=\"" +
       Num(o.friction) + " 0.005 0.0005\" density=\"" + Num(o.density) + "\" condim=\"6\"/></default>\n";
  x += "  <asset>\n";
  for (size_t i = 0; i < objects.size(); ++i)
    for (const CollisionShape& s : objects[i]->shapes)
      if (s.type == CollisionShape::Type::kConvexHull) {
        x += "    <mesh name=\"hull" + std::to_string(i) + "\" vertex=\"";
        for (const auto& v : objects[i]->mesh.vertices) x += Vec(v) + " ";
        x += "\"/>\n";
      }
  x += "  </asset>\n  <worldbody>\n";
  // The box: thicker than drawn, outward only, so nothing tunnels through.
  const double hx = box.inner_size.x() / 2, hy = box.inner_size.y() / 2, h = box.wall_height, t = 0.05;
  x += StaticBox({-hx - t, -hy - t, -0.1}, {hx + t, hy + t, 0.0});
  x += StaticBox({-hx - t, -hy - t, 0.0}, {-hx, hy + t, h});
  x += StaticBox({hx, -hy - t, 0.0}, {hx + t, hy + t, h});
  x += StaticBox({-hx, -hy - t, 0.0}, {hx, -hy, h});
  x += StaticBox({-hx, hy, 0.0}, {hx, hy + t, h});
  for (size_t i = 0; i < objects.size(); ++i) {
    x += "    <body name=\"o" + std::to_string(i) + "\" pos=\"" + Vec(X_WO[i].translation()) + "\" quat=\"" +
         Quat(X_WO[i].linear()) + "\">\n      <freejoint/>\n";
    for (const CollisionShape& s : objects[i]->shapes) {
      switch (s.type) {
        case CollisionShape::Type::kSphere:
          x += "      <geom type=\"sphere\" size=\"" + Num(s.radius) + "\" pos=\"" + Vec(s.X_OS.translation()) +
               "\"/>\n";
          break;
        case CollisionShape::Type::kCylinder:
          x += "      <geom type=\"cylinder\" size=\"" + Num(s.radius) + " " + Num(s.half_length) + "\" pos=\"" +
               Vec(s.X_OS.translation()) + "\" quat=\"" + Quat(s.X_OS.linear()) + "\"/>\n";
          break;
        case CollisionShape::Type::kConvexHull:
          x += "      <geom type=\"mesh\" mesh=\"hull" + std::to_string(i) + "\"/>\n";
          break;
      }
    }
    x += "    </body>\n";
  }
  x += "  </worldbody>\n</mujoco>\n";
  return x;
}

}  // namespace

Physics::Physics(const TransportBox& box, const std::vector<const ObjectModel*>& objects,
                 const std::vector<Eigen::Isometry3d>& X_WO, const PhysicsOptions& options)
    : count_(objects.size()), options_(options) {
  const std::string xml = SceneXml(box, objects, X_WO, options);
  // MuJoCo loads from files only; its virtual file system holds the text.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "graspdb_scene.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, int(xml.size())) != 0)
    throw SimError("MuJoCo: cannot create the scene file");
  const int index = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1000] = "";
  model_ = mj_loadXML(name, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (model_ == nullptr) throw SimError(std::string("MuJoCo could not build the scene: ") + error);
  data_ = mj_makeData(model_);
  mj_forward(model_, data_);
}

Physics::~Physics() {
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
}

double Physics::Settle(bool* at_rest) {
  // At rest when, over a window of rest_time, no body moved or turned more
  // than the rest speeds allow: displacement over a window, not the
  // instantaneous velocity, which contact chatter keeps from ever being zero.
  const double dt = model_->opt.timestep;
  const int window_steps = std::max(1, int(std::lround(options_.rest_time / dt)));
  std::vector<Eigen::Isometry3d> start(count_);
  auto active = [&](size_t i) {
    const int geom = model_->body_geomadr[int(i) + 1];
    return geom < 0 || model_->geom_contype[geom] != 0;  // removed bodies have no contacts
  };
  double t = 0.0;
  *at_rest = false;
  while (t < options_.time_limit) {
    for (size_t i = 0; i < count_; ++i) start[i] = Pose(i);
    for (int k = 0; k < window_steps; ++k) mj_step(model_, data_);
    t += window_steps * dt;
    double moved = 0.0, turned = 0.0;
    for (size_t i = 0; i < count_; ++i) {
      if (!active(i)) continue;
      const Eigen::Isometry3d now = Pose(i);
      moved = std::max(moved, (now.translation() - start[i].translation()).norm());
      turned = std::max(turned, Eigen::AngleAxisd(start[i].linear().transpose() * now.linear()).angle());
    }
    if (moved < options_.rest_speed * options_.rest_time && turned < options_.rest_spin * options_.rest_time) {
      *at_rest = true;
      break;
    }
  }
  return t;
}

Eigen::Isometry3d Physics::Pose(size_t i) const {
  const int body = int(i) + 1;
  const mjtNum* p = data_->xpos + 3 * body;
  const mjtNum* q = data_->xquat + 4 * body;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return X;
}

void Physics::Remove(size_t i) {
  const int body = int(i) + 1;
  for (int g = model_->body_geomadr[body]; g < model_->body_geomadr[body] + model_->body_geomnum[body]; ++g) {
    model_->geom_contype[g] = 0;
    model_->geom_conaffinity[g] = 0;
  }
  // Park it far below the box; without contacts it touches nothing.
  mjtNum* qpos = data_->qpos + model_->jnt_qposadr[model_->body_jntadr[body]];
  qpos[0] = 0;
  qpos[1] = 0;
  qpos[2] = -100.0 - double(i);
  mjtNum* qvel = data_->qvel + model_->jnt_dofadr[model_->body_jntadr[body]];
  for (int k = 0; k < 6; ++k) qvel[k] = 0;
  mj_forward(model_, data_);
}

}  // namespace graspdb::sim::detail
