# learn: style costs learned from pairwise preferences (Bradley-Terry), exploration queries,
# raters (simulated and external programs), the learning loop, and the experiment runner with
# its simulated studies.
add_library(stylecost_learn style_cost.cc preferences.cc queries.cc raters.cc trainer.cc
  experiment_config.cc experiment.cc study.cc)
target_link_libraries(stylecost_learn PUBLIC stylecost_tasks)
target_compile_definitions(stylecost_learn PRIVATE
  STYLECOST_SOURCE_DIR="${PROJECT_SOURCE_DIR}" STYLECOST_VERSION="${PROJECT_VERSION}")
