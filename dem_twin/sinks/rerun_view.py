"""Frames to the rerun viewer: a live stream served on a local port and/or an .rrd file.

What a plant engineer watches: the chute's walls coloured per surface patch (50 mm by default)
by the impact energy it has taken (per square metre, cumulative, log scale, the range set by
the chute's walls, not the belts), the particles coloured by speed, the
microphones, and time series of the plant inputs, the sound levels and the real-time factor,
with a text log of the twin's events. Simulated time is the ``sim_time`` duration timeline.
The other worlds of a live batch (``worlds``) get a 3D view each, side by side with the
first's (``/world_<k>``), and their sound levels on the same plots (``/sound/world_<k>/``).

The server binds to 127.0.0.1 unless told otherwise: it is a network service.
"""

from pathlib import Path

import matplotlib
import numpy as np
import rerun as rr
import rerun.blueprint as rrb

TIMELINE = "sim_time"


#: The plant inputs (``/inputs/<name>``, as the live loop names them), each on its own axis.
INPUTS = {"belt_speed": "belt speed [m/s]", "moisture": "moisture [wt %]",
          "feed_rate": "feed rate [t/h]"}  # fmt: skip


def blueprint(worlds: tuple[str, ...] = ()) -> rrb.Blueprint:
    """3D view of the chute (and of each other world's, named ``worlds``, side by side)
    beside the time series (each plant input on its own axis) and the log; the time cursor
    follows the newest data, so a loaded recording opens at its end."""
    chute = rrb.Spatial3DView(origin="/chute", name="chute")
    if worlds:
        others = [
            rrb.Spatial3DView(origin=f"/world_{k}", name=name)
            for k, name in enumerate(worlds, start=1)
        ]
        chute = rrb.Horizontal(chute, *others)
    return rrb.Blueprint(
        rrb.Horizontal(
            chute,
            rrb.Vertical(
                *(rrb.TimeSeriesView(origin=f"/inputs/{k}", name=v) for k, v in INPUTS.items()),
                rrb.TimeSeriesView(origin="/sound", name="sound level [dB]"),
                rrb.TimeSeriesView(origin="/sound_a", name="sound level [dB(A)]"),
                rrb.BarChartView(origin="/sound_bands", name="octave bands 63 Hz-8 kHz [dB]"),
                rrb.TimeSeriesView(origin="/twin", name="real-time factor"),
                rrb.TimeSeriesView(origin="/liner", name="first liner through [days]"),
                rrb.TextLogView(origin="/log", name="log"),
            ),
            column_shares=[3 + 2 * len(worlds), 2],
        ),
        rrb.TimePanel(state="collapsed", timeline=TIMELINE, play_state="following"),
        collapse_panels=True,
    )


def colours(values: np.ndarray, cmap: str = "inferno", top: float | None = None) -> np.ndarray:
    """RGBA [0-255] for non-negative values on a log scale over three decades below ``top``
    (default the largest; zero: the colormap's bottom, kept off black so bare walls stay
    visible on the viewer's dark background)."""
    values = np.asarray(values, float)
    if top is None:
        top = values.max() if values.size else 0.0
    top = top if top > 0 else 1.0
    scaled = np.clip(np.log10(np.maximum(values, top * 1e-3) / top) / 3.0 + 1.0, 0.0, 1.0)
    scaled[values <= 0] = 0.0
    return (matplotlib.colormaps[cmap](0.15 + 0.85 * scaled) * 255).astype(np.uint8)


class RerunSink:
    """Streams frames to rerun (and the other worlds' of a live batch beside them).

    Args:
        rrd: file to save the recording to (None: none).
        port: gRPC port to serve viewers on (None: no server). Connect with
            ``rerun rerun+http://127.0.0.1:PORT/proxy``.
        bind: address the server listens on.
        max_particles: most particles logged per frame (a deterministic subsample beyond).
    """

    def __init__(
        self,
        rrd: Path | None = None,
        port: int | None = None,
        bind: str = "127.0.0.1",
        max_particles: int = 100_000,
        recording_id: str | None = None,
    ):
        if rrd is None and port is None:
            raise ValueError("a rerun sink needs an .rrd file, a port, or both")
        self.rrd, self.port, self.bind = (Path(rrd) if rrd else None), port, bind
        self.max_particles = int(max_particles)
        self.rec = rr.RecordingStream("dem_twin", recording_id=recording_id)
        self.meta: dict = {}
        self._anomaly_counts: tuple = ()

    takes_worlds = True
    """``open`` and ``write`` take the other worlds' too (``Recorder`` passes them)."""

    def open(self, meta: dict, others: list[dict] = ()) -> None:
        """``meta``: ``Twin.sink_meta()`` (triangles, areas, microphones and their positions);
        ``others``: the other worlds' (a live batch's worlds 1, 2, ...)."""
        self.meta = meta
        sinks = []
        if self.rrd is not None:
            self.rrd.parent.mkdir(parents=True, exist_ok=True)
            sinks.append(rr.FileSink(str(self.rrd)))
        if self.port is not None:
            sinks.append(rr.GrpcServerSink(bind_ip=self.bind, port=int(self.port)))
        names = tuple(m["scene"] for m in others)
        self.rec.set_sinks(*sinks, default_blueprint=blueprint(names))
        rec = self.rec
        rec.log("/", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        # At sim_time 0, so that the log view (on sim_time) shows it and the bare walls below.
        rec.set_time(TIMELINE, duration=0.0)
        rec.log("/log", rr.TextLog(f"scene {meta['scene']}", level="INFO"))
        self._walls = [
            _Walls(self.rec, m, "/chute" if k == 0 else f"/world_{k}")
            for k, m in enumerate([meta, *others])
        ]
        for k, m in enumerate(others, start=1):
            rec.log("/log", rr.TextLog(f"world {k}: scene {m['scene']}", level="INFO"))

    def write(self, frame: dict, others: list[dict] = ()) -> None:
        """One frame: ``Twin.frame()``, plus optional ``particles`` (``Twin.particles()``),
        ``inputs`` {name: value} and ``rates`` {name: value} (the live loop adds those); and
        the other worlds' frames of the same window (each with optional ``particles``)."""
        rec = self.rec
        rec.set_time(TIMELINE, duration=float(frame["time"]))
        for k, (walls, world) in enumerate(zip(self._walls, [frame, *others], strict=True)):
            walls.colour(world.get("sensors"))
            particles = world.get("particles")
            if particles is not None and len(particles["position"]):
                self._log_particles(particles, walls.path)
            tag = f"world_{k}/" if k else ""
            for name, level in world.get("sound_levels", {}).items():
                if np.isfinite(level):
                    rec.log(f"/sound/{tag}{name}", rr.Scalars(float(level)))
            for name, level in world.get("sound_levels_a", {}).items():
                if np.isfinite(level):
                    rec.log(f"/sound_a/{tag}{name}", rr.Scalars(float(level)))
        for name, bands in frame.get("sound_bands", {}).items():
            # The octave spectrum, 63 Hz to 8 kHz (meta sound_band_hz), a bar per band.
            levels = np.nan_to_num(np.asarray(bands, float), neginf=0.0).clip(min=0.0)
            rec.log(f"/sound_bands/{name}", rr.BarChart(levels))
        for name, value in frame.get("inputs", {}).items():
            rec.log(f"/inputs/{name}", rr.Scalars(float(value)))
        for name, value in frame.get("rates", {}).items():
            rec.log(f"/twin/{name}", rr.Scalars(float(value)))
        anomalies = frame.get("diagnostics", {}).get("anomalies")
        if anomalies is not None:
            self._log_anomalies(anomalies)
        if frame.get("liner_life") is not None:
            self._log_liner(frame["liner_life"])

    def _log_liner(self, life: dict) -> None:
        """The liners' remaining life (``liner.WearLedger.life``, the node adds it): the days
        until the first patch wears through, at the current and at the mean rate, and a
        marker on that patch."""
        first = life["first"]
        if first < 0:
            return
        for key in ("days_current", "days_mean"):
            self.rec.log(f"/liner/{key}", rr.Scalars(float(life[key][first])))
        centre = np.asarray(self.meta["patches"]["centre"], np.float32)[first]
        days = float(life["days_current"][first])
        self.rec.log(
            "/chute/liner_first",
            rr.Points3D([centre], radii=0.05, colors=[255, 60, 60],
                        labels=[f"liner through in {days:.0f} days"]),
        )  # fmt: skip

    def _log_anomalies(self, anomalies: dict) -> None:
        """The run's anomalies (``health.AnomalyLog.summary``) to the log, as warnings, each
        time a count grows."""
        from ..health import anomaly_lines

        counts = tuple(v for k, v in sorted(anomalies.items()) if isinstance(v, int | float))
        if counts == self._anomaly_counts:
            return
        self._anomaly_counts = counts
        for line in anomaly_lines(anomalies, self.meta.get("overlap_limit", 0.5)):
            self.log_text(f"anomaly: {line.strip()}", "WARN")

    def _log_particles(self, particles: dict, path: str = "/chute") -> None:
        position, radius = particles["position"], particles["radius"]
        speed = np.linalg.norm(particles["velocity"], axis=1)
        stride = max(1, int(np.ceil(len(position) / self.max_particles)))
        keep = slice(None, None, stride)
        top = max(float(speed.max()), 1e-6)
        rgba = (matplotlib.colormaps["viridis"](speed[keep] / top) * 255).astype(np.uint8)
        self.rec.log(
            f"{path}/particles",
            rr.Points3D(
                np.array(position[keep], np.float32),  # copies: the caller may reuse arrays
                radii=np.array(radius[keep], np.float32),
                colors=rgba,
            ),
        )

    def log_text(self, text: str, level: str = "INFO") -> None:
        """An event for the viewer's log (input rejections, warnings)."""
        self.rec.log("/log", rr.TextLog(text, level=level))

    def close(self) -> None:
        """Flush everything to the file and the server, and finish the file."""
        self.rec.flush(timeout_sec=10.0)
        self.rec.disconnect()


class _Walls:
    """One world's walls in the viewer: cut to patch size (``Twin.patch_meta``) and logged
    once (static) under ``path``, each window updating only the colours, one per surface
    patch; its microphones beside them."""

    def __init__(self, rec, meta: dict, path: str):
        self.rec, self.path = rec, path
        patches = meta.get("patches") or {"display_faces": [], "display_patch": [], "area": [],
                                           "wall": [], "wall_kinds": []}  # fmt: skip
        faces = np.asarray(patches["display_faces"], int).reshape(-1, 3)
        self.face_patch = np.asarray(patches["display_patch"], int)
        kinds = np.array(patches["wall_kinds"] or [""])[np.asarray(patches["wall"], int)]
        self.chute = kinds == "mesh"  # belts do not set the colour range
        self.area = np.maximum(np.asarray(patches["area"], float), 1e-12)
        if len(faces):
            vertices = np.asarray(patches["display_vertices"], np.float32)[faces].reshape(-1, 3)
            indices = np.arange(len(vertices), dtype=np.uint32).reshape(-1, 3)
            rec.log(
                f"{path}/walls",
                rr.Mesh3D(vertex_positions=vertices, triangle_indices=indices),
                static=True,
            )
            self._log(np.zeros(len(self.area)))
        positions = meta.get("microphone_positions", [])
        if positions:
            rec.log(
                f"{path}/microphones",
                rr.Points3D(
                    np.array(positions, np.float32),
                    radii=0.08,
                    colors=[80, 160, 255],
                    labels=list(meta["microphones"]),
                ),
                static=True,
            )

    def colour(self, sensors: dict | None) -> None:
        """The walls coloured by the impact energy per square metre taken so far."""
        if sensors is not None and len(self.face_patch):
            energy = sensors["cumulative"]["patch_impact_energy"][: len(self.area)]
            self._log(np.array(energy, float) / self.area)

    def _log(self, per_patch: np.ndarray) -> None:
        ranged = np.where(self.chute, per_patch, 0.0)
        rgba = colours(np.append(per_patch, 0.0), top=float(ranged.max(initial=0.0)))
        face = rgba[np.where(self.face_patch >= 0, self.face_patch, len(per_patch))]
        self.rec.log(
            f"{self.path}/walls", rr.Mesh3D.from_fields(vertex_colors=np.repeat(face, 3, 0))
        )
