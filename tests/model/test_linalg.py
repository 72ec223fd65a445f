"""The fixed-order linear algebra (pushcli/model/_linalg.py): numpy's results within rounding, its
own order of operations to the last bit, and the same bits under every BLAS kernel.

Numbers: random matrices of the sizes a run has (the fused filter's 4 x 4 and 3 x 3, the
simulator's support points, a push's few hundred samples), with entries spread over decades so that
a different order of the sums shows in the last bits.
"""

from __future__ import annotations

import ast
import json
import os
import platform
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pushcli.model._linalg import convolve_same, dot, inverse, lstsq, matmul, matvec, norm, solve

ROOT = Path(__file__).resolve().parents[2]
#: What may still call BLAS or LAPACK: the offline fit of recorded pushes, on large arrays
#: (docs/reproducibility.md#across-blas-kernels-the-same-bits).
MAY_USE_BLAS = {"robot/fit.py"}
#: numpy functions that hand float64 work to BLAS or LAPACK.
BLAS_FUNCTIONS = {"dot", "vdot", "inner", "matmul", "tensordot", "einsum", "convolve", "correlate", "cov", "corrcoef"}
BLAS_FUNCTIONS |= {"polyfit", "vecdot", "matvec", "vecmat", "linalg"}


def spread(rng: np.random.Generator, *shape: int) -> np.ndarray:
    """Normal entries scaled by 10^-3..10^3: sums whose order shows in their last bits."""
    return rng.normal(size=shape) * 10.0 ** rng.integers(-3, 4, size=shape)


def left_to_right(terms: list[float]) -> float:
    total = terms[0]
    for term in terms[1:]:
        total += term
    return total


def test_dot_and_norm_sum_left_to_right() -> None:
    rng = np.random.default_rng(0)
    for n in (1, 2, 3, 7, 40):
        a, b = spread(rng, n), spread(rng, n)
        assert dot(a, b) == left_to_right([x * y for x, y in zip(a.tolist(), b.tolist(), strict=True)])
        assert dot(a, b) == pytest.approx(float(np.dot(a, b)), rel=1e-9, abs=1e-9)
        assert norm(a) == pytest.approx(float(np.linalg.norm(a)), rel=1e-14)
    assert dot((3.0, 4.0), [0.5, 0.25]) == 2.5  # sequences too
    with pytest.raises(ValueError, match="one length"):
        dot(np.ones(2), np.ones(3))


#: The fused filter's 4 x 4 and 4 x 3, the simulator's 2 x 2 Newton step, and other inner lengths below 8.
SMALL = [(4, 4, 4), (4, 3, 3), (3, 4, 4), (2, 3, 2), (3, 3, 7), (2, 2, 3), (3, 5, 2), (2, 7, 3)]


@pytest.mark.parametrize(("m", "k", "n"), SMALL)
def test_small_products_sum_the_inner_index_in_order(m: int, k: int, n: int) -> None:
    # Below 8 terms numpy's sum runs left to right: the product is the textbook loop's, bit for bit.
    rng = np.random.default_rng(m * 100 + k * 10 + n)
    A, B, x = spread(rng, m, k), spread(rng, k, n), spread(rng, k)
    loop = [[left_to_right([A[i, j] * B[j, c] for j in range(k)]) for c in range(n)] for i in range(m)]
    assert np.array_equal(matmul(A, B), loop)
    assert np.array_equal(matmul(A, B.T.copy().T), loop)  # whatever the layout of the inputs
    assert np.array_equal(matvec(A, x), [left_to_right([A[i, j] * x[j] for j in range(k)]) for i in range(m)])
    np.testing.assert_allclose(matmul(A, B), A @ B, rtol=1e-12, atol=1e-9)
    with pytest.raises(ValueError, match="matmul needs"):
        matmul(A, B.T if n != k else np.ones((k + 1, n)))


def test_long_products_agree_with_numpy() -> None:
    rng = np.random.default_rng(1)
    A, v, rows = spread(rng, 3, 128), spread(rng, 128), spread(rng, 128, 3)  # the support's 64 points
    np.testing.assert_allclose(matvec(A, v), A @ v, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(matvec(rows, v[:3]), rows @ v[:3], rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(matmul(A, rows), A @ rows, rtol=1e-12, atol=1e-6)
    out = np.empty(3)
    assert matvec(A, v, out=out) is out and np.array_equal(out, matvec(A, v))
    batch = spread(rng, 5, 2, 3)  # a batch of matrices, each times its own vector
    twists = spread(rng, 5, 3)
    np.testing.assert_allclose(matvec(batch, twists), np.einsum("...ij,...j->...i", batch, twists), rtol=1e-12)


@pytest.mark.parametrize("n", [2, 3, 4])
def test_solve_and_inverse_agree_with_lapack(n: int) -> None:
    rng = np.random.default_rng(n)
    for _ in range(20):
        A, b, B = rng.normal(size=(n, n)), rng.normal(size=n), rng.normal(size=(n, 3))
        np.testing.assert_allclose(solve(A, b), np.linalg.solve(A, b), rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(solve(A, B), np.linalg.solve(A, B), rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(inverse(A) @ A, np.eye(n), atol=1e-9)
    # A zero on the diagonal needs the row exchange; an exact zero pivot is a singular matrix.
    np.testing.assert_array_equal(solve([[0.0, 2.0], [4.0, 0.0]], [2.0, 8.0]), [2.0, 1.0])
    with pytest.raises(np.linalg.LinAlgError):
        solve([[1.0, 2.0], [2.0, 4.0]], [1.0, 1.0])
    with pytest.raises(ValueError, match="solve needs"):
        solve(np.eye(3), np.ones(2))


def test_the_filter_update_matches_numpy() -> None:
    # The fused filter's update (robot/predict/fused.py) on an SPD innovation covariance.
    rng = np.random.default_rng(7)
    L = rng.normal(size=(4, 4))
    cov, R = L @ L.T * 1e-4, np.diag([1e-6, 1e-6, 1e-4])
    S, innovation = cov[:3, :3] + R, rng.normal(size=3) * 1e-3
    K = matmul(cov[:, :3], inverse(S))
    np.testing.assert_allclose(K, cov[:, :3] @ np.linalg.inv(S), rtol=1e-9)
    distance = dot(innovation, matvec(inverse(S), innovation))
    assert distance == pytest.approx(float(innovation @ np.linalg.solve(S, innovation)), rel=1e-9)


def test_least_squares_agrees_with_lapack() -> None:
    # mass_from_acceleration's designs: 1, t, -t^2 / 2 and a double integral of the force.
    rng = np.random.default_rng(3)
    t = np.linspace(0.0, 1.5, 300)
    G = np.cumsum(np.cumsum(2.0 + np.sin(4.0 * t))) * (t[1] - t[0]) ** 2
    design = np.column_stack([np.ones_like(t), t, -0.5 * t**2, G])
    x = design @ [0.01, 0.05, 0.4, 0.7] + rng.normal(size=len(t)) * 1e-4
    solution, residual = lstsq(design, x)
    expected, residuals, _, _ = np.linalg.lstsq(design, x, rcond=None)
    np.testing.assert_allclose(solution, expected, rtol=1e-7)
    assert residual == pytest.approx(float(residuals[0]), rel=1e-8)
    square = rng.normal(size=(3, 3))
    y = rng.normal(size=3)
    exact, no_residual = lstsq(square, y)
    np.testing.assert_allclose(exact, np.linalg.solve(square, y), rtol=1e-9)
    assert no_residual == 0.0
    with pytest.raises(np.linalg.LinAlgError, match="rank-deficient"):
        lstsq(np.column_stack([t, t]), x)


@pytest.mark.parametrize("width", [5, 9])
@pytest.mark.parametrize("n", [1, 4, 9, 30, 301])
def test_convolution_is_numpys_summed_in_kernel_order(width: int, n: int) -> None:
    rng = np.random.default_rng(n)
    x, kernel = spread(rng, n), np.ones(width) / width
    found = convolve_same(x, kernel)
    expected = np.convolve(x, kernel, mode="same")
    assert found.shape == expected.shape
    np.testing.assert_allclose(found, expected, rtol=1e-12, atol=1e-12)
    # Each entry: the kernel's entries in order times the zero-padded samples they meet.
    full = [
        left_to_right([float(kernel[j]) * (float(x[i - j]) if 0 <= i - j < n else 0.0) for j in range(width)])
        for i in range(n + width - 1)
    ]
    start = (min(n, width) - 1) // 2
    assert np.array_equal(found, full[start : start + max(n, width)])


def blas_calls(source: str) -> list[str]:
    """The lines of ``source`` that call BLAS or LAPACK through numpy: ``@``, ``np.dot``, ``np.linalg``, ..."""
    found: list[tuple[int, str]] = []
    nodes = list(ast.walk(ast.parse(source)))
    # np.linalg.LinAlgError is an exception class, no arithmetic (pushcli.model._linalg raises it too).
    errors = {id(n.value) for n in nodes if isinstance(n, ast.Attribute) and n.attr == "LinAlgError"}
    for node in nodes:
        if isinstance(node, ast.BinOp | ast.AugAssign) and isinstance(node.op, ast.MatMult):
            found.append((node.lineno, "@"))
        elif isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and id(node) not in errors:
            if node.value.id in ("np", "numpy") and node.attr in BLAS_FUNCTIONS:
                found.append((node.lineno, f"{node.value.id}.{node.attr}"))
        elif isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr == "dot":
            owner = node.func.value
            if not (isinstance(owner, ast.Name) and owner.id in ("np", "numpy")):  # np.dot: found above
                found.append((node.lineno, ".dot()"))
    return [f"line {line}: {what}" for line, what in sorted(found)]


def test_a_runs_arithmetic_does_not_call_blas() -> None:
    # Every module a run (simulate, predict, push, explore, replay) goes through, and the rest of
    # the package but for the offline fit: a BLAS call makes a log depend on the CPU's kernel.
    package = ROOT / "pushcli"
    calls = {}
    for path in sorted(package.rglob("*.py")):
        name = path.relative_to(package).as_posix()
        if name not in MAY_USE_BLAS and (found := blas_calls(path.read_text(encoding="utf-8"))):
            calls[name] = found
    assert not calls, f"BLAS or LAPACK through numpy (use pushcli.model._linalg): {calls}"


def test_the_blas_checker_finds_them() -> None:
    source = "a @ b\nx @= y\nnp.dot(a, b)\nnp.linalg.solve(a, b)\nnumpy.einsum('i,i', a, b)\na.dot(b)\na * b\n"
    source += "np.linalg.LinAlgError\n"
    assert blas_calls(source) == [
        "line 1: @",
        "line 2: @",
        "line 3: np.dot",
        "line 4: np.linalg",
        "line 5: numpy.einsum",
        "line 6: .dot()",
    ]


#: A run of every helper on fixed inputs, printed as hex bits with the kernel OpenBLAS used; also
#: numpy's own BLAS products of the same inputs, to show the kernel was another one indeed.
ACROSS_KERNELS = """
import ctypes, json, numpy as np
from pushcli.model._linalg import convolve_same, dot, inverse, lstsq, matmul, matvec, norm, solve
rng = np.random.default_rng(11)
def bits(a): return [float(v).hex() for v in np.ravel(a)]
F, C, A3, v = rng.normal(size=(4, 4)), rng.normal(size=(4, 4)), rng.normal(size=(3, 3)), rng.normal(size=3)
long, rows, big = rng.normal(size=128), rng.normal(size=(128, 3)), rng.normal(size=(300, 4))
ours = [matmul(matmul(F, C), F.T), matvec(F, C[0]), dot(long, long), norm(long), solve(A3, v), inverse(A3),
        matvec(rows.T.copy(), long), lstsq(big, matvec(big, [1.0, 2.0, 3.0, 4.0]) + long.repeat(3)[:300])[0],
        convolve_same(long, np.ones(9) / 9.0)]
blas = [F @ C @ F.T, np.linalg.solve(A3, v), np.linalg.inv(A3), rows.T @ long, big.T @ big]
with open("/proc/self/maps") as maps:
    libs = {line.split()[-1] for line in maps if "openblas" in line.lower() and line.split()[-1].startswith("/")}
kernel = None
for path in libs:
    for name in ("scipy_openblas_get_corename64_", "openblas_get_corename64_", "openblas_get_corename"):
        get = getattr(ctypes.CDLL(path), name, None)
        if get is not None:
            get.restype = ctypes.c_char_p
            kernel = get().decode()
print(json.dumps({"kernel": kernel, "ours": [bits(a) for a in ours], "blas": [bits(a) for a in blas]}))
"""

#: x86-64 OpenBLAS kernels and the CPU flags each needs (a kernel the CPU lacks would not run).
KERNELS = {"Sandybridge": ("avx",), "Haswell": ("avx2", "fma"), "SkylakeX": ("avx512f",)}


def cpu_flags() -> set[str]:
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        return set()
    return {flag for line in text.splitlines() if line.startswith("flags") for flag in line.split(":")[1].split()}


def test_the_helpers_give_the_same_bits_under_every_blas_kernel() -> None:
    blas = str(np.__config__.CONFIG["Build Dependencies"]["blas"]["name"]).lower()
    if "openblas" not in blas or platform.machine() not in ("x86_64", "AMD64") or not Path("/proc/self/maps").exists():
        pytest.skip(f"numpy's BLAS here is {blas!r} on {platform.machine()}: OPENBLAS_CORETYPE chooses nothing")
    flags = cpu_flags()
    kernels = [k for k, needs in KERNELS.items() if all(f in flags for f in needs)]
    if len(kernels) < 2:
        pytest.skip(f"this CPU runs fewer than two of the kernels {sorted(KERNELS)}")
    runs = {}
    for kernel in kernels:
        env = {**os.environ, "OPENBLAS_CORETYPE": kernel}
        done = subprocess.run(
            [sys.executable, "-c", ACROSS_KERNELS], cwd=ROOT, env=env, capture_output=True, text=True, check=True
        )
        runs[kernel] = json.loads(done.stdout)
        assert runs[kernel]["kernel"] == kernel, "OPENBLAS_CORETYPE did not choose the kernel"
    first, *others = kernels
    for kernel in others:
        assert runs[kernel]["ours"] == runs[first]["ours"], f"{kernel} and {first} differ"
    # The premise: numpy's own products did change with the kernel (FMA or not, another order).
    assert any(runs[k]["blas"] != runs[first]["blas"] for k in others)
