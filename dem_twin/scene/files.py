"""Scene files as dicts: YAML read, a variant merged onto the file it ``extends``, mesh paths
made absolute (``scene_dict``) or bundled (``bundle``, for recordings), and ``--set``
overrides."""

import os
from pathlib import Path

import yaml

from .reader import SceneError, yaml11_float


def read_scene_file(source: Path) -> dict:
    """A scene file as a dict, its ``extends`` chain merged (mesh and belt ``file`` paths
    relative to its folder)."""
    return _read_with_bases(Path(source), [])


def _read_file(source: Path) -> dict:
    try:
        data = yaml.safe_load(source.read_text())
    except FileNotFoundError:
        raise SceneError(f"{source}: scene file not found") from None
    except yaml.YAMLError as exc:
        raise SceneError(f"{source}: not valid YAML ({exc})") from None
    if not isinstance(data, dict):
        raise SceneError(f"{source}: expected a mapping of scene keys, got {type(data).__name__}")
    return data


def _read_with_bases(source: Path, chain: list[Path]) -> dict:
    """A scene file merged onto the file it ``extends`` (a design variant: mappings merge key
    by key, anything else, lists included, replaces the base's value). Mesh and belt ``file``
    paths of a base are made relative to the variant's folder."""
    data = _read_file(source)
    parent = data.pop("extends", None)
    if parent is None:
        return data
    if not isinstance(parent, str):
        raise SceneError(f"{source}: extends: expected a scene file name, got {parent!r}")
    path = (source.parent / parent).resolve()
    if path in chain or path == source.resolve():
        raise SceneError(f"{source}: extends: {parent} extends itself")
    merged = _read_with_bases(path, chain + [source.resolve()])
    for key in ("meshes", "belts"):
        for entry in merged.get(key) or []:
            if isinstance(entry, dict) and isinstance(entry.get("file"), str):
                entry["file"] = str(
                    Path(os.path.relpath(path.parent / entry["file"], source.parent))
                )
    return merge(merged, data)


def scene_dict(source: Path) -> dict:
    """A scene file as a dict (its ``extends`` chain merged) whose mesh and belt files are
    absolute paths, so that ``load_scene`` reads it from any folder."""
    source = Path(source)
    data = read_scene_file(source)
    for key in ("meshes", "belts"):
        for entry in data.get(key) or []:
            if isinstance(entry, dict) and isinstance(entry.get("file"), str):
                entry["file"] = str((source.parent / entry["file"]).resolve())
    return data


def bundle(source: Path) -> dict[str, bytes]:
    """A scene file as self-contained files (for a recording): ``scene.yaml`` (its
    ``extends`` chain merged, mesh and belt files pointing to ``meshes/``) and each mesh."""
    source = Path(source)
    data = read_scene_file(source)
    files: dict[str, bytes] = {}
    for key in ("meshes", "belts"):
        for entry in data.get(key) or []:
            if isinstance(entry, dict) and isinstance(entry.get("file"), str):
                mesh = (source.parent / entry["file"]).resolve()
                name = f"meshes/{mesh.name}"
                files[name] = mesh.read_bytes()
                entry["file"] = name
    files["scene.yaml"] = yaml.safe_dump(data, sort_keys=False).encode()
    return files


def merge(base: dict, over: dict) -> dict:
    """``over`` merged onto ``base``: mappings key by key, anything else (lists included)
    replacing the base's value."""
    out = dict(base)
    for key, value in over.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge(out[key], value)
        else:
            out[key] = value
    return out


def parse_overrides(items: list[str]) -> dict:
    """``KEY.PATH=VALUE`` strings (VALUE read as YAML) as a nested overrides dict for
    ``load_scene``: ``["solver.time_step_factor=0.2"]`` -> ``{"solver": {...: 0.2}}``."""
    out: dict = {}
    for item in items:
        key, sep, value = item.partition("=")
        path = key.strip().split(".")
        if not sep or not all(path):
            raise SceneError(f"--set {item!r}: expected KEY.PATH=VALUE")
        node = out
        for part in path[:-1]:
            node = node.setdefault(part, {})
            if not isinstance(node, dict):
                raise SceneError(f"--set {item!r}: {part} is set to a value already")
        try:
            node[path[-1]] = yaml11_float(yaml.safe_load(value))
        except yaml.YAMLError as exc:
            raise SceneError(f"--set {item!r}: value is not valid YAML ({exc})") from None
    return out
