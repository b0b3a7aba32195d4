# learn/people: people in the loop. The run's SQLite database, the labeling and study pages'
# web server (cpp-httplib), the human rater, the human studies' design and export, and the one
# rater factory (simulated, external, human).
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
add_library(stylecost_people label_db.cc label_server.cc http_util.cc human_rater.cc human_study.cc online_study.cc study_api.cc
  rater_factory.cc)
target_link_libraries(stylecost_people PUBLIC stylecost_learn PRIVATE stylecost_sim
  PkgConfig::SQLITE3 PkgConfig::HTTPLIB Threads::Threads)
target_compile_definitions(stylecost_people PRIVATE STYLECOST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
