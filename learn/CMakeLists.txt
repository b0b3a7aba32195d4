# learn: style costs learned from pairwise preferences (Bradley-Terry), exploration queries,
# raters (simulated, external programs) and the learning loop. No SQLite, no HTTP: people in the
# loop are learn/people, the experiment runner is learn/runner.
# Cost kinds (kinds/) and query strategies (strategies/) are one file each plus a registry line
# (cost_kind.cc, query_strategy.cc).
add_library(stylecost_learn cost_kind.cc kinds/featurized.cc kinds/neural.cc kinds/trajectory.cc
                            query_strategy.cc strategies/random.cc
                            strategies/information_gain.cc strategies/disagreement.cc
                            style_cost.cc styles.cc train_config.cc linear_rater.cc
                            preferences.cc posterior.cc queries.cc query_selection.cc raters.cc
                            training_scenes.cc query_pool.cc label_log.cc trainer.cc pretrain.cc)
target_link_libraries(stylecost_learn PUBLIC stylecost_tasks stylecost_planning)

add_subdirectory(people)
add_subdirectory(runner)
