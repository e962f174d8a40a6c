# Top-level configuration of one exploration episode. Every slot is a config group; pick a plugin
# with `<slot>=<name>` on the command line and override its settings with `<slot>.<key>=value`.
defaults:
  - env: sim
  - task: fe1
  - mapper: voxel
  # lattice: the tile lattice the CE list was built on so far; candidates=gbplanner is GBPlanner's
  # own random graph (issue 14), not yet the default: it costs ~26-35x the lattice per decision
  # (benchmarks/bench_candidates.py) and its under-floor volumetric gain is still open.
  - candidates: lattice
  - detector: sim
  - describer: sim_vqa
  - selector: semantic
  - memory: window
  - llm: none
  - _self_

# Episode seed: every random draw (sensor noise, detector noise, random selector) derives from it.
seed: 0
# Mission time limit in simulated seconds (the paper's 45 minutes).
time_limit_s: 2700
# Charge the wall-clock latency of model calls (selection, scene description, label generation,
# memory compression) to the mission clock, as the paper's real-time simulator did. auto: charged
# whenever the run uses a model (an llm is configured), not otherwise; true/false force it.
charge_llm_latency: auto

loop:
  # Hard cap on selector calls per episode.
  max_decisions: 300
  # Observe, map and detect every this many metres of motion.
  sense_every_m: 1.0
  # A target detection at least this confident interrupts the motion and heads for it.
  interrupt_confidence: 0.5
  # Re-select after driving this far towards one waypoint (0 = drive to the waypoint).
  max_leg_m: 0.0
  # Describe the scene every N decisions (the paper: every decision).
  describe_every: 1
  # Seconds charged for one decision's on-board computation (planning, perception).
  decision_overhead_s: 0.0

prompts:
  # Directories searched first for prompt templates (a user's own prompts).
  dirs: []

results:
  # Episode store: one record per finished episode, keyed by a hash of its resolved config; a rerun
  # skips finished episodes. null = the sweep directory in multirun mode, no store for a single run.
  store: null
  # Skip episodes whose record is already in the store.
  skip_finished: true

output:
  # Write a bird's-eye PNG of the trajectory (when the environment can render one).
  topdown_png: true
  # Keep the full prompt text of each decision in decisions.jsonl.
  save_prompts: true
  # Record the episode for the Rerun viewer as episode.rrd (map, candidates, tracks, camera images
  # and the reasoning on one timeline; open it with `cogexplore view RUN_DIR`). Needs the extra viz.
  rerun: false

hydra:
  callbacks:
    sweep_progress:
      _target_: cogexplore.core.progress.SweepProgress
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_${task.name}_${selector.name}
  sweep:
    dir: multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${hydra.job.num}_${task.name}_${selector.name}_seed${seed}
