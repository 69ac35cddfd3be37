"""Imports point down the layers, and no module imports itself back through others.

Reference: DESIGN.md, "Layers (imports point down only)": core (warp and numpy only), scene
(trimesh lives here), the twin (no ROS), sinks, the ROS adapter (the only layer that imports
rclpy or dem_msgs), the CLI. Every module of the package is read with ``ast`` (not imported):
every ``import`` and ``from ... import``, at module level or inside a function, every
``import_module("...")`` and every string that names a module of the package (the CLI's and
the benchmarks' tables of lazily imported commands) is an edge, checked against ``LAYERS``.
"""

import ast
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "dem_twin"

BELOW_STUDIES = ("sinks", "twin", "scene", "core", "resources", "helptext")
LAYERS = {
    # layer: (its files and folders, relative to dem_twin/; the layers it may import)
    "core": (("core/",), ()),
    "resources": (("resources.py",), ()),
    "helptext": (("helptext.py",), ()),
    "scene": (("scene/",), ("core", "resources")),
    "twin": (
        ("__init__.py", "twin.py", "build.py", "outputs.py", "live.py", "health.py")
        + ("monitor.py", "liner.py", "worlds.py"),
        ("scene", "core", "resources", "helptext"),
    ),
    "sinks": (("sinks/",), ("twin", "scene", "core", "resources", "helptext")),
    "studies": (
        ("offline.py", "sweep.py", "ensemble.py", "workers.py", "design/", "calibration/")
        + ("bench/", "reproduce/"),
        BELOW_STUDIES,
    ),
    "ros": (("ros/",), ("studies", *BELOW_STUDIES)),
    "cli": (("cli.py",), ("ros", "studies", *BELOW_STUDIES)),
}
"""Bottom to top. A module may import its own layer and the layers named beside it: nothing
imports ``ros`` but ``ros`` and the CLI; the twin, the studies built on it (offline runs,
sweeps, design, calibration, benchmarks, the seed's reproduction) and the sinks import no
ROS."""

THIRD_PARTY = {
    # layer: the only packages outside the standard library and dem_twin it may import
    "core": {"warp", "numpy"},
}
ROS_LAYERS = {"ros"}
"""The only layers that may import ROS packages (rclpy, *_msgs, *_interfaces, mcap_ros2)."""


def _modules() -> dict[str, str]:
    """Dotted module name: path relative to dem_twin/ (a package: its ``__init__.py``)."""
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        relative = path.relative_to(PACKAGE)
        parts = ("dem_twin", *relative.with_suffix("").parts)
        out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = relative.as_posix()
    return out


MODULES = _modules()


def layer_of(relative: str) -> str | None:
    """The layer of a file (a path relative to dem_twin/), None when the table lacks it."""
    for layer, (places, _) in LAYERS.items():
        if any(relative == p or (p.endswith("/") and relative.startswith(p)) for p in places):
            return layer
    return None


def _resolve(name: str) -> str | None:
    """The package file a dotted name lives in (``dem_twin.scene.Scene``: the scene package's
    ``__init__.py``), None outside the package."""
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return MODULES.get(name)


def imports(relative: str, text: str | None = None) -> list[tuple[int, str]]:
    """(line, target) of every import in a module (its file, or ``text`` as if it were the
    file): a package file, or the top-level name of a package outside dem_twin (the standard
    library left out)."""
    module = next(name for name, path in MODULES.items() if path == relative)
    package = module if relative.endswith("__init__.py") else module.rpartition(".")[0]
    text = (PACKAGE / relative).read_text() if text is None else text
    names: list[tuple[int, str]] = []
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, ast.Import):
            names += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            source = node.module
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                source = ".".join(base + ([node.module] if node.module else []))
            # ``from pkg import sub``: the submodule when there is one, else pkg itself.
            names += [(node.lineno, f"{source}.{a.name}") for a in node.names]
        elif isinstance(node, ast.Constant) and isinstance(node.value, str):
            # import_module("dem_twin.x") and tables of such names ("dem_twin" alone is the
            # node's and the recordings' name, not an import).
            if "." in node.value and node.value in MODULES:
                names.append((node.lineno, node.value))
    out = []
    for line, name in names:
        if name.split(".")[0] == "dem_twin":
            target = _resolve(name)
            if target is not None and target != relative:
                out.append((line, target))
        elif name.split(".")[0] not in sys.stdlib_module_names:
            out.append((line, name.split(".")[0]))
    return out


def _is_ros(name: str) -> bool:
    ros = {"rclpy", "mcap_ros2", "rosbag2_py", "rosidl_runtime_py", "ament_index_python"}
    return name in ros or name.endswith(("_msgs", "_interfaces"))


def violations(relative: str, text: str | None = None) -> list[tuple[int, str, str]]:
    """(line, target, why) of every import of a module that does not point down."""
    layer = layer_of(relative)
    allowed = {layer, *LAYERS[layer][1]}
    out = []
    for line, target in imports(relative, text):
        if target.endswith(".py"):
            other = layer_of(target)
            if other not in allowed:
                out.append((line, target, f"{layer} may not import {other}"))
        elif _is_ros(target) and layer not in ROS_LAYERS:
            out.append((line, target, f"{layer} may not import ROS"))
        elif layer in THIRD_PARTY and target not in THIRD_PARTY[layer]:
            out.append((line, target, f"{layer} imports only {sorted(THIRD_PARTY[layer])}"))
    return out


def test_every_module_has_a_layer():
    """A module the table does not place cannot be checked: a new one is added to LAYERS."""
    missing = [m for m in MODULES.values() if layer_of(m) is None]
    assert not missing, f"add these to LAYERS in {Path(__file__).name}: {missing}"


@pytest.mark.parametrize("relative", sorted(MODULES.values()))
def test_imports_point_down(relative):
    if layer_of(relative) is None:
        pytest.skip("not in LAYERS (test_every_module_has_a_layer fails)")
    found = violations(relative)
    assert not found, "\n".join(f"dem_twin/{relative}:{n}: {t} ({why})" for n, t, why in found)


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on_stack, out = {}, {}, [], set(), []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_no_import_cycles():
    """No module reaches itself through the imports of others (function-level ones too)."""
    graph = {m: {t for _, t in imports(m) if t.endswith(".py")} for m in MODULES.values()}
    assert _cycles(graph) == []


_BAD_SCENE = """
from ..core.model import Model
import yaml


def read(path):
    from .. import Twin
    from ..ros.node import TwinNode
    import rclpy
    return importlib.import_module("dem_twin.sinks.files")
"""


def test_the_checker_sees_what_it_checks():
    """The checker on a made-up scene module: imports inside a function, relative ones, a
    name from the package's facade and a module named in a string are all found; the core
    import is legal, the rest are not."""
    found = {(line, target) for line, target, _ in violations("scene/scene.py", _BAD_SCENE)}
    assert found == {(7, "__init__.py"), (8, "ros/node.py"), (9, "rclpy"), (10, "sinks/files.py")}
    assert (2, "core/model.py") in imports("scene/scene.py", _BAD_SCENE)
    assert layer_of("scene/walls.py") == "scene" and layer_of("bench/bed.py") == "studies"
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
