# core/collision: distances in a collision world (FCL, with exact lower bounds that skip far
# pairs) and inverse kinematics to collision-free configurations.
add_library(stylecost_collision collision.cc ik.cc safe_pairs.cc segment_distance.cc support.cc)
target_link_libraries(stylecost_collision PUBLIC stylecost_core PRIVATE fcl)
