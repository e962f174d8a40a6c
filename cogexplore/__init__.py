"""cogexplore: language-guided robotic exploration (the CogExplore method).

Import what you need from :mod:`cogexplore.core`; plugins are loaded by name through
:mod:`cogexplore.core.registry`.
"""

__version__ = "0.1.0"
