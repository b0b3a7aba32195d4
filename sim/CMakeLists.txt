# sim: MuJoCo. Loads models, builds core's kinematic and collision descriptions from them,
# checks paths with MuJoCo's own collision detection, executes trajectories with PD tracking,
# renders through OSMesa and encodes video with FFmpeg's libraries.
add_library(stylecost_sim mujoco_model.cc mesh_hull.cc scene_compose.cc executor.cc tracking.cc render.cc video.cc)
target_link_libraries(stylecost_sim PUBLIC stylecost_core
  PRIVATE mujoco::mujoco tinyxml2::tinyxml2 PkgConfig::OSMESA PkgConfig::FFMPEG PkgConfig::PNG Threads::Threads)
