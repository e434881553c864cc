# graspdb's test suite. Labels: `core` (unit tests of the libraries),
# `grasping` (the pick end to end), `tools` (command-line behaviour): these
# three run under ASan/UBSan in CI; `integration` (databases freshness, the
# installed package, layering, fuzzing), `concurrency` (also under TSan),
# `determinism` (OMPL to the end, the tools' output files: results, too slow
# under ASan) and `costly` run in the main build.
find_package(GTest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
include(GoogleTest)

set(GRASPDB_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Third-party test data (depth scans, meshes, robots); see ../shared/data/README.md")
if(EXISTS "${GRASPDB_SHARED_DATA}/README.md")
  set(have_shared_data ON)
else()
  set(have_shared_data OFF)
  message(WARNING "GRASPDB_SHARED_DATA=${GRASPDB_SHARED_DATA} does not exist: the tests on real "
                  "third-party data are not registered")
endif()

# graspdb_add_test(<name> SOURCES ... LIBRARIES ... LABELS ... [INCLUDES ...])
# A test executable whose cases ctest runs one by one. With
# GRASPDB_BUILD_UNIT_TESTS off, the `core` ones are not built (scripts/test.sh
# builds and runs them once, under the sanitizers, instead of twice).
function(graspdb_add_test name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "SOURCES;LIBRARIES;LABELS;INCLUDES")
  if("core" IN_LIST ARG_LABELS AND NOT GRASPDB_BUILD_UNIT_TESTS)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES} GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${ARG_INCLUDES})
  target_compile_definitions(${name} PRIVATE
    GRASPDB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GRASPDB_BINARY_DIR="${PROJECT_BINARY_DIR}"
    GRASPDB_SHARED_DATA="${GRASPDB_SHARED_DATA}")
  if(have_shared_data)
    target_compile_definitions(${name} PRIVATE GRASPDB_HAVE_SHARED_DATA=1)
  endif()
  graspdb_target_defaults(${name})
  if(GRASPDB_SANITIZE OR GRASPDB_SANITIZE_THREAD)
    # The test code itself at -O0 under the sanitizers: it compiles a third
    # faster, and the libraries it drives keep the build type's optimisation.
    target_compile_options(${name} PRIVATE -O0)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

# graspdb_discovered_test_properties(<name> TESTS ... [LABELS ...]
#                                    [PROPERTIES ...]): properties of cases
# gtest_discover_tests finds at test time (its include file comes first, so
# the cases exist when this one runs).
function(graspdb_discovered_test_properties name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "TESTS;LABELS;PROPERTIES")
  if(NOT TARGET ${name})
    return()
  endif()
  list(JOIN ARG_TESTS " " tests)
  # One file per call (a target may have several sets of cases).
  string(MD5 which "${tests}")
  set(file ${CMAKE_CURRENT_BINARY_DIR}/${name}_${which}_properties.cmake)
  set(text "")
  if(ARG_PROPERTIES)
    list(JOIN ARG_PROPERTIES " " properties)
    string(APPEND text "set_tests_properties(${tests} PROPERTIES ${properties})\n")
  endif()
  if(ARG_LABELS)
    # Bracket-quoted: the list's semicolons must reach ctest as one value.
    string(APPEND text "set_tests_properties(${tests} PROPERTIES LABELS [==[${ARG_LABELS}]==])\n")
  endif()
  file(WRITE ${file} "${text}")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${file})
endfunction()

graspdb_add_test(schema_test
  SOURCES schema/checksum_test.cc schema/format_test.cc schema/dump_test.cc schema/conformance_test.cc
          schema/file_format_test.cc schema/test_artifacts.cc
  LIBRARIES graspdb::schema
  LABELS core)

add_executable(make_conformance_corpus conformance/make_corpus.cc schema/test_artifacts.cc)
target_link_libraries(make_conformance_corpus PRIVATE graspdb::schema)
target_include_directories(make_conformance_corpus PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
graspdb_target_defaults(make_conformance_corpus)

if(NOT GRASPDB_SCHEMA_ONLY)
  graspdb_add_test(primitives_test
    SOURCES primitives/primitive_fit_test.cc primitives/primitive_detection_test.cc
            primitives/primitive_graph_test.cc primitives/parallel_test.cc
    LIBRARIES graspdb::primitives
    LABELS core)

  graspdb_add_test(compiler_test
    SOURCES compiler/mesh_test.cc compiler/gripper_test.cc compiler/compile_test.cc compiler/distance_grid_test.cc
            compiler/symmetry_grasps_test.cc compiler/test_meshes.cc
    LIBRARIES graspdb::compiler
    LABELS core
    INCLUDES ${PROJECT_SOURCE_DIR}/models)

  # Height map, robot model, IK and collision: no simulator needed.
  graspdb_add_test(grasping_test
    SOURCES grasping/height_map_test.cc grasping/robot_model_test.cc grasping/reach_planning_test.cc grasping/trajectory_test.cc
            grasping/collision_world_test.cc
    LIBRARIES graspdb::grasping
    LABELS core)

  # Scan files against headers that lie about their data. The test writes
  # its clouds with PCL's own writer, so it links PCL io itself.
  find_package(PCL 1.10 REQUIRED COMPONENTS common io)
  graspdb_add_test(io_test
    SOURCES io/pcd_file_test.cc io/joint_limits_file_test.cc
    LIBRARIES graspdb::io ${PCL_LIBRARIES}
    LABELS core)
  if(TARGET io_test)
    target_include_directories(io_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  endif()

  # Recognition's parts: loading, preprocessing, matching (white box, so the
  # private headers are visible).
  graspdb_add_test(recognition_test
    SOURCES recognition/database_test.cc recognition/preprocess_test.cc recognition/matching_test.cc
    LIBRARIES graspdb::recognition
    LABELS core
    INCLUDES ${PROJECT_SOURCE_DIR}/recognition/src)

  if(GRASPDB_BUILD_SIM)
    # Recognition end to end: simulated scans (graspdb::sim) of the shipped
    # artifacts, scored with the benchmark's own symmetric ADD; the camera's
    # pose corrected from the box.
    graspdb_add_test(recognition_scene_test
      SOURCES recognition/recognition_test.cc recognition/camera_correction_test.cc
      LIBRARIES graspdb::recognition graspdb::sim
      LABELS core
      INCLUDES ${PROJECT_SOURCE_DIR}/bench)
    # The time-optimal trajectory over 300 random paths (2.5 s here), in the
    # main build.
    graspdb_add_test(trajectory_property_test
      SOURCES grasping/trajectory_property_test.cc
      LIBRARIES graspdb::grasping
      LABELS costly)
    # Models the parameters were not tuned on (models/test_objects/),
    # compiled in the test; 20 piles recognised twice (15 s), so in the main
    # build (costly), not under ASan.
    graspdb_add_test(untuned_models_test
      SOURCES recognition/untuned_models_test.cc
      LIBRARIES graspdb::recognition graspdb::sim graspdb::compiler
      LABELS costly
      INCLUDES ${PROJECT_SOURCE_DIR}/bench)

    # Under ASan in CI (scripts/test.sh). Its "bad free" inside OMPL's random
    # projection came from Eigen allocating differently under ASan than in
    # Debian's OMPL (cmake/GraspdbBuildFlags.cmake, EIGEN_MALLOC_ALREADY_ALIGNED).
    graspdb_add_test(pick_test
      SOURCES grasping/pick_test.cc grasping/planner_test.cc sim/pick_execution_test.cc sim/push_test.cc
      LIBRARIES graspdb::runtime graspdb::io graspdb::sim
      LABELS grasping)
    # The determinism tests plan with OMPL to the end (no straight moves, no
    # simplification): 0.2-0.9 s each, but 30-50 s under ASan, so CI runs
    # them in the main build and the rest of pick_test under ASan.
    graspdb_discovered_test_properties(pick_test
      TESTS ReachPlannerTest.APlanDependsOnItsSeedAndNotOnWhatWasPlannedBefore
            ReachPlannerTest.AFreshProcessPlansTheSameAsOneThatPlannedBefore
            PickTest.TwoOrdersOfTheSameRequestsGiveTheSamePlans
      LABELS grasping determinism)
    # Whole clearing runs and exact-contact sweeps: 37-46 s each under ASan
    # for code the other pick tests run there too; at full speed in stage 1.
    graspdb_discovered_test_properties(pick_test
      TESTS PickTest.TheIndependentCheckCannotBeSteppedOver
            PickTest.ObjectsPutDownOnTheTableAreObstaclesOfTheNextPicks
      LABELS grasping costly)
    # The diagnosis of a whole pile of ten (every object picked alone and
    # diagnosed): 2 s, about 40 s under ASan; DiagnosePick runs under ASan
    # in PickDiagnosisTest.ANeighbourNotRecognisedBecomesUnexplainedPoints.
    graspdb_discovered_test_properties(pick_test
      TESTS PickDiagnosisTest.EveryRemovedCandidateHasAStageAndItsCollisionsAContact
      LABELS grasping costly)
    # The costliest of the rest under ASan (12-36 s each there, with the
    # tilted side grasps' larger libraries). What they run, the pick tests
    # left under ASan run too (the second arm, an arm out of reach, the
    # planning scene, a whole plan); stage 1 runs them at full speed.
    graspdb_discovered_test_properties(pick_test
      TESTS PickTest.TheOtherArmAtItsJointsIsAnObstacle
            PickWorldTest.AWorldFilesObstaclesAreInThePlanningScene
            PickTest.NoFeasibleGraspIsAnOutcomeWithAReason
            PickTest.TooManyCandidatesAreRefusedBeforeAnyIsBuilt
            PickTest.TheSameInputsGiveTheSamePlan
            PickTest.ABackedOffSideGraspStillClosesAcrossTheCansWidestLine
            PickTest.PlansAPickThatTheIndependentCheckConfirms
            PickTest.AGraspThatMeetsAnUnrecognisedObjectIsRejectedByItsPoints
      LABELS grasping costly)
    # Two pushes executed in physics on a settled pile; the refusals (which
    # plan a push too) stay under ASan. With the arm simulated, a pick and
    # a push planned and executed (1 s each here); the arm's servo and link
    # contacts run under ASan in SimulatedArmTest.ALinkDrivenIntoTheBox...
    graspdb_discovered_test_properties(pick_test
      TESTS PushTest.APlannedPushPassesTheCheckAndSlidesTheObjectUnderTheForceLimit
            PushTest.TheStrokeStopsWhereTheContactForceReachesItsLimit
            PushTest.WithTheArmSimulatedThePushSlidesTheObjectUnderTheForceLimit
            SimulatedArmTest.TheArmFollowsThePlanAndItsGripperCarriesTheObjectOut
      LABELS grasping costly)
    # The put-down at a further place plans two failing and one whole pick
    # (22 s under ASan); detect-and-pick and the jaws closing on nothing (14
    # and 21 s there). Their retreat, recognition and execution in physics
    # run under ASan in the other pick tests; stage 1 runs them at full speed
    # (cold CI 25 min 12 s with them under ASan).
    # A thread-count determinism test (14.6 s under ASan; the TSan stage runs
    # concurrent picks), fingers too weak to hold (11.8 s; execution in
    # physics runs under ASan in ThePlannedGraspLifts...) and a can rolled
    # off a wall (12.4 s; the push's planning and refusals stay under ASan):
    # stage 1 runs them at full speed (cold CI 25 min 45 s with them under
    # ASan).
    graspdb_discovered_test_properties(pick_test
      TESTS PickTest.TheSameInputsGiveTheSamePlanWhateverTheThreadCount
      LABELS grasping determinism)
    graspdb_discovered_test_properties(pick_test
      TESTS PickExecutionTest.FingersTooWeakToHoldTheObjectFailTheGrasp
            PushTest.ACanAlongAWallIsRolledFreeAndThenHasAGrasp
      LABELS grasping costly)
    graspdb_discovered_test_properties(pick_test
      TESTS PickTest.AnObjectGoesDownAtTheNextPlaceWhenTheFirstIsBlocked
            PickTest.DetectsAndPicksInOneCall
            PickExecutionTest.JawsThatCloseOnNothingAreNotConfirmedAndBackOut
      LABELS grasping costly)

    graspdb_add_test(sim_test
      SOURCES sim/sim_test.cc compiler/test_meshes.cc
      LIBRARIES graspdb::sim
      LABELS core)
  endif()

  if(GRASPDB_BUILD_REPORT)
    graspdb_add_test(report_test
      SOURCES report/report_test.cc
      LIBRARIES graspdb::report
      LABELS core)
  endif()

  # Whole picks on 8 threads sharing one database, equal to the same picks on
  # one thread (also under ThreadSanitizer: scripts/test.sh). Its scenes are
  # written by graspsim: this build's, or GRASPDB_SCENE_TOOL (the TSan build
  # has no simulator and uses the main build's).
  set(GRASPDB_SCENE_TOOL "" CACHE FILEPATH "graspsim for the concurrency test's scenes (empty: this build's)")
  set(scene_tool "${GRASPDB_SCENE_TOOL}")
  if(NOT scene_tool AND TARGET graspsim)
    set(scene_tool $<TARGET_FILE:graspsim>)
  endif()
  if(scene_tool)
    set(scenes ${CMAKE_CURRENT_BINARY_DIR}/concurrency_scenes)
    add_test(NAME concurrency_scenes COMMAND bash -c
      "rm -rf '${scenes}' && mkdir -p '${scenes}' && for s in 4 5 6 7; do '${scene_tool}' scene --objects pipe_tee:3 --seed $s -o '${scenes}'/$s >/dev/null || exit 1; done")
    set_tests_properties(concurrency_scenes PROPERTIES FIXTURES_SETUP concurrency_scenes LABELS concurrency)
    graspdb_add_test(concurrency_test
      SOURCES concurrency/concurrent_picks_test.cc
      LIBRARIES graspdb::runtime graspdb::io
      LABELS concurrency
      INCLUDES ${PROJECT_SOURCE_DIR}/bench)
    graspdb_discovered_test_properties(concurrency_test
      TESTS ConcurrentPicksTest.EightThreadsOfTenPicksGiveTheSingleThreadedResults
      PROPERTIES FIXTURES_REQUIRED concurrency_scenes ENVIRONMENT GRASPDB_SCENES_DIR=${scenes} COST 20)
  endif()

  if(GRASPDB_BUILD_APPS AND GRASPDB_BUILD_SIM AND GRASPDB_BUILD_REPORT)
    add_subdirectory(tools)
  endif()
  add_subdirectory(integration)
endif()
add_subdirectory(fuzz)
