# experiments/paper.yaml over 5 seeds: the distribution of the paper's results over the labelers'
# noise, the queries and the simulated participants. Run it here or on a Slurm cluster:
#   stylecost sweep experiments/sweeps/paper_seeds.yaml -o out/sweeps/paper_seeds --local
#   stylecost sweep experiments/sweeps/paper_seeds.yaml -o out/sweeps/paper_seeds --slurm --submit
base: ../paper.yaml
name_pattern: "paper-seed{seed}"
grid:
  seed: [1, 2, 3, 4, 5]
