"""Registers, stack and spills of a scene's step kernels on a CUDA architecture, without a GPU.

Warp compiles each kernel of the scene's step (``core/kernels_step.py``, as the solver picks
them for CUDA: full lists, the split step and the wall kernel as the scene's size and the
options give) to PTX with NVRTC, and the CUDA toolkit's ``ptxas -v`` assembles it for the
architecture and reports what a thread uses: registers, stack frame, spill stores and loads.
On an H100 these figures matched Nsight Compute's for the live 633 chute's step kernel (255
registers, 1,712 bytes of stack; BENCHMARKS.md, 2026-12-25), so a change to the step's register
pressure can be judged here before a GPU comes.

    python tools/kernel_resources.py config/scenes/chute_633.yaml [--set solver.wall_kernel=true]

Needs ``ptxas`` (``$CUDA_HOME/bin``, ``/usr/local/cuda/bin`` or PATH). NVRTC may write a newer
PTX ISA version than an older ``ptxas`` accepts; the version line is then lowered to the one
``ptxas`` names (the kernels use nothing newer). Prints one JSON line per kernel.
"""

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import warp as wp

from dem_twin.core.kernels_step import make_step_kernel
from dem_twin.core.options import step_layout
from dem_twin.scene.scene import load_scene, parse_overrides
from dem_twin.twin import Twin

USAGE = re.compile(
    r"(?P<stack>\d+) bytes stack frame, (?P<spill_stores>\d+) bytes spill stores, "
    r"(?P<spill_loads>\d+) bytes spill loads.*?Used (?P<registers>\d+) registers",
    re.S,
)


def ptxas_path() -> str:
    for folder in (os.environ.get("CUDA_HOME"), "/usr/local/cuda"):
        if folder and (Path(folder) / "bin" / "ptxas").exists():
            return str(Path(folder) / "bin" / "ptxas")
    found = shutil.which("ptxas")
    if not found:
        sys.exit("kernel_resources: no ptxas (set CUDA_HOME to a CUDA toolkit)")
    return found


def assemble(ptxas: str, ptx: Path, arch: int) -> dict:
    """``ptxas -v`` of one PTX file: registers, stack and spills [bytes] a thread."""
    text = ptx.read_bytes().replace(b"\x00", b"").decode()
    for _ in range(2):
        fixed = ptx.with_suffix(".fixed.ptx")
        fixed.write_text(text)
        run = subprocess.run(
            [ptxas, "-v", f"-arch=sm_{arch}", str(fixed), "-o", os.devnull],
            capture_output=True,
            text=True,
        )
        older = re.search(r"Unsupported \.version \S+; current version is '(\S+)'", run.stderr)
        if not older:
            break
        text = re.sub(r"^\.version \S+", f".version {older.group(1)}", text, flags=re.M)
    match = USAGE.search(run.stderr)
    if run.returncode or not match:
        sys.exit(f"kernel_resources: ptxas failed on {ptx.name}:\n{run.stderr}")
    return {key: int(value) for key, value in match.groupdict().items()}


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("scene")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    parser.add_argument("--arch", type=int, default=90, help="SM architecture (90: H100, H200)")
    parser.add_argument(
        "--capacity", type=int, default=None, help="slots of a world (default: the scene's)"
    )
    args = parser.parse_args(argv)
    wp.init()
    twin = Twin(load_scene(args.scene, parse_overrides(args.set)), device="cpu")
    model, o = twin.solver.model, twin.solver.options
    capacity = args.capacity or twin.solver.world_capacity
    half, split, wall_kernel = step_layout(o, True, capacity)  # the solver's choices on CUDA
    kernels = make_step_kernel(
        model.normal_model,
        model.rolling_model,
        model.has_walls,
        model.capillary_model,
        model.grid is not None,
        half,
        split,
        o.step_max_registers,
        wall_kernel,
    )
    ptxas = ptxas_path()
    with tempfile.TemporaryDirectory() as tmp:
        for name in kernels._fields:
            kernel = getattr(kernels, name)
            if kernel is None:
                continue
            paths = wp.compile_aot_module(
                kernel.module, arch=args.arch, module_dir=Path(tmp) / name, use_ptx=True
            )
            usage = assemble(ptxas, Path(paths[0]), args.arch)
            report = {"kernel": name, "arch": args.arch, "split_step": split}
            print(json.dumps({**report, "wall_kernel": wall_kernel, **usage}), flush=True)


if __name__ == "__main__":
    main()
