# @package _global_
# The paper's protocol at three seeds and three methods: a quick look at every task (the sample
# report under examples/sample_report is made from it):
#   cogexplore -m +experiment=paper_small hydra/launcher=local_parallel
#   cogexplore report sweeps/paper_small --out examples/sample_report --max-replays 6
defaults:
  - paper
hydra:
  sweep:
    dir: sweeps/paper_small
  sweeper:
    params:
      selector: vefep,frontier_utility,oracle
      seed: range(3)
