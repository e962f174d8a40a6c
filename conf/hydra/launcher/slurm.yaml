# Episodes as Slurm jobs (hydra-submitit-launcher; `pip install 'cogexplore[slurm]'`). Edit the
# partition and limits for your cluster, or override them: hydra.launcher.partition=gpu
#   cogexplore -m hydra/launcher=slurm +experiment=paper
defaults:
  - submitit_slurm
timeout_min: 60
cpus_per_task: 2
mem_gb: 8
nodes: 1
tasks_per_node: 1
array_parallelism: 64
