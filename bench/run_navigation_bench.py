#!/usr/bin/env python3
"""Navigation-filter cost, in one run on one machine: time per IMU predict, per DVL update
(3 rows) and per depth update (1 row) of

* our error-state EKF in C++ (bench/bench_navigation, median over blocks of calls; it also prints the
  same maths with dynamic Eigen matrices as a C++ peer),
* our EKF called from Python (mvp_gnc.navigation.Ekf, one call per sample: includes pybind11),
* filterpy (PyPI, ``filterpy.kalman.KalmanFilter``) running the same 18-state error-state model (15
  inertial states, the DVL scale factor, the heading bias and the depth offset): the
  nominal state integrated in numpy, F, Q, H built per call exactly as ours does, then filterpy's
  ``predict(F=..., Q=...)`` and Joseph-form ``update(z, R, H)`` on the error state (reset to 0, then
  injected).

Every timed update follows an untimed predict, so each meets a filter in its steady state.

    python bench/run_navigation_bench.py            full run (about a minute)
    python bench/run_navigation_bench.py --smoke    tiny run (tests/python/test_bench_smoke.py)
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
G = 9.80665
N = 18  # error-state dimension: mvp_gnc.navigation (kNavErrorStates)


def skew(w: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])


def quat_exp(theta: np.ndarray) -> np.ndarray:
    a = float(np.linalg.norm(theta))
    if a < 1e-12:
        q = np.array([1.0, *(0.5 * theta)])
        return q / np.linalg.norm(q)
    return np.array([np.cos(a / 2), *(np.sin(a / 2) * theta / a)])


def quat_rot(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


class FilterpyEsEkf:
    """The same error-state EKF with filterpy's KalmanFilter doing the covariance algebra."""

    def __init__(self) -> None:
        from filterpy.kalman import KalmanFilter
        self.kf = KalmanFilter(dim_x=N, dim_z=3)
        self.kf.P = np.eye(N) * 0.01
        self.p = np.zeros(3)
        self.v = np.zeros(3)
        self.q = np.array([1.0, 0, 0, 0])
        self.bg = np.zeros(3)
        self.ba = np.zeros(3)
        self.s = 0.0
        self.bpsi = 0.0
        self.bd = 0.0
        self.omega = np.zeros(3)
        self.t = 0.0
        self.Qc = np.diag([0, 0, 0] + [1e-6] * 3 + [1e-8] * 3 + [1e-12] * 3 + [1e-10] * 3 + [0.0] * 3)

    def predict(self, t: float, wm: np.ndarray, fm: np.ndarray) -> None:
        dt = t - self.t
        w = wm - self.bg
        f = fm - self.ba
        R = quat_rot(self.q)
        dq = quat_exp(w * dt)
        r_half = quat_rot(quat_mul(self.q, quat_exp(0.5 * dt * w)))
        a = r_half @ f + np.array([0, 0, G])
        self.p = self.p + self.v * dt + 0.5 * a * dt * dt
        self.v = self.v + a * dt
        q = quat_mul(self.q, dq)
        self.q = q / np.linalg.norm(q)
        F = np.eye(N)
        rf = R @ skew(f)
        F[0:3, 3:6] = np.eye(3) * dt
        F[0:3, 6:9] = -0.5 * dt * dt * rf
        F[0:3, 12:15] = -0.5 * dt * dt * R
        F[3:6, 6:9] = -dt * rf
        F[3:6, 12:15] = -dt * R
        F[6:9, 6:9] = quat_rot(dq).T
        F[6:9, 9:12] = -dt * np.eye(3)
        self.kf.x = np.zeros((N, 1))
        self.kf.predict(F=F, Q=self.Qc * dt)
        self.kf.P = 0.5 * (self.kf.P + self.kf.P.T)
        self.omega = w
        self.t = t

    def _inject(self) -> None:
        dx = self.kf.x[:, 0]
        self.p += dx[0:3]
        self.v += dx[3:6]
        q = quat_mul(self.q, quat_exp(dx[6:9]))
        self.q = q / np.linalg.norm(q)
        self.bg += dx[9:12]
        self.ba += dx[12:15]
        self.s += dx[15]
        self.bpsi += dx[16]
        self.bd += dx[17]
        G_ = np.eye(N)
        G_[6:9, 6:9] -= 0.5 * skew(dx[6:9])
        self.kf.P = G_ @ self.kf.P @ G_.T
        self.kf.P = 0.5 * (self.kf.P + self.kf.P.T)

    def update_dvl(self, z: np.ndarray, arm: np.ndarray) -> None:
        R = quat_rot(self.q)
        vb = R.T @ self.v
        H = np.zeros((3, N))
        k = 1.0 + self.s
        h0 = vb + np.cross(self.omega, arm)
        H[:, 3:6] = k * R.T
        H[:, 6:9] = k * skew(vb)
        H[:, 9:12] = k * skew(arm)
        H[:, 15] = h0
        r = z - k * h0
        self.kf.x = np.zeros((N, 1))
        self.kf.update(r.reshape(3, 1), R=np.eye(3) * 1e-4, H=H)
        self._inject()

    def update_depth(self, z: float, arm: np.ndarray) -> None:
        R = quat_rot(self.q)
        H = np.zeros((1, N))
        H[0, 2] = 1.0
        H[0, 6:9] = -R[2, :] @ skew(arm)
        H[0, 17] = 1.0
        r = z - (self.p[2] + R[2, :] @ arm + self.bd)
        self.kf.x = np.zeros((N, 1))
        self.kf.update(np.array([[r]]), R=np.array([[1e-4]]), H=H)
        self._inject()


def median_ns(blocks: int, per_block: int, fn) -> float:
    per_call = []
    for _ in range(blocks):
        t0 = time.perf_counter_ns()
        for _ in range(per_block):
            fn()
        per_call.append((time.perf_counter_ns() - t0) / per_block)
    return float(np.median(per_call))


def median_update_ns(blocks: int, per_block: int, prep, fn) -> float:
    """Each timed call follows an untimed prep() (a predict), as in bench_navigation."""
    per_call = []
    for _ in range(blocks):
        total = 0
        for _ in range(per_block):
            prep()
            t0 = time.perf_counter_ns()
            fn()
            total += time.perf_counter_ns() - t0
        per_call.append(total / per_block)
    return float(np.median(per_call))


def run_cpp(build_dir: Path, smoke: bool) -> dict[str, float]:
    exe = build_dir / "bench" / "bench_navigation"
    if not exe.exists():
        sys.exit(f"{exe}: not built (pip install . -C build-dir=build/py -C "
                 "cmake.define.MVP_BUILD_TESTS=ON builds the benches)")
    out = subprocess.run([str(exe)] + (["--smoke"] if smoke else []), capture_output=True, text=True,
                         check=True).stdout
    print(out.rstrip())
    results = {}
    for line in out.splitlines():
        if line.startswith("RESULT "):
            _, name, value = line.split()
            results[name] = float(value)
    return results


def run_python(blocks: int, per_block: int) -> tuple[dict[str, float], dict[str, float]]:
    import mvp_gnc.navigation as nav

    settings = nav.EkfSettings()
    settings.gating = False
    settings.sensor("dvl").set_mount([-0.3, 0.0, 0.1])
    settings.sensor("depth").set_mount([-0.4, 0.0, 0.0])
    ekf = nav.Ekf(settings)
    ekf.initialise(nav.EkfInitialState())
    peer = FilterpyEsEkf()
    arm_dvl = np.array([-0.3, 0.0, 0.1])
    arm_depth = np.array([-0.4, 0.0, 0.0])
    wm = np.array([0.0, 0.0, 0.02])
    fm = np.array([0.05, 0.0, -G])
    state = {"t": 0.0, "tp": 0.0}

    def ours_predict() -> None:
        state["t"] += 0.005
        ekf.predict(nav.ImuSample(state["t"], wm, fm))

    def peer_predict() -> None:
        state["tp"] += 0.005
        peer.predict(state["tp"], wm, fm)

    ours = {"predict": median_ns(blocks, per_block, ours_predict)}
    theirs = {"predict": median_ns(blocks, per_block, peer_predict)}
    zero = np.zeros(3)
    dvl = nav.DvlMeasurement(0.0, zero, [0.01, 0.01, 0.01])
    depth = nav.DepthMeasurement(0.0, settings.atmospheric_pressure_Pa, 100.0)

    def ours_dvl() -> None:
        dvl.time_s = state["t"]
        ekf.update_dvl(dvl)

    def ours_depth() -> None:
        depth.time_s = state["t"]
        ekf.update_depth(depth)

    ours["update_dvl"] = median_update_ns(blocks, per_block, ours_predict, ours_dvl)
    theirs["update_dvl"] = median_update_ns(blocks, per_block, peer_predict,
                                            lambda: peer.update_dvl(zero, arm_dvl))
    ours["update_depth"] = median_update_ns(blocks, per_block, ours_predict, ours_depth)
    theirs["update_depth"] = median_update_ns(blocks, per_block, peer_predict,
                                              lambda: peer.update_depth(0.0, arm_depth))
    assert np.all(np.isfinite(ekf.position)) and np.all(np.isfinite(peer.p))
    return ours, theirs


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--smoke", action="store_true", help="a few iterations only")
    ap.add_argument("--build-dir", type=Path, default=REPO / "build" / "py",
                    help="CMake build dir holding bench/bench_navigation (default build/py)")
    args = ap.parse_args()
    cpp = run_cpp(args.build_dir, args.smoke)
    blocks, per_block = (3, 10) if args.smoke else (15, 300)
    py_ours, py_peer = run_python(blocks, per_block)
    print()
    print(f"same 18-state error-state model, median ns per call ({blocks} blocks x {per_block} calls "
          "for the Python rows)")
    head = f"{'call':<14}{'ours C++':>12}{'ours via Python':>18}{'filterpy':>14}" \
           f"{'filterpy/ours C++':>20}{'filterpy/ours Py':>19}"
    print(head)
    for call in ("predict", "update_dvl", "update_depth"):
        c, o, p = cpp[call], py_ours[call], py_peer[call]
        print(f"{call:<14}{c:>12.0f}{o:>18.0f}{p:>14.0f}{p / c:>20.1f}{p / o:>19.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
