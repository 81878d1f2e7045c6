"""The reference side of scripts/bench-vs-scipy.sh: the full analysis of DamperLab's benchmark
(the response of every DOF to the model's loads at the sweep's frequencies) in NumPy/SciPy, on
the matrices `damperlab matrices --json` exported, timed by median of repeats.

- Rayleigh damping: `scipy.linalg.eigh(K, M)` and the modal sweep
  `X = Φ (P / z)`, `z_i = ω_i² − ω² + iω(α + βω_i²)`, `P = Φᵀ F(ω)`.
- Dashpots: the faster of a direct complex solve at every frequency (NumPy's batched
  `linalg.solve`) and the state-space modal route (`scipy.linalg.eig` of the 2n × 2n state
  matrix, its inverse for the left vectors, then `X = V_top (iω − Λ)⁻¹ W [0; M⁻¹F]`).

Each route's result is checked against another route before it is timed (a check that the
reference computes the same thing, not a timing).

Usage: python bench_scipy.py MATRICES.json [...]; prints one JSON object per file.
"""

import json
import statistics
import sys
import time

import numpy as np
import scipy
import scipy.linalg as sl


def load(path):
    d = json.load(open(path))
    f = d["F"]
    as_complex = lambda v: np.array([complex(re, im) for re, im in v])
    return {
        "M": np.array(d["M"], dtype=float),
        "K": np.array(d["K"], dtype=float),
        "C": np.array(d["C"], dtype=float),
        "alpha": d["rayleigh"]["alpha"],
        "beta": d["rayleigh"]["beta"],
        "F0": as_complex(f["constant"]),
        "F2": as_complex(f["per_omega2"]),
        "omega": 2 * np.pi * np.array(d["frequencies_hz"]),
        "dashpots": len(d["G_d"]) > 0 and any(g != 0 for g in d["G_d"]),
    }


def rayleigh_modal(m):
    lam, phi = sl.eigh(m["K"], m["M"])
    w = m["omega"]
    w2 = w * w
    p0, p2 = phi.T @ m["F0"], phi.T @ m["F2"]
    p = p0[:, None] + p2[:, None] * w2[None, :]
    z = lam[:, None] - w2[None, :] + 1j * w[None, :] * (m["alpha"] + m["beta"] * lam[:, None])
    return phi @ (p / z)


def direct(m, omega=None):
    K, M, C = m["K"], m["M"], m["C"]
    w = m["omega"] if omega is None else omega
    n = len(K)
    # Batches of frequencies, each a stack of n × n complex systems of at most 32 MB.
    batch = max(1, (32 << 20) // (16 * n * n))
    out = np.empty((n, len(w)), dtype=complex)
    for s in range(0, len(w), batch):
        wb = w[s : s + batch]
        w2 = (wb * wb)[:, None, None]
        z = K[None] - w2 * M[None] + 1j * wb[:, None, None] * C[None]
        f = m["F0"][None, :] + (wb * wb)[:, None] * m["F2"][None, :]
        out[:, s : s + batch] = np.linalg.solve(z, f[:, :, None])[:, :, 0].T
    return out


def state_space_modal(m):
    K, M, C = m["K"], m["M"], m["C"]
    n = len(K)
    minv = 1.0 / np.diag(M)
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv[:, None] * K, -minv[:, None] * C]])
    lam, v = sl.eig(a)
    wl = np.linalg.inv(v)[:, n:]
    b0, b2 = wl @ (minv * m["F0"]), wl @ (minv * m["F2"])
    w = m["omega"]
    q = (b0[:, None] + b2[:, None] * (w * w)[None, :]) / (1j * w[None, :] - lam[:, None])
    return v[:n] @ q


def median_ms(f, samples=25, sample_seconds=0.04):
    """Timed as criterion times DamperLab: samples of as many calls as fill about
    `sample_seconds` (at least one), the median over samples of the mean time per call (ms);
    with the median on-CPU time per call, which tells how much a loaded machine inflated the
    wall time."""
    t = time.perf_counter()
    f()  # warm-up, and the size of a sample
    calls = max(1, int(sample_seconds / max(time.perf_counter() - t, 1e-9)))
    wall, cpu = [], []
    for _ in range(samples):
        t, c = time.perf_counter(), time.thread_time()
        for _ in range(calls):
            f()
        wall.append((time.perf_counter() - t) * 1e3 / calls)
        cpu.append((time.thread_time() - c) * 1e3 / calls)
    return statistics.median(wall), statistics.median(cpu)


def close(a, b):
    scale = np.abs(b).max(axis=1, keepdims=True)
    return np.all(np.abs(a - b) <= 1e-7 * scale + 1e-300)


def main():
    for path in sys.argv[1:]:
        m = load(path)
        # Check on a few frequencies that the routes agree (against the direct solve).
        picks = np.linspace(0, len(m["omega"]) - 1, 7).astype(int)
        reference = direct(m, m["omega"][picks])
        row = {"file": path, "dofs": len(m["K"]), "numpy": np.__version__, "scipy": scipy.__version__}
        if m["dashpots"]:
            routes = {"direct": direct, "state_space": state_space_modal}
            once = {}
            for name, route in routes.items():
                assert close(route(m)[:, picks], reference), f"{path}: {name} disagrees"
                t = time.perf_counter()
                route(m)
                once[name] = time.perf_counter() - t
            for name, route in routes.items():
                if once[name] > 3 * min(once.values()) and once[name] > 0.1:
                    # Clearly the slower one: one timed call says so, repeats would take minutes.
                    row[name + "_ms"] = row[name + "_cpu_ms"] = once[name] * 1e3
                else:
                    row[name + "_ms"], row[name + "_cpu_ms"] = median_ms(lambda: route(m))
            best = min(["direct", "state_space"], key=lambda k: row[k + "_ms"])
            row["method"] = best
            row["ms"], row["cpu_ms"] = row[best + "_ms"], row[best + "_cpu_ms"]
        else:
            assert close(rayleigh_modal(m)[:, picks], reference), f"{path}: modal disagrees"
            row["method"] = "eigh + modal sweep"
            row["ms"], row["cpu_ms"] = median_ms(lambda: rayleigh_modal(m))
        print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main()
