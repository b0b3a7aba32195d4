# Random against information-gain queries for the featurized costs of paper.yaml, at three label
# budgets, over 5 seeds: 2 x 5 x 3 = 30 points (the neural cost is left out to keep it short).
# (Keys with brackets are quoted inside {...}.) The learning curves of sweep-report then compare the strategies at every budget.
base: ../paper.yaml
name_pattern: "{queries.strategy}-l{styles[0].labels}-s{seed}"
grid:
  costs: [[featurized, ssd]]
  queries.strategy: [random, information_gain]
  seed: [1, 2, 3, 4, 5]
list:
  - {"styles[0].labels": 8, "styles[1].labels": 8, "styles[2].labels": 8}
  - {"styles[0].labels": 16, "styles[1].labels": 16, "styles[2].labels": 16}
  - {"styles[0].labels": 32, "styles[1].labels": 32, "styles[2].labels": 32}
