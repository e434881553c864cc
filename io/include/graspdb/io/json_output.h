// The JSON files graspdb's tools write: recognition results, scene
// primitives and picks (docs/FILES.md, schemas in docs/schemas/). Each starts
// with "format": "graspdb.<kind>/<major>.<minor>" (the versioning rule is in
// docs/FILES.md), names the frames its poses are in, and gives every time in
// seconds in a field named *_s. Poses are 4x4 row-major arrays.
#pragma once

#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "graspdb/grasping/pick.h"
#include "graspdb/recognition/recognition.h"
#include "graspdb/schema/file_format.h"

namespace graspdb::io {

inline const schema::FileFormat kRecognitionFormat{"recognition", 1, 0};
inline const schema::FileFormat kPrimitivesFormat{"primitives", 1, 0};
// pick 1.1: each segment's motion as samples (t, q, qd, qdd) and its
// blends' max_deviation (docs/FILES.md, history).
inline const schema::FileFormat kPickFormat{"pick", 1, 1};

// The meaning of each named frame (a pose X_AB is frame B in frame A), for
// a file's "frames": W world, C camera, O object, G gripper TCP, Pre the TCP
// at the pre-grasp.
std::vector<std::pair<std::string, std::string>> FrameDescriptions(std::initializer_list<const char*> frames);

// `grasprt detect`'s result.json: the objects by rank (X_WO in the world
// frame W), the background's size and each step's time.
std::string RecognitionJson(const recognition::RecognitionResult& result);

// `grasprt primitives`' prims.json: the scene primitives in W, their support
// as indices into the scan.
std::string PrimitivesJson(const recognition::PrimitivesResult& result);

// `grasprt pick`'s pick.json: status and message, the object and the grasp
// (in W), the segments and gripper commands on one clock, the candidates
// each stage removed and the time of each stage. `recognition` holds the
// objects the pick chose from; `total_s` is the whole call's time.
struct PickJsonInput {
  const grasping::PickResult* pick = nullptr;
  const recognition::RecognitionResult* recognition = nullptr;
  std::vector<std::string> joint_names;
  grasping::PlannerKind planner = grasping::PlannerKind::kLbkpiece;
  double sample_period = 0.01;  // s: the samples' period (TimingOptions::sample_period)
  double total_s = 0;
};
std::string PickJson(const PickJsonInput& input);

}  // namespace graspdb::io
