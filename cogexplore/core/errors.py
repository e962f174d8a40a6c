"""Errors that reach the user as one clear line (the CLI prints ``str(error)`` and exits non-zero).

Every message names the culprit: the plugin, the config key, the file and field, the server.
"""

from __future__ import annotations


class CogExploreError(Exception):
    """Base of all errors the CLI reports without a traceback."""


class ConfigError(CogExploreError):
    """A configuration value or key is wrong."""


class PluginNotFoundError(CogExploreError):
    """No plugin of that name is registered for the slot."""


class PluginLoadError(CogExploreError):
    """A registered plugin failed to import or does not implement its slot."""


class PluginError(CogExploreError):
    """A plugin broke its slot's contract (e.g. a selector chose a point it was not offered)."""


class SceneError(CogExploreError):
    """A scene file is malformed."""


class LLMError(CogExploreError):
    """A language-model call failed after its retries (a transient fault: timeout, rate limit,
    server error, dropped connection, malformed reply); callers may fall back and record it.

    ``usage`` accounts the time the failed call cost (attempts and backoff waits), so that callers
    can charge it to the mission clock; ``faults`` lists what went wrong on each attempt.
    """

    def __init__(self, message: str, *, usage: object = None, faults: list[dict] | None = None) -> None:
        super().__init__(message)
        self.usage = usage
        self.faults = list(faults or [])


class LLMRejectedError(CogExploreError):
    """The model's provider refused the request: bad or missing key, unknown model, invalid
    request, no permission. No retry can help and a fallback would silently replace the method
    under test, so the episode aborts with this one line (no record is written).

    Deliberately not a subclass of :class:`LLMError`: the plugins that fall back on LLMError (a
    transient failure after its retries) must not catch it. ``usage`` and ``faults`` as there.
    """

    def __init__(self, message: str, *, usage: object = None, faults: list[dict] | None = None) -> None:
        super().__init__(message)
        self.usage = usage
        self.faults = list(faults or [])


class MissingExtraError(CogExploreError):
    """An optional dependency is not installed."""

    def __init__(self, what: str, extra: str, detail: str = "") -> None:
        msg = f"{what} needs an optional dependency: pip install 'cogexplore[{extra}]'"
        if detail:
            msg += f" ({detail})"
        super().__init__(msg)
