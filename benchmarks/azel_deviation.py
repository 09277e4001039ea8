"""How far the two-axis runs of this tree are from another tree's: `python
benchmarks/azel_deviation.py OTHER_SRC` (e.g. a `git archive 3d259e0 src` extracted).

Runs the three two-axis presets x NFTSM, AIBSM, PID (60 s, with the tracking gains they
shipped with before the stabilization family) here and, in a
subprocess, with ``PYTHONPATH=OTHER_SRC``; prints max |Δ| of the LOS errors and the total
LOS RMS of each (docs/numerics.md "One engine", the table of the base-motion rounding).
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

RUNS = """
import sys, warnings
import numpy as np
warnings.simplefilter("ignore")
from eots import load_scenario, simulate
out = {}
for name in ("stab-ship", "stab-vehicle", "track-ship"):
    for c in ("nftsm", "aibsm", "pid"):
        r = simulate(load_scenario(name, c, gains="tracking"), throw=False)
        out[f"{name}/{c}/el"], out[f"{name}/{c}/xel"] = r.signals["los_el"], r.signals["los_xel"]
np.savez(sys.argv[1], **out)
"""


def traces(src: Path | None, where: Path) -> dict[str, np.ndarray]:
    env = dict(os.environ)
    if src is not None:
        env["PYTHONPATH"] = str(src)
    subprocess.run([sys.executable, "-c", RUNS, str(where)], env=env, check=True)
    return dict(np.load(where))


def main() -> None:
    other = Path(sys.argv[1]).resolve()
    with tempfile.TemporaryDirectory() as tmp:
        now = traces(None, Path(tmp) / "now.npz")
        before = traces(other, Path(tmp) / "before.npz")
    print(f"{'run':22s} {'max |dLOS| urad':>16s} {'LOS RMS before':>15s} {'now':>10s}")
    for key in sorted({k.rsplit('/', 1)[0] for k in now}):
        el0, x0, el1, x1 = before[key + "/el"], before[key + "/xel"], now[key + "/el"], \
            now[key + "/xel"]
        d = max(np.max(np.abs(el1 - el0)), np.max(np.abs(x1 - x0))) * 1e6
        rms0 = np.sqrt(np.mean(el0 ** 2 + x0 ** 2)) * 1e6
        rms1 = np.sqrt(np.mean(el1 ** 2 + x1 ** 2)) * 1e6
        print(f"{key:22s} {d:16.3g} {rms0:15.4f} {rms1:10.4f} ({(rms1 / rms0 - 1) * 100:+.3g} %)")


if __name__ == "__main__":
    main()
