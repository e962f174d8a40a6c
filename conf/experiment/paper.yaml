# @package _global_
# The paper's protocol (CogExplore, Table 1 and the box-plot figure) with the offline methods:
# 7 tasks in 3 scenes, 15 trials per task and method, 45 simulated minutes per run.
#   cogexplore -m +experiment=paper                      # offline methods (no API key)
#   cogexplore -m +experiment=paper selector=llm llm=gpt35   # CE with a model from the llm group
#   cogexplore report sweeps/paper
# The oracle selector gives the A* direct-path reference; VEFEP is the paper's baseline;
# frontier_utility, nearest_frontier and semantic are our extra baselines.
time_limit_s: 2700
hydra:
  sweep:
    dir: sweeps/paper
    subdir: ${task.name}/${selector.name}/seed${seed}
  sweeper:
    params:
      task: fe1,fe2,fe3,office_chair,coffee_table,whiteboard_eraser,bookshelf
      selector: vefep,frontier_utility,nearest_frontier,semantic,oracle
      seed: range(15)
