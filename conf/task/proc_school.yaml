# A generated school (procedural:school:<scene_seed>; see the sim's SCENES.md). The start is chosen
# by the simulator, reproducibly, with the target out of view. Every generated school has a fire
# extinguisher, whatever the seed (GUARANTEED["school"] in cogexplore/plugins/env/sim/procedural.py).
#   cogexplore task=proc_school task.scene_seed=3
name: proc_school${.scene_seed}
scene: procedural:school:${.scene_seed}
scene_seed: 0
query: find the fire extinguisher
target: fire extinguisher
labels: [fire extinguisher, red bin, exit sign, fire alarm]
success_radius_m: 1.0
