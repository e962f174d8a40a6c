"""A Hydra launcher that runs a sweep's jobs as Ray tasks (``hydra/launcher=cogexplore_ray``).

It needs only the ``ray`` package (``pip install 'cogexplore[ray]'``), so it lives in the same
environment as the joblib launcher; hydra-ray-launcher cannot (it pins ``cloudpickle<3``, joblib
≥ 1.6 needs ``cloudpickle>=3``).
"""
