# Episodes on a local Ray cluster started by the launcher (hydra-ray-launcher; install the
# `ray` extra in its own virtual environment: it pins an older cloudpickle than the joblib launcher).
#   pip install 'cogexplore[ray]'
#   cogexplore -m hydra/launcher=ray_local seed='range(15)'
defaults:
  - ray
ray:
  init:
    num_cpus: 2
    include_dashboard: false
  remote:
    num_cpus: 1
