# Two points of tiny.yaml with 24 labels (6 batches), long enough to be killed mid-run.
base: tiny.yaml
grid:
  seed: [1, 2]
  styles[0].labels: [24]
