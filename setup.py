"""Packaging glue that pyproject.toml cannot express on its own.

The design keeps ``conf/`` and ``prompts/`` at the top of the repository, but they must ship inside
the package so that a normal (non-editable) install finds them.  They are mapped to the
``cogexplore.conf`` and ``cogexplore.prompts`` packages here.
"""

from setuptools import find_namespace_packages, find_packages, setup

packages = find_packages(include=["cogexplore", "cogexplore.*"]) + ["cogexplore.plugins.env.sim.scenes"]
# hydra_plugins is a namespace package shared with every other Hydra plugin: no __init__.py.
packages += find_namespace_packages(include=["hydra_plugins.*"])
# conf/ and prompts/ hold data only; listing their sub-directories as (namespace) packages keeps
# setuptools from warning about each of them at every install.
for top in ("conf", "prompts"):
    packages += [f"cogexplore.{top}"] + [f"cogexplore.{top}.{p}" for p in find_namespace_packages(where=top)]

setup(
    packages=packages,
    package_dir={"cogexplore.conf": "conf", "cogexplore.prompts": "prompts"},
    package_data={
        **{p: ["*.yaml"] for p in packages if p.startswith("cogexplore.conf")},
        **{p: ["*.j2", "*.txt", "*.md"] for p in packages if p.startswith("cogexplore.prompts")},
        "cogexplore": ["**/*.yaml", "**/*.json", "**/*.html", "**/*.js", "**/*.css"],
    },
    include_package_data=True,
)
