# A generated home (procedural:home:<scene_seed>; see the sim's SCENES.md). The start is chosen by
# the simulator, reproducibly, with the target out of view. Every generated home has a sofa,
# whatever the seed (GUARANTEED["home"] in cogexplore/plugins/env/sim/procedural.py).
#   cogexplore task=proc_home task.scene_seed=3
name: proc_home${.scene_seed}
scene: procedural:home:${.scene_seed}
scene_seed: 0
query: find the sofa
target: sofa
labels: [sofa, armchair, bench]
success_radius_m: 1.0
