"""Installs setup.py's data_files into the venv as symlinks, as `colcon --symlink-install` does.

An editable install (`pip install -e .`) leaves data_files out, so the ament index marker,
package.xml, config/ and meshes/ would be missing from share/dem_twin. Linking them keeps the
editable spirit: an edited scene file is live at once; `make setup` re-runs this script when
a file is added or removed. Links made by the previous run (listed in the record file) are
removed first, so a deleted source leaves no dangling link.

Usage: python tools/install_data_files.py --record FILE   (with the venv's python)
"""

import argparse
import os
import runpy
import sys
from pathlib import Path
from unittest import mock

ROOT = Path(__file__).resolve().parents[1]


def data_files() -> list[tuple[str, list[str]]]:
    """Returns setup.py's data_files: (target folder under the prefix, [source paths])."""
    cwd = os.getcwd()
    os.chdir(ROOT)  # setup.py's paths are relative to its folder
    try:
        with mock.patch("setuptools.setup") as setup:  # read the arguments, build nothing
            runpy.run_path("setup.py", run_name="__main__")
    finally:
        os.chdir(cwd)
    return setup.call_args.kwargs["data_files"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--record", type=Path, required=True, help="list of links made")
    parser.add_argument("--prefix", type=Path, default=Path(sys.prefix), help="install prefix")
    args = parser.parse_args()

    if args.record.exists():
        for line in args.record.read_text().splitlines():
            link = Path(line)
            if link.is_symlink():
                link.unlink()

    links = []
    for folder, sources in data_files():
        for source in sources:
            link = args.prefix / folder / Path(source).name
            link.parent.mkdir(parents=True, exist_ok=True)
            if link.is_symlink() or link.exists():
                link.unlink()
            link.symlink_to(ROOT / source)
            links.append(str(link))
    args.record.parent.mkdir(parents=True, exist_ok=True)
    args.record.write_text("".join(f"{link}\n" for link in links))
    print(f"linked {len(links)} data files under {args.prefix}")


if __name__ == "__main__":
    main()
