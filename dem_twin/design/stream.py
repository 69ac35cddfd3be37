"""A transfer's stream in its vertical plane: centreline and spread from particle states.

The stream leaving a head pulley is sampled as particle positions and velocities (snapshots
of a steady run, pooled). ``extract`` marches along it in the transfer's vertical plane
(``u`` horizontal along ``direction``, ``z`` up): at stations ``step`` apart in arc length it
takes the particles in a slab across the stream (within ``step`` / 2 of the station's normal
plane and ``window`` of its centre, moving within ``max_angle_deg`` of the stream's direction,
so rebounds and material sliding down a plate are not counted as stream), and records the
mass-weighted mean position (the centreline point), the mean velocity (the tangent and speed),
the mass flow through the station, and the spread of the offsets normal to the centreline in
the plane (standard deviation, 5 % and 95 % points; positive on the outer side, away from the
centre of curvature of a stream bent down by gravity) and across it (lateral). The march ends
where the free stream does: where it turns faster than gravity can turn it (more than twice
g cos(phi) / v^2 per metre plus ``turn_noise_deg`` a station: it struck a wall), where its
mass flow falls under ``end_fraction`` of the largest, where fewer than ``min_count`` samples
are left, or at ``max_length``; ``Stream.meta["extraction"]["end"]`` says which.

``Stream.fit`` smooths the stations (polynomials in arc length) for design: ``insert`` shapes
a curved insert around the fitted stream.

Command: a steady run of a scene on the CPU, sampled and written as JSON (the 633 chute as
built: 3 s of warm-up, then 100 snapshots over 2 s; 4-6 minutes on a shared 2-core machine)::

    python -m dem_twin.design.stream config/scenes/chute_633.yaml \\
        --out meshes/chute_633/stream_as_built.json [--samples samples.npz]

``--samples`` keeps the pooled particle samples, and ``--from-samples samples.npz`` extracts
again from them without a run (other ``--step``, ``--window``, ``--start``). The plane is
``--origin`` and ``--direction`` (default x-z through the origin: the 633 belt's), the march
starts at ``--start`` (u, z) [m] (default just above the belt at the pulley's top). Then
``make cad PLANTS=chute_633`` builds the 633 curved inserts from the JSON
(tools/cad/chute_633.py: ``insert.swept`` and ``insert.simplified``).
"""

import argparse
import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

STATION_KEYS = (
    "s", "u", "z", "tangent_u", "tangent_z", "count", "speed", "mass_flow", "std", "p05",
    "p95", "lateral_centre", "lateral_std",
)  # fmt: skip
"""Per-station arrays of a stream (JSON ``stations``), in order."""


@dataclass
class Stream:
    """A stream's stations along its arc length, in the plane through ``origin`` [m] spanned
    by the horizontal unit ``direction`` and z. Arrays have shape [station_count]."""

    origin: np.ndarray
    """A point of the plane [m], vec3 (u = 0, z = 0 there)."""
    direction: np.ndarray
    """Horizontal unit vector of the plane's u axis, vec3."""
    s: np.ndarray
    """Arc length along the centreline from the first station [m]."""
    centre: np.ndarray
    """Centreline points (u, z) [m], shape [station_count, 2]."""
    tangent: np.ndarray
    """Unit direction of the mean velocity (u, z), shape [station_count, 2]."""
    count: np.ndarray
    """Particle samples in each station's slab."""
    speed: np.ndarray
    """Speed of the mean velocity [m/s]."""
    mass_flow: np.ndarray
    """Mass flow through the station [kg/s] (per snapshot pooled)."""
    std: np.ndarray
    """Standard deviation of the in-plane offsets normal to the centreline [m]."""
    p05: np.ndarray
    """5 % point of those offsets [m] (negative: the inner side)."""
    p95: np.ndarray
    """95 % point of those offsets [m] (positive: the outer side)."""
    lateral_centre: np.ndarray
    """Mean position across the plane [m] (along z x direction)."""
    lateral_std: np.ndarray
    """Standard deviation across the plane [m]."""
    meta: dict = field(default_factory=dict)
    """Run settings and extraction parameters (JSON ``run`` and ``extraction``)."""

    @property
    def normal(self) -> np.ndarray:
        """Unit normals (u, z) on the outer side: the tangent turned 90 deg anticlockwise."""
        return np.column_stack([-self.tangent[:, 1], self.tangent[:, 0]])

    def fit(self, degree: int = 4, spread_degree: int = 2, spacing: float = 0.01) -> "Centreline":
        """The stations smoothed for design: u(s) and z(s) fitted with polynomials of
        ``degree`` and the spread (std, 5 % and 95 % points) of ``spread_degree``, weighted by
        each station's sample count, evaluated every ``spacing`` [m] of arc length."""
        w = np.sqrt(np.maximum(self.count, 1.0))
        pu = np.polynomial.Polynomial.fit(self.s, self.centre[:, 0], degree, w=w)
        pz = np.polynomial.Polynomial.fit(self.s, self.centre[:, 1], degree, w=w)
        s = np.arange(self.s[0], self.s[-1] + 0.5 * spacing, spacing)
        d = np.column_stack([pu.deriv()(s), pz.deriv()(s)])
        tangent = d / np.linalg.norm(d, axis=1, keepdims=True)

        def smooth(values):
            p = np.polynomial.Polynomial.fit(self.s, values, spread_degree, w=w)
            return p(s)

        return Centreline(
            s=s,
            point=np.column_stack([pu(s), pz(s)]),
            tangent=tangent,
            std=smooth(self.std),
            p05=smooth(self.p05),
            p95=smooth(self.p95),
        )

    def to_dict(self) -> dict:
        """The stream as JSON-ready data (values rounded to 0.1 mm, 1e-5 or 0.01 kg/s)."""
        columns = {
            "s": self.s, "u": self.centre[:, 0], "z": self.centre[:, 1],
            "tangent_u": self.tangent[:, 0], "tangent_z": self.tangent[:, 1],
            "count": self.count, "speed": self.speed, "mass_flow": self.mass_flow,
            "std": self.std, "p05": self.p05, "p95": self.p95,
            "lateral_centre": self.lateral_centre, "lateral_std": self.lateral_std,
        }  # fmt: skip
        digits = {"count": 0, "tangent_u": 5, "tangent_z": 5, "speed": 3, "mass_flow": 2}
        stations = {
            k: [round(float(x), digits.get(k, 4)) for x in columns[k]] for k in STATION_KEYS
        }
        stations["count"] = [int(c) for c in stations["count"]]
        plane = {"origin": [float(x) for x in self.origin]}
        plane["direction"] = [float(x) for x in self.direction]
        return {**self.meta, "plane": plane, "units": "m, m/s, kg/s", "stations": stations}

    @classmethod
    def from_dict(cls, data: dict) -> "Stream":
        st = {k: np.asarray(data["stations"][k], float) for k in STATION_KEYS}
        meta = {k: v for k, v in data.items() if k not in ("plane", "stations", "units")}
        return cls(
            origin=np.asarray(data["plane"]["origin"], float),
            direction=np.asarray(data["plane"]["direction"], float),
            s=st["s"],
            centre=np.column_stack([st["u"], st["z"]]),
            tangent=np.column_stack([st["tangent_u"], st["tangent_z"]]),
            count=st["count"],
            speed=st["speed"],
            mass_flow=st["mass_flow"],
            std=st["std"],
            p05=st["p05"],
            p95=st["p95"],
            lateral_centre=st["lateral_centre"],
            lateral_std=st["lateral_std"],
            meta=meta,
        )

    def save(self, path) -> None:
        Path(path).write_text(json.dumps(self.to_dict(), indent=1) + "\n")

    @classmethod
    def load(cls, path) -> "Stream":
        return cls.from_dict(json.loads(Path(path).read_text()))


@dataclass
class Centreline:
    """A smoothed stream (``Stream.fit``) on a fine grid of arc length."""

    s: np.ndarray
    """Arc length [m], shape [n]."""
    point: np.ndarray
    """Centreline (u, z) [m], shape [n, 2]."""
    tangent: np.ndarray
    """Unit tangent (u, z), shape [n, 2]."""
    std: np.ndarray
    """Normal spread, standard deviation [m], shape [n]."""
    p05: np.ndarray
    """Inner edge: 5 % point of the normal offsets [m] (negative), shape [n]."""
    p95: np.ndarray
    """Outer edge: 95 % point of the normal offsets [m], shape [n]."""

    @property
    def normal(self) -> np.ndarray:
        """Outer unit normals (u, z), shape [n, 2]."""
        return np.column_stack([-self.tangent[:, 1], self.tangent[:, 0]])

    def at(self, s: float) -> dict:
        """Point, tangent, normal and spread at arc length ``s`` [m] (interpolated)."""
        if not self.s[0] - 1e-9 <= s <= self.s[-1] + 1e-9:
            raise ValueError(f"arc length {s:.3f} m is outside the stream (0-{self.s[-1]:.3f})")
        pick = {
            "point": self.point, "tangent": self.tangent, "std": self.std, "p05": self.p05,
            "p95": self.p95,
        }  # fmt: skip
        out = {}
        for k, v in pick.items():
            out[k] = (
                np.interp(s, self.s, v)
                if v.ndim == 1
                else np.array([np.interp(s, self.s, v[:, j]) for j in range(v.shape[1])])
            )
        t = out["tangent"] / np.linalg.norm(out["tangent"])
        out["tangent"], out["normal"] = t, np.array([-t[1], t[0]])
        return out

    def signed_distance(self, points) -> tuple[np.ndarray, np.ndarray]:
        """Signed distance [m] of points (u, z) from the centreline (positive on the outer
        side) and the arc length [m] of the nearest centreline point, each shape [k]."""
        points = np.atleast_2d(np.asarray(points, float))
        a, b = self.point[:-1], self.point[1:]
        ab = b - a
        length2 = np.sum(ab * ab, axis=1)
        rel = points[:, None, :] - a[None]
        t = np.clip(np.sum(rel * ab[None], axis=2) / length2[None], 0.0, 1.0)
        nearest = a[None] + t[..., None] * ab[None]
        dist = np.linalg.norm(points[:, None, :] - nearest, axis=2)
        k = np.argmin(dist, axis=1)
        rows = np.arange(len(points))
        s = self.s[k] + t[rows, k] * (self.s[k + 1] - self.s[k])
        normal = self.normal[k]
        sign = np.sign(np.sum((points - nearest[rows, k]) * normal, axis=1))
        return sign * dist[rows, k], s


def _plane_frame(origin, direction) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    origin = np.asarray(origin, float)
    d = np.asarray(direction, float).copy()
    d[2] = 0.0
    if np.linalg.norm(d) < 1e-9:
        raise ValueError("the plane's direction must have a horizontal component")
    d /= np.linalg.norm(d)
    lateral = np.cross([0.0, 0.0, 1.0], d)
    return origin, d, lateral


def _weighted_quantile(x: np.ndarray, w: np.ndarray, q: float) -> float:
    order = np.argsort(x)
    xs, ws = x[order], w[order]
    c = np.cumsum(ws) - 0.5 * ws
    return float(np.interp(q, c / ws.sum(), xs))


def extract(
    positions,
    velocities,
    start,
    *,
    origin=(0.0, 0.0, 0.0),
    direction=(1.0, 0.0, 0.0),
    masses=None,
    snapshots: int = 1,
    step: float = 0.05,
    window: float = 0.3,
    max_angle_deg: float = 30.0,
    min_count: int = 20,
    end_fraction: float = 0.3,
    max_length: float = 5.0,
    turn_noise_deg: float = 2.0,
    gravity: float = 9.81,
) -> Stream:
    """The stream's centreline and spread from pooled particle samples (see the module).

    Args:
        positions: particle centres [m], shape [k, 3] (all snapshots pooled).
        velocities: their velocities [m/s], shape [k, 3].
        start: (u, z) [m] in the plane where the stream begins (a point on its centreline,
            e.g. just above the belt at the pulley's top).
        origin, direction: the plane (a point and its horizontal u axis).
        masses: particle masses [kg], shape [k] (default: equal).
        snapshots: how many snapshots were pooled (the mass flow is per snapshot).
        step: station spacing along the arc [m]; also the slab's thickness.
        window: half-width [m] of the slab across the stream (in the plane).
        max_angle_deg: a sample belongs to the stream when its velocity is within this of
            the station's mean direction.
        min_count, end_fraction, max_length, turn_noise_deg: where the march ends (see
            the module).
        gravity: its magnitude [m/s^2] (z is up), for the free stream's largest turn.
    """
    origin, d, lateral = _plane_frame(origin, direction)
    p = np.asarray(positions, float) - origin
    v = np.asarray(velocities, float)
    q = np.column_stack([p @ d, p[:, 2]])
    vq = np.column_stack([v @ d, v[:, 2]])
    y = p @ lateral
    m = np.ones(len(q)) if masses is None else np.asarray(masses, float)
    speed = np.linalg.norm(vq, axis=1)
    cos_max = math.cos(math.radians(max_angle_deg))
    point = np.asarray(start, float)
    near = (np.linalg.norm(q - point, axis=1) < window) & (speed > 0.0)
    if near.sum() < min_count:
        raise ValueError(f"fewer than {min_count} samples within {window} m of the start")
    tangent = np.average(vq[near], axis=0, weights=m[near])
    tangent /= np.linalg.norm(tangent)

    def slab(point, tangent):
        rel = q - point
        normal = np.array([-tangent[1], tangent[0]])
        a, b = rel @ tangent, rel @ normal
        along = vq @ tangent
        sel = (np.abs(a) <= 0.5 * step) & (np.abs(b) <= window) & (along >= cos_max * speed)
        return sel & (speed > 0.0), b

    rows = []
    peak, s, end = 0.0, 0.0, "max_length"
    for _ in range(int(max_length / step) + 1):
        previous = tangent
        for _ in range(3):  # the slab re-centred and re-aimed on its own samples
            sel, b = slab(point, tangent)
            if sel.sum() < min_count:
                break
            point = point + np.average(b[sel], weights=m[sel]) * np.array(
                [-tangent[1], tangent[0]]
            )
            mean_v = np.average(vq[sel], axis=0, weights=m[sel])
            tangent = mean_v / np.linalg.norm(mean_v)
        sel, b = slab(point, tangent)
        if sel.sum() < min_count:
            end = "min_count"
            break
        w, off = m[sel], b[sel]
        flow = float(np.sum(w * (vq[sel] @ tangent)) / step / snapshots)
        if flow < end_fraction * peak:
            end = "end_fraction"
            break
        if rows:
            sine = previous[0] * tangent[1] - previous[1] * tangent[0]
            turn = math.degrees(abs(math.atan2(sine, previous @ tangent)))
            v_prev = rows[-1]["speed"]
            free = math.degrees(2.0 * gravity * abs(previous[0]) / v_prev**2 * step)
            if turn > free + turn_noise_deg:
                end = "turn"
                break
        peak = max(peak, flow)
        if rows:
            s += float(np.linalg.norm(point - rows[-1]["centre"]))
        mean_v = np.average(vq[sel], axis=0, weights=w)
        mean_off = np.average(off, weights=w)
        lat = np.average(y[sel], weights=w)
        rows.append(
            {
                "s": s,
                "centre": point.copy(),
                "tangent": tangent.copy(),
                "count": float(sel.sum()),
                "speed": float(np.linalg.norm(mean_v)),
                "mass_flow": flow,
                "std": math.sqrt(np.average((off - mean_off) ** 2, weights=w)),
                "p05": _weighted_quantile(off, w, 0.05),
                "p95": _weighted_quantile(off, w, 0.95),
                "lateral_centre": lat,
                "lateral_std": math.sqrt(np.average((y[sel] - lat) ** 2, weights=w)),
            }
        )
        if s + step > max_length:
            break
        point = point + step * tangent
    if len(rows) < 3:
        raise ValueError(f"the stream ended after {len(rows)} station(s)")

    def col(k):
        return np.array([r[k] for r in rows])

    extraction = {
        "start": [float(x) for x in start], "step": step, "window": window,
        "max_angle_deg": max_angle_deg, "min_count": min_count,
        "end_fraction": end_fraction, "max_length": max_length,
        "turn_noise_deg": turn_noise_deg, "samples": int(len(q)),
        "snapshots": int(snapshots), "end": end,
    }  # fmt: skip
    return Stream(
        origin=origin, direction=d, s=col("s"), centre=col("centre"),
        tangent=col("tangent"), count=col("count"), speed=col("speed"),
        mass_flow=col("mass_flow"), std=col("std"), p05=col("p05"), p95=col("p95"),
        lateral_centre=col("lateral_centre"), lateral_std=col("lateral_std"),
        meta={"extraction": extraction},
    )  # fmt: skip


def sample_run(twin, warm_up: float, duration: float, every: float) -> dict:
    """Run ``twin`` for ``warm_up`` simulated seconds, then sample the particles every
    ``every`` seconds for ``duration``: positions [m], velocities [m/s] and masses [kg] of
    all snapshots pooled, and the snapshot count."""
    twin.run(warm_up)
    pos, vel, mass = [], [], []
    count = max(int(round(duration / every)), 1)
    for _ in range(count):
        twin.run(every)
        p = twin.particles()
        pos.append(p["position"])
        vel.append(p["velocity"])
        mass.append(p["mass"])
    return {
        "positions": np.concatenate(pos),
        "velocities": np.concatenate(vel),
        "masses": np.concatenate(mass),
        "snapshots": count,
    }


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(
        prog="python -m dem_twin.design.stream",
        description="Measure a transfer's stream (centreline and spread) from a steady run.",
    )
    parser.add_argument("scene", help="scene YAML file")
    parser.add_argument("--out", required=True, help="JSON file to write")
    parser.add_argument("--warm-up", type=float, default=3.0, help="simulated s before sampling")
    parser.add_argument("--duration", type=float, default=2.0, help="simulated s sampled")
    parser.add_argument("--every", type=float, default=0.02, help="s between snapshots")
    parser.add_argument("--device", default="cpu")
    parser.add_argument("--start", type=float, nargs=2, default=(0.0, 0.03), help="u z [m]")
    parser.add_argument("--origin", type=float, nargs=3, default=(0.0, 0.0, 0.0))
    parser.add_argument("--direction", type=float, nargs=3, default=(1.0, 0.0, 0.0))
    parser.add_argument("--step", type=float, default=0.05)
    parser.add_argument("--window", type=float, default=0.3)
    parser.add_argument("--samples", help="also keep the pooled samples here (.npz)")
    parser.add_argument(
        "--from-samples", help="extract from samples kept by an earlier run (no new run)"
    )
    args = parser.parse_args(argv)
    if args.from_samples:
        kept = np.load(args.from_samples)
        samples = {k: kept[k] for k in ("positions", "velocities", "masses")}
        samples["snapshots"] = int(kept["snapshots"])
        run = json.loads(str(kept["run"]))
    else:
        samples, run = _run(args)
        if args.samples:
            np.savez_compressed(args.samples, **samples, run=json.dumps(run))
    stream = extract(
        samples["positions"], samples["velocities"], args.start, origin=args.origin,
        direction=args.direction, masses=samples["masses"], snapshots=samples["snapshots"],
        step=args.step, window=args.window,
    )  # fmt: skip
    stream.meta["run"] = run
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    stream.save(out)
    print(
        f"{out}: {len(stream.s)} stations over {stream.s[-1]:.2f} m (ended by "
        f"{stream.meta['extraction']['end']}) from {samples['snapshots']} snapshots "
        f"({len(samples['positions'])} samples), mass flow "
        f"{np.median(stream.mass_flow) * 3.6:.0f} t/h, spread (std) "
        f"{stream.std.min() * 1e3:.0f}-{stream.std.max() * 1e3:.0f} mm"
    )


def _run(args) -> tuple[dict, dict]:
    """The steady run ``args`` asks for: its pooled samples and its settings."""
    from dem_twin.twin import Twin

    twin = Twin(args.scene, device=args.device)
    began = time.perf_counter()
    samples = sample_run(twin, args.warm_up, args.duration, args.every)
    wall = time.perf_counter() - began
    d = twin.diagnostics()
    belts = {w.name: twin.belt_speed(w.name) for w in twin.scene.walls if w.kind == "belt"}
    feeders = {
        f.spec.name: {
            "mass_flow_t_h": round(twin.feed_rate(f.spec.name) * 3.6, 3),
            "seed": f.spec.seed,
        }
        for f in twin.feeders
    }
    run = {
        "scene": Path(args.scene).as_posix(), "device": args.device,
        "warm_up_s": args.warm_up, "sampled_s": args.duration, "every_s": args.every,
        "dt_s": twin.dt, "wall_s": round(wall, 1), "feeders": feeders,
        "seed_count": len({f.spec.seed for f in twin.feeders}), "belt_speeds": belts,
        "lost_kg": d["lost_mass"],
        "anomalies": {k: v for k, v in d["anomalies"].items() if k != "first_events"},
    }  # fmt: skip
    print(f"ran {args.scene}: {args.warm_up + args.duration:g} s simulated in {wall:.0f} s")
    return samples, run


if __name__ == "__main__":
    main()
