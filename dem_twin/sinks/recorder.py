"""The sinks one run writes to, opened, fed and closed together. A sink that fails is logged
and dropped: the run, and the other sinks, go on."""

import logging
from pathlib import Path

log = logging.getLogger(__name__)


class Recorder:
    """Files (``record_dir``) and the rerun viewer (``view_rrd`` and/or ``view_port``)."""

    def __init__(
        self,
        record_dir: str | Path | None = None,
        view_rrd: str | Path | None = None,
        view_port: int = 0,
        view_bind: str = "127.0.0.1",
        view_max_particles: int = 100_000,
    ):
        self.sinks = []
        if record_dir:
            from .files import FileSink

            self.sinks.append(FileSink(Path(record_dir)))
        if view_rrd or view_port:
            from .rerun_view import RerunSink

            self.sinks.append(
                RerunSink(view_rrd or None, view_port or None, view_bind, view_max_particles)
            )
        self.wants_particles = bool(view_rrd or view_port) and view_max_particles > 0

    def __bool__(self) -> bool:
        return bool(self.sinks)

    def _each(self, what: str, call) -> None:
        for sink in list(self.sinks):
            try:
                call(sink)
            except Exception as exc:  # noqa: BLE001 (a sink must never stop the run)
                log.error("%s %s failed, sink dropped: %s", type(sink).__name__, what, exc)
                self.sinks.remove(sink)

    def open(self, meta: dict, others: list[dict] = ()) -> None:
        """``others``: the other worlds' ``sink_meta()`` (for the sinks that show worlds)."""
        self._each("open", lambda s: s.open(meta, others) if _worlds(s) else s.open(meta))

    def write(self, frame: dict, others: list[dict] = ()) -> None:
        """``others``: the other worlds' frames of the window (for the sinks that show them)."""
        self._each("write", lambda s: s.write(frame, others) if _worlds(s) else s.write(frame))

    def log_text(self, text: str, level: str = "INFO") -> None:
        self._each("log", lambda s: s.log_text(text, level) if hasattr(s, "log_text") else None)

    def close(self) -> list[str]:
        """Close every sink; returns what each wrote."""
        done = []

        def close(sink):
            if getattr(sink, "last", True) is None:
                return  # a file sink that never got a window has nothing to write
            result = sink.close()
            out = getattr(sink, "out", None) or getattr(sink, "rrd", None)
            files = len(result["files"]) if isinstance(result, dict) else 1
            done.append(f"{type(sink).__name__}: {files} file(s) in {out}" if out else "served")

        self._each("close", close)
        self.sinks = []
        return done


def _worlds(sink) -> bool:
    return getattr(sink, "takes_worlds", False)
