# @package _global_
# Beyond the three hand-built scenes: procedurally generated offices, schools and homes, ten scenes
# of each (task.scene_seed), the start chosen by the simulator with the target out of view.
#   cogexplore -m +experiment=procedural && cogexplore report sweeps/procedural
time_limit_s: 2700
hydra:
  sweep:
    dir: sweeps/procedural
    subdir: ${task.name}/${selector.name}/seed${seed}
  sweeper:
    params:
      task: proc_office,proc_school,proc_home
      task.scene_seed: range(10)
      selector: vefep,frontier_utility,semantic,oracle
