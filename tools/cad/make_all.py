"""Build every plant's CAD and export it to meshes/ (run: make cad). Each module in
tools/cad/ with a ``build()`` function is one plant (its variants included)."""

import importlib
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def main(names: list[str]) -> None:
    sys.path.insert(0, str(HERE))
    modules = sorted(p.stem for p in HERE.glob("*.py") if p.stem not in ("common", "make_all"))
    unknown = set(names) - set(modules)
    if unknown:
        raise SystemExit(f"no plant module {sorted(unknown)} in {HERE} (have {modules})")
    for name in names or modules:
        module = importlib.import_module(name)
        if hasattr(module, "build"):
            module.build()


if __name__ == "__main__":
    main(sys.argv[1:])
