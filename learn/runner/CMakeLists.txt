# learn/runner: the experiment runner behind `stylecost run`. From the bottom: the configuration
# (experiment_config), the run directory and manifest, the scenes, the job pool, the held-out
# pool, the learning jobs, the evaluation, the simulated studies and their statistics, the data
# files, and the orchestrator (experiment.cc) that only sequences them.
add_library(stylecost_runner config_io.cc experiment_config.cc online_config.cc run_dir.cc manifest.cc scenes.cc job_pool.cc
  server_process.cc heldout_pool.cc learning_jobs.cc evaluation.cc simulated_study.cc
  study_stats.cc anova.cc report.cc experiment.cc sweep.cc sweep_manifest.cc sweep_report.cc)
target_link_libraries(stylecost_runner PUBLIC stylecost_people stylecost_learn
  PRIVATE mujoco::mujoco)
target_compile_definitions(stylecost_runner PRIVATE
  STYLECOST_SOURCE_DIR="${PROJECT_SOURCE_DIR}" STYLECOST_VERSION="${PROJECT_VERSION}")
