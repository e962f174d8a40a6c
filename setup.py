"""Packaging glue that pyproject.toml cannot express on its own.

The design keeps ``conf/`` and ``prompts/`` at the top of the repository, but they must ship inside
the package so that a normal (non-editable) install finds them.  They are mapped to the
``cogexplore.conf`` and ``cogexplore.prompts`` packages here.
"""

from setuptools import find_namespace_packages, find_packages, setup

packages = find_packages(include=["cogexplore", "cogexplore.*"])
# hydra_plugins is a namespace package shared with every other Hydra plugin: no __init__.py.
packages += find_namespace_packages(include=["hydra_plugins.*"])
packages += ["cogexplore.conf", "cogexplore.prompts"]

setup(
    packages=packages,
    package_dir={"cogexplore.conf": "conf", "cogexplore.prompts": "prompts"},
    package_data={
        "cogexplore.conf": ["**/*.yaml"],
        "cogexplore.prompts": ["**/*.j2", "**/*.txt"],
        "cogexplore": ["**/*.yaml", "**/*.json", "**/*.html", "**/*.js", "**/*.css"],
    },
    include_package_data=True,
)
