// Why an object has no feasible grasp (issue 14): for each of its
// candidates, the stage that removed it and, where a collision did, which
// body (the palm, a finger, an arm link, the held object) met what (the
// box's floor or a wall, the table, a solid obstacle, the other arm, a
// recognised neighbour, scan points no recognised object explains, unseen
// space, the target itself, the arm's own links). It re-runs each stage's
// test on the removed candidate and names what the test met; it never
// changes what Pick decided.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "graspdb/grasping/pick.h"

namespace graspdb::grasping {

// What a body met. The height map's cells are told apart by what raised
// them: a recognised neighbour's points, other measured points, or only
// the fill of a cell no point fell in (HeightMapOptions::fill_unknown).
enum class Blocker {
  kFromBelow,       // approach more than max_approach_angle from straight down
  kFloor,           // the box's floor
  kWall,            // one of the box's walls
  kTable,           // the table top
  kObstacle,        // a solid of PickWorld::obstacles_W (a placed object, a fixture)
  kOtherArm,        // the other arm, at its start
  kNeighbour,       // a recognised neighbour: its exact shape, or (without exact neighbours) its points in the map
  kBelowNeighbour,  // height map: the unseen space below a recognised neighbour (exact neighbours)
  kUnexplained,     // height map: measured points no recognised object explains
  kUnseen,          // height map: only unseen space (no point fell in those cells)
  kTarget,          // the object to be grasped (the palm, or a link)
  kSelf,            // two of the arm's own bodies
  kNoIk,            // no IK solution within the joint limits at all
  kPlanning,        // a planned segment failed (CandidateDiagnosis::detail says which)
};
inline constexpr const char* kBlockerNames[] = {"from below",
                                                "floor",
                                                "wall",
                                                "table",
                                                "obstacle",
                                                "other arm",
                                                "neighbour",
                                                "below a neighbour",
                                                "unexplained points",
                                                "unseen space",
                                                "the object",
                                                "the arm itself",
                                                "no IK",
                                                "planning"};
inline const char* BlockerToString(Blocker b) { return EnumName(kBlockerNames, b); }

struct BlockerContact {
  std::string body;  // the robot body: "gripper_palm", "gripper_finger_left", "iiwa_link_5", "held_object", ...
  Blocker blocker = Blocker::kFromBelow;
};

struct CandidateDiagnosis {
  std::size_t candidate = 0;  // index into PickResult::all_candidates
  // false: no stage removed it; planning stopped (max_planned) before it.
  bool evaluated = true;
  PickStage stage = PickStage::kFromBelow;
  // Where the test failed: "grasp" or "pre-grasp" (height map and IK),
  // the segment's message (planning), or empty.
  std::string detail;
  std::vector<BlockerContact> contacts;  // every body that met something (empty: from below, no IK, planning)
};

struct ObjectDiagnosis {
  std::size_t object = 0;  // index into the recognition's objects
  std::string model;
  bool feasible = false;                       // a candidate of it survived every stage
  std::vector<CandidateDiagnosis> candidates;  // all its candidates, in rank order
  // The first-ranked candidate that did not approach from below (or the
  // first of all): the one the report shows with its first contact.
  int best = -1;  // index into `candidates`
};

struct PickDiagnosis {
  std::vector<ObjectDiagnosis> objects;
};

// Diagnoses every object of `result` whose candidates were all removed
// (objects Pick never evaluated are left out). `request` is the one that
// made `result`, with its recognition set (a pick that recognised itself:
// set request.recognition = &result.recognition).
PickDiagnosis DiagnosePick(const PickRequest& request, const PickResult& result);

// Blockers counted over many diagnosed objects, per model: one row per
// (stage, body, blocker); a candidate touching with two bodies counts in
// both rows, once in its stage's total.
struct BlockerTally {
  struct Counts {
    int objects = 0, candidates = 0;
    std::map<std::string, int> rows;       // "height map | gripper_palm | wall" -> candidates
    std::map<std::string, int> stages;     // "height map" -> candidates (each once)
    std::map<std::string, int> best_rows;  // the objects' best candidates' first contacts
  };
  std::map<std::string, Counts> models;  // by model; "all" sums them
  void Add(const PickDiagnosis& diagnosis);
  // The table: per row the candidates (and share of the diagnosed objects'
  // candidates) for each model and all, and the objects whose best
  // candidate it stopped; each stage's total row first.
  std::vector<std::string> Columns() const;
  std::vector<std::vector<std::string>> Rows() const;
  std::string Markdown() const;
};

// A candidate's stage as the table labels it ("height map and box, at the
// grasp"), and the row one of its contacts counts in ("stage | body | what").
std::string StageLabel(const CandidateDiagnosis& d);
std::string BlockerRow(const CandidateDiagnosis& d, const BlockerContact& c);

}  // namespace graspdb::grasping
