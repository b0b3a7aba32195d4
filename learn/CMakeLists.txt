# learn: style costs learned from pairwise preferences (Bradley-Terry), exploration queries,
# raters (simulated, external programs) and the learning loop. No SQLite, no HTTP: people in the
# loop are learn/people, the experiment runner is learn/runner.
add_library(stylecost_learn style_cost.cc linear_rater.cc preferences.cc posterior.cc queries.cc
                            query_selection.cc
                            raters.cc trainer.cc)
target_link_libraries(stylecost_learn PUBLIC stylecost_tasks stylecost_planning)

add_subdirectory(people)
add_subdirectory(runner)
