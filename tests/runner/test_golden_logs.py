"""The logs of fixed trials (a push, predictions by both predictors, an exploration, a poked scripted
push, replays of a prediction and of a push) are the stored ones message for message: a
restructuring of the code must not change them.
The digests were made by the code before the change (see golden.py for when and how to remake them);
they do not depend on the BLAS kernel the CPU gets (a run's arithmetic does not go through BLAS)."""

from __future__ import annotations

import json
import os
import platform
import subprocess
import sys
from pathlib import Path

import pytest
from golden import CASES, DIGESTS, openblas_kernel, run_case


@pytest.mark.parametrize("case", sorted(CASES))
def test_the_log_is_the_stored_one_message_for_message(case: str, tmp_path: Path) -> None:
    stored = json.loads(DIGESTS.read_text())[case]
    found = run_case(case, tmp_path)
    assert sorted(found) == sorted(stored), "the log's topics changed"
    changed = {topic: (stored[topic][0], found[topic][0]) for topic in stored if found[topic] != stored[topic]}
    assert not changed, f"topics whose messages changed (stored count, count now): {changed}"


#: OpenBLAS kernels of x86-64 CPUs with and without fused multiply-add, and the CPU flags each needs.
KERNELS = {"Sandybridge": ("avx",), "Haswell": ("avx2", "fma")}
#: The case run under them: the simulator's friction and support, the fused filter's solve and
#: inverse, in a few seconds.
ACROSS_KERNELS = "predict-icetea-fused"
RUN = """
import json, sys, tempfile
from pathlib import Path
from golden import openblas_kernel, run_case
with tempfile.TemporaryDirectory() as folder:
    print(json.dumps({"kernel": openblas_kernel(), "digest": run_case(sys.argv[1], Path(folder))}))
"""


def cpu_flags() -> set[str]:
    cpuinfo = Path("/proc/cpuinfo")
    lines = cpuinfo.read_text().splitlines() if cpuinfo.exists() else []
    return {flag for line in lines if line.startswith("flags") for flag in line.split(":", 1)[1].split()}


@pytest.mark.parametrize("kernel", sorted(KERNELS))
def test_the_log_does_not_depend_on_the_blas_kernel(kernel: str) -> None:
    if openblas_kernel() is None or platform.machine() not in ("x86_64", "AMD64"):
        pytest.skip("numpy's BLAS is not OpenBLAS on x86-64 here (or cannot be asked): OPENBLAS_CORETYPE does nothing")
    missing = [flag for flag in KERNELS[kernel] if flag not in cpu_flags()]
    if missing:
        pytest.skip(f"this CPU cannot run OpenBLAS's {kernel} kernel (no {', '.join(missing)})")
    env = {**os.environ, "OPENBLAS_CORETYPE": kernel}
    done = subprocess.run(
        [sys.executable, "-c", RUN, ACROSS_KERNELS],
        cwd=Path(__file__).parent,
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    found = json.loads(done.stdout)
    assert found["kernel"] == kernel, "OPENBLAS_CORETYPE did not choose the kernel"
    # The in-process run is held to the same digests by the test above.
    stored = json.loads(DIGESTS.read_text())[ACROSS_KERNELS]
    changed = sorted(topic for topic in stored if found["digest"].get(topic) != stored[topic])
    assert not changed, f"under OpenBLAS's {kernel} kernel these topics changed: {changed}"
