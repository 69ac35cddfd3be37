"""Output sinks: each has ``open(meta)``, ``write(frame)`` and ``close()`` and works on the
twin's host-side frames only (never on device arrays)."""
