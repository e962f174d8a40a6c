"""Episode visualisation outside the loop.

Nothing here is imported on the default path: :mod:`cogexplore.viz.rerun_recorder` (the
``output.rerun=true`` recording, extra ``viz``) is imported only when a run asks for it.
"""
