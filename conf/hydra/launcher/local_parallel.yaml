# Episodes of a sweep in parallel processes on this machine (hydra-joblib-launcher).
#   cogexplore -m hydra/launcher=local_parallel seed='range(15)'
defaults:
  - joblib
n_jobs: 2
