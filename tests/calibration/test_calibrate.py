"""The calibration search converges on a noisy, monotone angle-versus-friction relation and
writes the library entry (heaps replaced by a known synthetic relation: the reference)."""

import numpy as np
import yaml

from dem_twin.calibration import calibrate as cal
from dem_twin.calibration.fit import FlankFit, HeapFit


class _FakeResult:
    def __init__(self, angle):
        flank = FlankFit(np.tan(np.radians(angle)), 0.0, 0.01, np.zeros(3), np.zeros(3))
        self.fit = HeapFit(angle, 1.5, flank, flank, 0.0, np.zeros(3), np.zeros(3))


def test_search_hits_target_despite_noise(monkeypatch, tmp_path):
    rng = np.random.default_rng(0)

    def fake_heap(spec, workdir, device="cpu"):
        mu = spec.material["friction"]
        return _FakeResult(12.0 + 40.0 * (mu - 0.1) + rng.normal(0.0, 1.5))  # deg

    monkeypatch.setattr(cal, "build_heap", fake_heap)
    library = tmp_path / "materials.yaml"
    entry = {
        "density": 2400.0,
        "youngs_modulus": 5e7,
        "poisson_ratio": 0.25,
        "restitution": 0.3,
        "moisture": 0.0,
        "size": {"distribution": "fixed", "diameter": 0.01},
        "wall": {
            "density": 7850.0,
            "youngs_modulus": 5e7,
            "poisson_ratio": 0.3,
            "restitution": 0.3,
            "friction": 0.5,
        },
    }
    library.write_text(yaml.safe_dump({"materials": {"lime": entry}}))
    code = cal.calibrate_main(
        [
            "--material",
            "lime",
            "--angle",
            "32",
            "--library",
            str(library),
            "--work",
            str(tmp_path / "w"),
        ]
    )
    written = yaml.safe_load(library.read_text())["materials"]["lime"]
    record = written["calibration"]
    assert code == 0 and record["within_tolerance"]
    assert abs(record["measured_angle_deg"] - 32.0) <= 1.0
    # The noise-free relation puts 32 deg at mu = 0.6: the search must land near it.
    assert abs(written["friction"] - 0.6) < 0.1
    assert len(record["trials"]) <= 8
