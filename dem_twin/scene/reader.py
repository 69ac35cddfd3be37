"""Typed, validated reading of YAML mappings with errors that name the file and the key; and
finding a scene file by path or by a shipped scene's name."""

import difflib
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ..resources import shipped_scene

REQUIRED = object()


class SceneError(ValueError):
    """A scene file, or a file it names, is malformed. The message names file and key."""


class Section:
    """One mapping of a scene file. Every key must be read; ``finish`` rejects the rest."""

    def __init__(self, data: Any, path: str, source: str):
        if not isinstance(data, dict):
            raise SceneError(f"{source}: {path or 'scene'}: expected a mapping, got {data!r}")
        self.data = data
        self.path = path
        self.source = source
        self._read: set[str] = set()

    def error(self, key: str, message: str) -> SceneError:
        where = f"{self.path}.{key}" if self.path else key
        return SceneError(f"{self.source}: {where}: {message}")

    def has(self, key: str) -> bool:
        return key in self.data

    def raw(self, key: str, default: Any = REQUIRED) -> Any:
        self._read.add(key)
        if key not in self.data:
            if default is REQUIRED:
                raise self.error(key, "required key is missing" + self._near(key))
            return default
        return self.data[key]

    def number(
        self,
        key: str,
        default: Any = REQUIRED,
        low: float | None = None,
        high: float | None = None,
        low_open: bool = False,
        what: str = "",
    ) -> float:
        value = self.raw(key, default)
        if value is None and default is None:
            return None
        value = yaml11_float(value)
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.error(key, f"expected a number{what}, got {value!r}")
        value = float(value)
        if not math.isfinite(value):
            raise self.error(key, f"expected a finite number{what}, got {value!r}")
        if low is not None and (value < low or (low_open and value == low)):
            bound = ">" if low_open else ">="
            raise self.error(key, f"expected a number {bound} {low}{what}, got {value!r}")
        if high is not None and value > high:
            raise self.error(key, f"expected a number <= {high}{what}, got {value!r}")
        return value

    def integer(self, key: str, default: Any = REQUIRED, low: int | None = None) -> int:
        value = self.raw(key, default)
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.error(key, f"expected an integer, got {value!r}")
        if low is not None and value < low:
            raise self.error(key, f"expected an integer >= {low}, got {value!r}")
        return value

    def vector(self, key: str, default: Any = REQUIRED, unit: bool = False) -> tuple:
        value = self.raw(key, default)
        ok = isinstance(value, list | tuple) and len(value) == 3
        ok = ok and all(isinstance(v, int | float) and not isinstance(v, bool) for v in value)
        if not ok or not all(math.isfinite(float(v)) for v in value):
            raise self.error(key, f"expected a list of 3 finite numbers, got {value!r}")
        value = tuple(float(v) for v in value)
        if unit:
            norm = math.sqrt(sum(v * v for v in value))
            if norm == 0.0:
                raise self.error(key, "expected a non-zero direction, got [0, 0, 0]")
            value = tuple(v / norm for v in value)
        return value

    def string(self, key: str, default: Any = REQUIRED, choices: tuple | None = None) -> str:
        value = self.raw(key, default)
        if not isinstance(value, str):
            raise self.error(key, f"expected a string, got {value!r}")
        if choices is not None and value not in choices:
            raise self.error(key, f"expected one of {list(choices)}, got {value!r}")
        return value

    def boolean(self, key: str, default: Any = REQUIRED) -> bool:
        value = self.raw(key, default)
        if not isinstance(value, bool):
            raise self.error(key, f"expected true or false, got {value!r}")
        return value

    def section(self, key: str, default: Any = REQUIRED) -> "Section | None":
        value = self.raw(key, default)
        if value is None:
            return None
        return Section(value, f"{self.path}.{key}" if self.path else key, self.source)

    def sections(self, key: str) -> list["Section"]:
        """A list of mappings (an absent key is an empty list)."""
        value = self.raw(key, [])
        if not isinstance(value, list):
            raise self.error(key, f"expected a list, got {value!r}")
        where = f"{self.path}.{key}" if self.path else key
        return [Section(v, f"{where}[{k}]", self.source) for k, v in enumerate(value)]

    def check(self, key: str, ok: bool, message: str) -> None:
        if not ok:
            raise self.error(key, message)

    def _near(self, key: str) -> str:
        """ ", found X: a misspelling?" for an unread key of this mapping close to ``key``."""
        others = [k for k in self.data if isinstance(k, str) and k not in self._read]
        close = difflib.get_close_matches(key, others, n=1, cutoff=0.75)
        return f" (found {close[0]!r}: a misspelling of {key!r}?)" if close else ""

    def finish(self) -> None:
        unknown = sorted(set(self.data) - self._read, key=str)
        if unknown:
            known = sorted(self._read)
            close = difflib.get_close_matches(str(unknown[0]), known, n=1, cutoff=0.75)
            hint = f"did you mean {close[0]!r}? " if close else ""
            raise self.error(
                unknown[0], f"unknown key ({hint}known keys here: {', '.join(known)})"
            )


def yaml11_float(value: Any) -> Any:
    """PyYAML follows YAML 1.1, which reads ``5.0e7`` (no exponent sign) as a string."""
    if isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            return value
    return value


def box(sec: Section, with_name: bool = False):
    """A box ``lower``, ``upper`` [m] (``name`` first with ``with_name``): every component of
    ``upper`` above ``lower``'s."""
    lower, upper = sec.vector("lower"), sec.vector("upper")
    sec.check(
        "upper",
        all(u > lo for u, lo in zip(upper, lower, strict=True)),
        f"every component must exceed lower {list(lower)}",
    )
    return (sec.string("name"), lower, upper) if with_name else (lower, upper)


def or_inf(value: float | None) -> float:
    """``value``, or infinity for an absent (None) bound."""
    return math.inf if value is None else value


def each(items: list[Section], read: Callable[[Section], Any]) -> list[Any]:
    """Read every section of a list and check its keys."""
    out = []
    for item in items:
        out.append(read(item))
        item.finish()
    return out


def find_scene(name) -> Path:
    """A scene file: ``name`` as a path if it is a file, else a shipped scene of that file
    name (``chute_633.yaml``, or ``chute_633``).

    Raises:
        SceneError: neither exists; the message lists the shipped scenes.
    """
    path = Path(name)
    if path.is_file():
        return path
    for candidate in (path.name, f"{path.name}.yaml"):
        try:
            return shipped_scene(candidate)
        except FileNotFoundError:
            pass
    try:
        shipped = sorted(p.name for p in shipped_scene("demo_transfer.yaml").parent.glob("*.yaml"))
    except FileNotFoundError:
        shipped = []
    raise SceneError(f"{name}: scene file not found (nor a shipped scene; shipped: {shipped})")
