"""Test support for cogexplore and its plugins: contract suites (:mod:`.contracts`) that a plugin's
tests subclass, and exact test doubles (:mod:`.doubles`) for every slot."""
