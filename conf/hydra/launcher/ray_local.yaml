# Episodes as Ray tasks (cogexplore's Ray launcher; `pip install 'cogexplore[ray]'`, in the same
# environment as the joblib launcher). By default it starts a local Ray instance for the sweep:
#   cogexplore -m hydra/launcher=ray_local seed='range(15)'
# On a running cluster (`ray start --head` on the head node, `ray start --address=HEAD:6379` on
# the others, cogexplore installed on each):
#   cogexplore -m hydra/launcher=ray_local hydra.launcher.address=HEAD:6379 seed='range(15)'
defaults:
  - cogexplore_ray
local:                 # the local instance (address null); default num_cpus: every core
  include_dashboard: false
remote:
  num_cpus: 1          # one episode per CPU
