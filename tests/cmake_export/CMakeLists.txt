# A consumer of the installed graspdb package, as a robot project would be.
cmake_minimum_required(VERSION 3.25)
project(graspdb_consumer LANGUAGES CXX)

set(INPUTS "" CACHE PATH "Folder with dumbbell.stl and parallel_jaw.json")
set(CONSUMER_SAMPLES 20000 CACHE STRING "Surface samples passed to graspc")

find_package(graspdb 0.2 REQUIRED)

graspdb_add_model(dumbbell MODEL ${INPUTS}/dumbbell.stl GRIPPER ${INPUTS}/parallel_jaw.json
                  OPTIONS --samples ${CONSUMER_SAMPLES})

add_executable(robot_app main.cc)
# The runtime a robot links, and io for the PCD file this app reads.
target_link_libraries(robot_app PRIVATE graspdb::runtime graspdb::io)
target_compile_features(robot_app PRIVATE cxx_std_17)
get_target_property(artifact dumbbell GRASPDB_ARTIFACT)
target_compile_definitions(robot_app PRIVATE ARTIFACT="${artifact}")
add_dependencies(robot_app dumbbell)
