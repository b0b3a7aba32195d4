# Four points; the second's rater is a program that exits at once, so it fails when it runs
# (the file itself is valid) and the other three must still complete.
base: tiny.yaml
list:
  - {seed: 1}
  - {seed: 2, rater.kind: external, rater.command: "exit 5"}
  - {seed: 3}
  - {seed: 4}
