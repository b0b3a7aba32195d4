# learn: style costs learned from pairwise preferences (Bradley-Terry), exploration queries,
# raters (simulated, external programs, people on the labeling page), the learning loop, the
# experiment runner with its simulated studies, and the web server for labels and user studies
# (cpp-httplib, SQLite).
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_library(stylecost_learn style_cost.cc preferences.cc queries.cc raters.cc trainer.cc
  experiment_config.cc experiment.cc study.cc label_db.cc human_rater.cc human_study.cc
  label_server.cc)
target_link_libraries(stylecost_learn PUBLIC stylecost_tasks PRIVATE PkgConfig::SQLITE3
  PkgConfig::HTTPLIB Threads::Threads)
target_compile_definitions(stylecost_learn PRIVATE
  STYLECOST_SOURCE_DIR="${PROJECT_SOURCE_DIR}" STYLECOST_VERSION="${PROJECT_VERSION}")
