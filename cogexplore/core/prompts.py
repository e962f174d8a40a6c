"""Prompt templates: Jinja2 files rendered in a sandbox with strict undefined variables.

Search order for a template name (first hit wins):

1. the user's directories (``prompts.dirs`` in the run config);
2. templates shipped by plugins: entry-point group ``cogexplore.prompts``, each entry naming a
   package that contains a ``templates/`` directory;
3. ours: the ``templates/`` directory of the package resource ``cogexplore.prompts``.

Model families: ``render("explore.j2", family="gpt")`` renders ``families/gpt/explore.j2`` when
such a file exists anywhere on the search path, else ``explore.j2``. A family file normally
``{% extends "explore.j2" %}`` and overrides a block, so the base prompt holds no model-specific
branches.
"""

from __future__ import annotations

import hashlib
import importlib.metadata as md
import importlib.resources
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from cogexplore.core.errors import ConfigError

PACKAGE = "cogexplore.prompts"
ENTRY_POINT_GROUP = "cogexplore.prompts"
DEFAULT_FAMILY = "default"


@dataclass(frozen=True)
class RenderedPrompt:
    """A rendered prompt, the template it came from (as resolved) and the SHA-256 of its text."""

    text: str
    template: str
    sha256: str


def _fmt_num(value: Any, digits: int = 2) -> str:
    return f"{float(_strict(value)):.{digits}f}"


def _fmt_xyz(value: Any, digits: int = 2) -> str:
    """``(x, y, z)`` with fixed decimals: the coordinates as the prompts show them."""
    return "(" + ", ".join(_fmt_num(v, digits) for v in list(_strict(value))) + ")"


def _strict(value: Any) -> Any:
    import jinja2

    if isinstance(value, jinja2.Undefined):
        value._fail_with_undefined_error()  # raises UndefinedError naming the variable
    return value


def _fmt_json(value: Any) -> str:
    """JSON of a value (quotes and brackets as a model should copy them); strict about undefined."""
    import json

    return json.dumps(_strict(value), ensure_ascii=False)


def _make_traversable_loader() -> Any:
    import jinja2

    class TraversableLoader(jinja2.BaseLoader):
        """Loads templates from an importlib.resources Traversable (works inside wheels/zips)."""

        def __init__(self, root: Any, origin: str) -> None:
            self.root = root
            self.origin = origin

        def _node(self, template: str) -> Any:
            node = self.root
            for part in template.split("/"):
                if part in ("", ".", ".."):
                    raise jinja2.TemplateNotFound(template)
                node = node / part
            return node

        def get_source(self, environment: Any, template: str) -> tuple[str, str | None, Callable[[], bool]]:
            node = self._node(template)
            if not node.is_file():
                raise jinja2.TemplateNotFound(template)
            source = node.read_text(encoding="utf-8")
            return source, f"{self.origin}/{template}", lambda: True

        def list_templates(self) -> list[str]:
            found: list[str] = []

            def walk(node: Any, prefix: str) -> None:
                for child in node.iterdir():
                    if child.is_dir():
                        walk(child, f"{prefix}{child.name}/")
                    elif child.name.endswith(".j2"):
                        found.append(prefix + child.name)

            if self.root.is_dir():
                walk(self.root, "")
            return sorted(found)

    return TraversableLoader


def builtin_templates() -> Any:
    """The Traversable of our own templates directory."""
    return importlib.resources.files(PACKAGE) / "templates"


def plugin_template_roots() -> list[tuple[str, Any]]:
    """(origin, Traversable) of templates shipped by installed plugins, in entry-point order."""
    roots = []
    for ep in md.entry_points(group=ENTRY_POINT_GROUP):
        try:
            root = importlib.resources.files(ep.value) / "templates"
        except (ModuleNotFoundError, TypeError, ValueError):
            continue  # a broken plugin package must not hide the other templates
        if root.is_dir():
            roots.append((f"{ep.name}:{ep.value}", root))
    return roots


class PromptLibrary:
    """Finds and renders prompt templates (see the module docstring for the search order).

    ``family`` is the default model family of :meth:`render`; ``include_plugins`` lets tests and
    golden files ignore templates contributed by installed plugins.
    """

    def __init__(
        self,
        dirs: Sequence[str | Path] = (),
        *,
        family: str | None = None,
        include_plugins: bool = True,
        include_builtin: bool = True,
    ) -> None:
        import jinja2
        import jinja2.sandbox

        self.family = family or DEFAULT_FAMILY
        loaders: list[Any] = []
        self.dirs = [Path(d).expanduser() for d in dirs]
        for d in self.dirs:
            if not d.is_dir():
                raise ConfigError(f"prompts.dirs: '{d}' is not a directory")
            loaders.append(jinja2.FileSystemLoader(str(d)))
        traversable_loader = _make_traversable_loader()
        if include_plugins:
            loaders.extend(traversable_loader(root, origin) for origin, root in plugin_template_roots())
        if include_builtin:
            loaders.append(traversable_loader(builtin_templates(), PACKAGE))
        self._env = jinja2.sandbox.SandboxedEnvironment(
            loader=jinja2.ChoiceLoader(loaders),
            undefined=jinja2.StrictUndefined,
            autoescape=False,
            keep_trailing_newline=True,
            trim_blocks=True,
            lstrip_blocks=True,
        )
        self._env.filters["num"] = _fmt_num
        self._env.filters["xyz"] = _fmt_xyz
        self._env.filters["tojson"] = _fmt_json  # the built-in one HTML-escapes and ignores StrictUndefined

    @classmethod
    def from_config(cls, cfg: Any) -> "PromptLibrary":
        """From the run config: ``prompts.dirs`` and ``llm.family``."""
        prompts = cfg.get("prompts", {}) if hasattr(cfg, "get") else {}
        llm = cfg.get("llm", {}) if hasattr(cfg, "get") else {}
        dirs = list((prompts or {}).get("dirs", []) or [])
        family = (llm or {}).get("family", None)
        return cls(dirs, family=family)

    def names(self) -> list[str]:
        """All template names on the search path (family files included)."""
        return sorted(set(self._env.list_templates(extensions=["j2"])))

    def families(self) -> list[str]:
        fams = {n.split("/")[1] for n in self.names() if n.startswith("families/") and n.count("/") >= 2}
        return sorted(fams | {DEFAULT_FAMILY})

    def resolve(self, name: str, family: str | None = None) -> str:
        """The template actually rendered for ``name`` under ``family``."""
        import jinja2

        fam = family or self.family
        if fam and fam != DEFAULT_FAMILY:
            candidate = f"families/{fam}/{name}"
            try:
                self._env.loader.get_source(self._env, candidate)  # type: ignore[union-attr]
                return candidate
            except jinja2.TemplateNotFound:
                pass
        try:
            self._env.loader.get_source(self._env, name)  # type: ignore[union-attr]
        except jinja2.TemplateNotFound:
            raise ConfigError(
                f"prompt template '{name}' not found (searched {self._describe_path()})"
            ) from None
        return name

    def render(self, name: str, /, *, family: str | None = None, **variables: Any) -> RenderedPrompt:
        """Render ``name`` with ``variables``; a variable the template uses but was not given raises
        ConfigError naming the template and the variable."""
        import jinja2

        resolved = self.resolve(name, family)
        try:
            text = self._env.get_template(resolved).render(**variables)
        except jinja2.UndefinedError as e:
            raise ConfigError(f"prompt template '{resolved}': {e}") from None
        except jinja2.TemplateSyntaxError as e:
            raise ConfigError(
                f"prompt template '{e.name or resolved}' line {e.lineno}: {e.message}"
            ) from None
        except jinja2.exceptions.SecurityError as e:
            raise ConfigError(f"prompt template '{resolved}': unsafe operation: {e}") from None
        except (TypeError, ValueError) as e:  # e.g. a filter given a value of the wrong type
            raise ConfigError(f"prompt template '{resolved}': {type(e).__name__}: {e}") from None
        return RenderedPrompt(
            text=text, template=resolved, sha256=hashlib.sha256(text.encode("utf-8")).hexdigest()
        )

    def _describe_path(self) -> str:
        parts = [str(d) for d in self.dirs] + ["plugin templates", f"{PACKAGE}/templates"]
        return ", ".join(parts)
