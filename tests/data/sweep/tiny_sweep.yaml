# 2 seeds x 2 label budgets of tiny.yaml: 4 points.
base: tiny.yaml
name_pattern: "tiny-s{seed}-l{styles[0].labels}"
grid:
  seed: [1, 2]
  styles[0].labels: [4, 8]
