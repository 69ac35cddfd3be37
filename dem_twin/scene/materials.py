"""The scene's materials (each given, or taken from the shipped library and overridden) and
its liquid, the bridge law's water."""

import math
from dataclasses import dataclass

import yaml

from ..core.materials import Material
from ..resources import shipped_config
from .reader import SceneError, Section


@dataclass
class LiquidConfig:
    surface_tension: float = 0.0728
    """[N/m], water at 20 C."""
    contact_angle: float = 0.0
    """[rad]"""
    density: float = 1000.0
    """[kg/m^3]"""
    max_moisture: float = 0.0
    """Largest moisture [wt %] the run may be set to (sizes the bridge reach)."""


def read_materials(root: Section) -> list[Material]:
    """The scene's ``materials``, in file order (at least one)."""
    sec = root.section("materials")
    out = []
    for name in sec.data:
        m = sec.section(name)
        if m.has("library"):
            m = Section(_library_entry(m), m.path, m.source)
        try:
            out.append(
                Material(
                    name=name,
                    density=m.number("density", low=0.0, low_open=True, what=" [kg/m^3]"),
                    youngs_modulus=m.number(
                        "youngs_modulus", low=0.0, low_open=True, what=" [Pa]"
                    ),
                    poisson_ratio=m.number("poisson_ratio", low=0.0, high=0.499),
                    restitution=m.number("restitution", low=0.0, high=1.0, low_open=True),
                    friction=m.number("friction", low=0.0),
                    rolling_friction=m.number("rolling_friction", 0.0, low=0.0),
                    rolling_friction_length=m.number(
                        "rolling_friction_length", 0.0, low=0.0, what=" [m]"
                    ),
                    moisture=m.number("moisture", 0.0, low=0.0, high=100.0, what=" [wt %]"),
                    hardness=m.number("hardness", 0.0, low=0.0, what=" [Pa]"),
                    archard_coefficient=m.number("archard_coefficient", 0.0, low=0.0),
                    finnie_coefficient=m.number("finnie_coefficient", 0.0, low=0.0),
                )
            )
        except SceneError:
            raise
        except ValueError as exc:
            raise sec.error(name, str(exc)) from None
        m.finish()
    sec.check("", bool(out), "at least one material is required")
    return out


def read_liquid(sec: Section, materials: list[Material]) -> LiquidConfig:
    """The ``liquid`` section; every material's moisture must be within its ``max_moisture``."""
    wettest = max(m.moisture for m in materials)
    cfg = LiquidConfig(
        surface_tension=sec.number("surface_tension", 0.0728, 0.0, what=" [N/m]"),
        contact_angle=math.radians(sec.number("contact_angle_deg", 0.0, 0.0, 90.0)),
        density=sec.number("density", 1000.0, 0.0, low_open=True, what=" [kg/m^3]"),
        max_moisture=sec.number("max_moisture", wettest, 0.0, 99.0, what=" [wt %]"),
    )
    sec.finish()
    for m in materials:
        if m.moisture > cfg.max_moisture:
            raise SceneError(
                f"{sec.source}: materials.{m.name}.moisture: {m.moisture:g} wt % is above "
                f"liquid.max_moisture, {cfg.max_moisture:g} wt % (the wettest feed the scene "
                "is sized for): lower it, or raise liquid.max_moisture"
            )
    return cfg


LIBRARY_KEYS = (
    "density",
    "youngs_modulus",
    "poisson_ratio",
    "restitution",
    "friction",
    "rolling_friction",
    "rolling_friction_length",
    "moisture",
)


def _library_entry(m: Section) -> dict:
    """A material taken from config/materials.yaml (``library: NAME``), with any of its
    properties overridden by the other keys of the entry."""
    name = m.string("library")
    path = shipped_config("materials.yaml")
    entries = yaml.safe_load(path.read_text())["materials"]
    m.check("library", name in entries, f"expected a material of {path}: {sorted(entries)}")
    merged = {k: v for k, v in entries[name].items() if k in LIBRARY_KEYS}
    merged.update({k: v for k, v in m.data.items() if k != "library"})
    return merged
