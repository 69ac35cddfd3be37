"""An offline run of a scene (``dem-twin run``; each case of ``dem-twin sweep``): the twin
stepped for a simulated duration in report-sized parts, each part's frame written to the run
folder's files, an MCAP recording and a rerun recording, as asked; or the worlds of a batch
(``worlds.Worlds``), each into files and a recording of its own."""

import time
from collections.abc import Callable


class ResumeError(ValueError):
    """A run asked to go on from a checkpoint that cannot: none, or one of another run."""


class _Sinks:
    """Where one twin's parts go: the run folder's files, an MCAP and a rerun recording."""

    def __init__(self, twin, scene_path, part: float, device: str, out, steady_after, record, rrd):
        self.twin, self.out, self.rrd = twin, out, rrd
        self.files = self.recording = self.view = None
        if out is not None:
            from .sinks.files import FileSink

            self.files = FileSink(out, steady_after)
            self.files.open(twin.sink_meta())
        if record is not None:
            from .sinks.mcap_run import OfflineRecording

            self.recording = OfflineRecording(record, scene_path, twin, part, device)
        if rrd is not None:
            from .sinks.rerun_view import RerunSink

            self.view = RerunSink(rrd)
            self.view.open(twin.sink_meta())

    def write(self, begin: float) -> dict:
        """The part that ended now (from ``begin`` [s]) written; returns its diagnostics."""
        twin = self.twin
        if self.files is None and self.recording is None and self.view is None:
            return twin.diagnostics()
        frame = twin.frame()  # reads (and resets) the diagnostics' window maxima
        if self.files is not None:
            self.files.write(frame)
        if self.recording is not None:
            self.recording.write(frame, begin, twin.time)
        if self.view is not None:
            self.view.write({**frame, "particles": twin.particles()})
        return frame["diagnostics"]

    def saved(self) -> tuple[dict | None, dict]:
        """The files so far, for the run's checkpoint: JSON values (None without files) and
        arrays named ``files.*`` (``Twin.save_checkpoint``'s extra)."""
        if self.files is None:
            return None, {}
        held, start = self.files.snapshot()
        return held, {f"files.{k}": v for k, v in start.items()}

    def restore(self, extra: dict) -> None:
        """Continue the files from a checkpoint's ``saved``."""
        if self.files is not None:
            prefix = "files."
            start = {k[len(prefix) :]: v for k, v in extra.items() if k.startswith(prefix)}
            self.files.restore(extra["host"]["files"], start)

    def close(self, summary: dict) -> dict:
        if self.files is not None:
            summary["run"] = self.files.close()
            summary["outputs"] = summary["run"]["files"]
            summary["output_dir"] = str(self.out)
        if self.recording is not None:
            summary["recording"] = str(self.recording.close())
        if self.view is not None:
            self.view.close()
            summary["rrd"] = str(self.rrd)
        return summary


def run_offline(
    twin,
    scene_path,
    duration: float,
    device: str,
    report_every: float = 0.5,
    out=None,
    steady_after: float = 0.0,
    record=None,
    rrd=None,
    progress: Callable[[str], None] | None = print,
    checkpoint=None,
    on_part: Callable[[object], None] | None = None,
    resume: bool = False,
    checkpoint_every: float = 0.0,
) -> dict:
    """Run ``twin`` (loaded from ``scene_path``) for ``duration`` simulated seconds and return
    the run's summary (with the file sink's summary under ``run`` when ``out`` is given). The
    real-time factor leaves out the first step, which compiles the kernels (``first_step_s``).

    Args:
        report_every: simulated seconds per part (one frame, one progress line each).
        out: folder for grids, wear, flows, maps and summary.json (``FileSink``).
        steady_after: the file sink's summary figures cover only the time after this [s].
        record: MCAP path ("" for bags/dem_twin_<UTC time>.mcap), replayable.
        rrd: rerun recording path.
        progress: called with one line per part (None: quiet).
        checkpoint: write a checkpoint here after each part (``Twin.save_checkpoint``): a run
            that dies is continued from its last part with ``Twin(..., checkpoint=)``.
        on_part: called with the twin after each part (a study sampling the particles),
            before the part's checkpoint.
        resume: ``twin`` continues a checkpoint that a run of this duration and these parts
            wrote (``Twin(..., checkpoint=)``): the run goes on to its end, the parts done
            skipped and the files carried on from the checkpoint (what they held at it), as
            if it had never stopped; ``wall_before_s`` in the summary is the wall time its
            earlier pieces took. Without it, a twin from a checkpoint runs ``duration`` more.
        checkpoint_every: wall seconds at least between two checkpoints (0: after every part;
            the last part's is always written): a checkpoint copies the whole state to the
            host and to disk, hundreds of MB for a plant run.
    """
    reports = max(int(round(duration / report_every)), 1)
    sinks = _Sinks(twin, scene_path, duration / reports, device, out, steady_after, record, rrd)
    parts = None if on_part is None else [on_part]
    plan = None
    if resume:
        plan = _resumed_plan(twin, twin.steps_for(duration), reports)
        sinks.restore(twin.resumed_extra)
    return _run([sinks], duration, device, reports, progress, checkpoint, parts, plan,
                checkpoint_every)[0]  # fmt: skip


def _resumed_plan(twin, total: int, reports: int) -> dict:
    """The plan (first step, steps, parts, wall so far) of the run whose checkpoint ``twin``
    continues, checked against the run asked for."""
    held = (twin.resumed_extra or {}).get("host") or {}
    plan = held.get("run")
    if plan is None:
        raise ResumeError("resume: the twin did not start from a checkpoint of an offline run")
    if (plan["total"], plan["reports"]) != (total, reports):
        raise ResumeError(
            f"resume: the checkpoint's run was {plan['total']} steps in {plan['reports']} parts, "
            f"not {total} in {reports}: give its duration and parts"
        )
    if twin.state.step_count >= plan["first"] + total:
        raise ResumeError(
            f"resume: the checkpoint is at the run's end (t = {twin.time:.6g} s), nothing is "
            "left to run (the run stopped while writing its files): run it again"
        )
    return plan


def run_worlds_offline(
    worlds, scene_paths, duration: float, device: str, report_every: float, outs, steady_after,
    records, progress: Callable[[str], None] | None = None,
    on_parts: list[Callable[[object], None] | None] | None = None,
) -> list[dict]:  # fmt: skip
    """Run the worlds of ``worlds`` (a ``worlds.Worlds`` of the scenes at ``scene_paths``)
    together for ``duration`` simulated seconds, each world's parts into its own folder of
    ``outs`` and recording of ``records`` (None: none), as ``run_offline`` runs one twin;
    returns each world's summary (one wall clock: the real-time factor is each world's).
    ``progress``: one line a part, world 0's; ``on_parts``: one callable per world (or None),
    called with the world's twin after each part."""
    reports = max(int(round(duration / report_every)), 1)
    sinks = [
        _Sinks(t, path, duration / reports, device, out, steady_after, record, None)
        for t, path, out, record in zip(worlds, scene_paths, outs, records, strict=True)
    ]
    return _run(sinks, duration, device, reports, progress, None, on_parts)


def _run(sinks: list[_Sinks], duration, device, reports, progress, checkpoint, on_parts,
         plan: dict | None = None, checkpoint_every: float = 0.0):  # fmt: skip
    """The parts of an offline run of the twins of ``sinks`` (one twin, or the worlds of one
    batch, which advance together); ``on_parts``: one callable (or None) per sink; ``plan``:
    the run a checkpoint continues (``_resumed_plan``), its parts done skipped;
    ``checkpoint_every``: wall seconds at least between checkpoints (the last part's is
    always written)."""
    twin = sinks[0].twin
    began = time.perf_counter()
    total, first = twin.steps_for(duration), twin.state.step_count
    wall_before = 0.0
    if plan is not None:
        first, wall_before = int(plan["first"]), float(plan["wall_s"])
    ends = [first + total * (k + 1) // reports for k in range(reports)]
    todo = [k for k, end in enumerate(ends) if end > twin.state.step_count]
    # The first step compiles (or loads) every kernel: timed apart, so the real-time factor
    # is the simulation's own. The parts end where they would without it.
    start = time.perf_counter()
    twin.step(min(ends[-1] - twin.state.step_count, 1))
    compile_s = time.perf_counter() - start
    start = saved_at = time.perf_counter()
    simulated_from = twin.time
    for k in todo:
        begin = twin.time if k else first * twin.dt
        twin.step(ends[k] - twin.state.step_count)
        d = [s.write(begin) for s in sinks][0]
        for s, on_part in zip(sinks, on_parts or [None] * len(sinks), strict=True):
            if on_part is not None:
                on_part(s.twin)
        due = time.perf_counter() - saved_at >= checkpoint_every or k == todo[-1]
        if checkpoint is not None and due:
            files, arrays = sinks[0].saved()
            run = {"first": first, "total": total, "reports": reports,
                   "wall_s": wall_before + time.perf_counter() - began}  # fmt: skip
            twin.save_checkpoint(checkpoint, {"host": {"run": run, "files": files}, **arrays})
            saved_at = time.perf_counter()
        if progress is not None:
            outflow = sum(d["outlet_mass"].values())
            progress(
                f"t {twin.time:6.2f} s | {d['particle_count']:6d} particles | "
                f"KE {d['kinetic_energy']:8.2f} J | out {outflow:8.2f} kg | "
                f"max overlap {d['max_overlap_ratio']:.3f} r | "
                f"wall {time.perf_counter() - start:6.1f} s"
            )
    wall = time.perf_counter() - start
    summaries = []
    for s in sinks:
        t = s.twin
        d = t.diagnostics()
        summary = {
            "scene": t.scene.name,
            "device": device,
            "simulated_s": t.time,
            "wall_s": wall,
            "first_step_s": compile_s,
            "real_time_factor": (t.time - simulated_from) / wall,
            "steps": t.state.step_count,
            "dt_s": t.dt,
            "particles": d["particle_count"],
            "inserted_kg": d["inserted_mass"],
            "outlet_kg": d["outlet_mass"],
            "lost_kg": d["lost_mass"],
            "rebuilds": d["rebuilds"],
            "anomalies": d["anomalies"],
        }
        if plan is not None:
            summary["wall_before_s"] = wall_before
        if len(sinks) > 1:
            summary["worlds"] = len(sinks)
        summaries.append(s.close(summary))
    return summaries
