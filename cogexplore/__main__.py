"""``python -m cogexplore`` is the ``cogexplore`` command."""

import sys

from cogexplore.core.cli import main

sys.exit(main())
