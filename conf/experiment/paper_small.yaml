# @package _global_
# The paper's protocol at a few seeds: a quick look at every task and method (the sample report
# under examples/sample_report is made from it).
#   cogexplore -m +experiment=paper_small && cogexplore report sweeps/paper_small
defaults:
  - paper
hydra:
  sweep:
    dir: sweeps/paper_small
  sweeper:
    params:
      seed: range(2)
