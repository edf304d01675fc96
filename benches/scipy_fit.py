#!/usr/bin/env python3
"""The SciPy side of the benchmark: the magnetometer fit of `calib fit mag`, with MINPACK.

    python3 benches/scipy_fit.py FILE MODEL [REPEATS]

Reads the course logger's MWLOGV01 file (16-byte header, float32 records), undoes PX4's
CAL_MAG0_*OFF the course's way, (x + OFF) ./ SCALE with SCALE = 1, normalises by the
mean norm and minimises the same cost as imucal, sum (||h(x_k)|| - 1)^2 with
h = K (x + b) (diag) or S (x + b) (sym, S symmetric), from the same start (K = I, b = 0),
with scipy.optimize.least_squares(method='lm') (MINPACK's lmder) and the analytic
Jacobian, vectorised in NumPy: SciPy's best case. Prints one JSON object: median times of
the read and of the fit, the cost and the parameters (to check both found one optimum).
"""

import json
import struct
import sys
import time

import numpy as np
import scipy
from scipy.optimize import least_squares

CAL_MAG_OFF = np.array([0.064, 0.014, -0.053])
HEADER_LEN = 16  # "MWLOGV01", u32 clock, u8 fields, u8 type, u16 record size


def read_v01(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"MWLOGV01":
        raise SystemExit(f"{path}: not an MWLOGV01 log")
    fields, type_code, record_size = struct.unpack_from("<BBH", data, 12)
    if type_code != 2 or record_size != 4 * fields:
        raise SystemExit(f"{path}: expected float32 records")
    n = (len(data) - HEADER_LEN) // record_size
    values = np.frombuffer(data, dtype="<f4", count=n * fields, offset=HEADER_LEN)
    return values.reshape(n, fields)[:, :3].astype(np.float64)


def matrix(model, p):
    if model == "diag":
        return np.diag(p[:3])
    xx, yy, zz, xy, xz, yz = p[:6]
    return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])


def bias(model, p):
    return p[3:6] if model == "diag" else p[6:9]


def residuals(p, x, model):
    h = (x + bias(model, p)) @ matrix(model, p).T
    return np.linalg.norm(h, axis=1) - 1.0


def jacobian(p, x, model):
    """d||h||/dp with u = h/||h||, y = x + b (imucal's model module, same formulas)."""
    m = matrix(model, p)
    y = x + bias(model, p)
    h = y @ m.T
    u = h / np.linalg.norm(h, axis=1)[:, None]
    gb = u @ m  # (M^T u) per row
    if model == "diag":
        return np.hstack([u * y, gb])
    cross = np.stack(
        [
            u[:, 0] * y[:, 1] + u[:, 1] * y[:, 0],
            u[:, 0] * y[:, 2] + u[:, 2] * y[:, 0],
            u[:, 1] * y[:, 2] + u[:, 2] * y[:, 1],
        ],
        axis=1,
    )
    return np.hstack([u * y, cross, gb])


def main():
    path, model = sys.argv[1], sys.argv[2]
    repeats = int(sys.argv[3]) if len(sys.argv) > 3 else 3
    if model not in ("diag", "sym"):
        raise SystemExit("model: diag or sym")
    reads, fits = [], []
    for _ in range(max(1, repeats)):
        t0 = time.perf_counter()
        raw = read_v01(path) + CAL_MAG_OFF
        x = raw / np.linalg.norm(raw, axis=1).mean()
        t1 = time.perf_counter()
        p0 = np.array([1.0, 1.0, 1.0, 0.0, 0.0, 0.0] + ([0.0] * 3 if model == "sym" else []))
        sol = least_squares(residuals, p0, jac=jacobian, method="lm", args=(x, model))
        t2 = time.perf_counter()
        reads.append(t1 - t0)
        fits.append(t2 - t1)
    out = {
        "scipy": scipy.__version__,
        "numpy": np.__version__,
        "file": path,
        "model": model,
        "points": len(x),
        "read_s": float(np.median(reads)),
        "fit_s": float(np.median(fits)),
        "nfev": int(sol.nfev),
        "njev": int(sol.njev) if sol.njev is not None else None,
        "status": int(sol.status),
        "cost_after": float(2.0 * sol.cost),  # SciPy's cost is half the sum of squares
        "params": sol.x.tolist(),
    }
    print(json.dumps(out))


if __name__ == "__main__":
    main()
