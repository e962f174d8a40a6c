"""The one line format every benchmark prints for ``benchmarks/run_all.py``::

    RESULT <name> <value> [target <op> <value>]

``name`` is one word; ``value`` a number; ``op`` one of ``>= <= > < ==``. A figure with a target
is checked by ``run_all.py`` (which can also tighten or add targets); one without is reported only.
Targets are ratios of two things measured side by side in the same run, or correctness figures
(agreement 1.0, identical counts): never absolute times, which depend on the machine and its load.
"""

from __future__ import annotations

import math
import operator
import re
from dataclasses import dataclass

OPS = {">=": operator.ge, "<=": operator.le, ">": operator.gt, "<": operator.lt, "==": operator.eq}
_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|[-+]?inf|nan"
LINE = re.compile(rf"^RESULT (\S+) ({_NUMBER})(?: target (>=|<=|==|>|<) ({_NUMBER}))?\s*$")


@dataclass(frozen=True)
class Target:
    op: str
    value: float

    def met(self, value: float) -> bool:
        return not math.isnan(value) and OPS[self.op](value, self.value)

    def __str__(self) -> str:
        return f"{self.op} {self.value:g}"


def parse_target(text: str) -> Target:
    """``'>= 5'`` -> Target(">=", 5.0); ValueError naming the text otherwise."""
    m = re.fullmatch(rf"\s*(>=|<=|==|>|<)\s*({_NUMBER})\s*", text)
    if not m:
        raise ValueError(f"bad target {text!r}: expected '<op> <number>' with op one of {' '.join(OPS)}")
    return Target(m.group(1), float(m.group(2)))


def emit(name: str, value: float, op: str | None = None, target: float | None = None) -> None:
    """Print one RESULT line (flushed, so that a benchmark killed later keeps its figures)."""
    assert re.fullmatch(r"\S+", name), name
    line = f"RESULT {name} {value:.6g}"
    if op is not None:
        assert op in OPS and target is not None, (op, target)
        line += f" target {op} {target:g}"
    print(line, flush=True)
