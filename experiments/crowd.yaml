# The paper's studies as a crowd runs them online (issue 28): experiments/paper.yaml's design with
# the online section a Prolific study would use, and a simulated crowd in which a fifth of the
# participants answer at random and a twentieth answer attentively but miss the checks'
# instructions. The catch trials catch about half of the former (and some of the latter);
# report.html's "Simulated crowd" section shows what the exclusions did (the tests and the ANOVA
# with everyone and with the included participants). Serve the same pages to people with
#   stylecost run experiments/crowd.yaml --video study
#   stylecost study out/runs/crowd --public-url https://YOUR.HOST   (tools/deploy/ for the proxy)
name: crowd
seed: 1
tasks:
  - task: carry
  - task: place
  - task: handover
styles:
  - name: happy
    labels: 16
    features: [radius, height, orientation]
  - name: sad
    labels: 16
    features: [radius, height, orientation]
  - name: hesitant
    labels: 15
    features: [radius, height, orientation, velocity]
costs: [featurized, neural, ssd]
batch: 4
lambda: 1.0
T: 10
duration: 3.0
rater: {kind: simulated, beta: 5, lapse: 0.05}
neural: {hidden: [42, 21], outputs: 21, dropout: 0.1, rotations: 2}
video: off
evaluation:
  heldout_pairs: 60
  study1_participants: 75      # 60 after the exclusions, as the paper had
  study2_participants: 38
  participants: {beta: [1, 8], lapse: 0.05, bias_sd: 0.5, random_fraction: 0.2, check_fail_fraction: 0.05}
online:
  platform: prolific
  completion_code: REPLACE-ME   # Prolific: Study > Completion paths
  screenout_code: REPLACE-ME-TOO
  comprehension:
    - question: "What will you judge on each page?"
      choices: ["The robot's colour", "How the robot's motion looks", "How fast the video loads"]
      answer: 1
  catch_trials:
    - {kind: identical}
    - {kind: instructed, style: happy, cost: featurized, choose: 2}
    - {kind: identical, style: sad, cost: neural}
  exclude_after_failed: 2
  repeats: 2
