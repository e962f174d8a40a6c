"""Draw a scene: ``python -m cogexplore.plugins.env.sim <scene name|file|procedural:kind:seed> <out.png>``."""

import sys
from pathlib import Path

from cogexplore.plugins.env.sim.render import render_scene

if len(sys.argv) != 3:
    sys.exit("usage: python -m cogexplore.plugins.env.sim <scene name|file|procedural:kind:seed> <out.png>")
print(render_scene(sys.argv[1], Path(sys.argv[2])))
