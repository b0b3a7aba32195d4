# learn: style costs learned from pairwise preferences (Bradley-Terry), exploration queries,
# raters (simulated and external programs) and the learning loop.
add_library(stylecost_learn style_cost.cc preferences.cc queries.cc raters.cc trainer.cc)
target_link_libraries(stylecost_learn PUBLIC stylecost_tasks)
