# A generated office floor (procedural:office:<scene_seed>; see the sim's SCENES.md). The start is
# chosen by the simulator, reproducibly, with the target out of view. Every generated office has a
# microwave, whatever the seed (GUARANTEED["office"] in cogexplore/plugins/env/sim/procedural.py).
#   cogexplore task=proc_office task.scene_seed=3
name: proc_office${.scene_seed}
scene: procedural:office:${.scene_seed}
scene_seed: 0
query: find the microwave
target: microwave
labels: [microwave, refrigerator, printer]
success_radius_m: 1.0
