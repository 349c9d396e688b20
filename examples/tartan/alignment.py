"""Prints which Tartan time base aligns the commanded wrench with the response (docs/log_readers.md):
the median cross-correlation lag and the mean peak correlation of each commanded force/torque with
the acceleration of its DOF, over logs 0-7, for header-stamp or receipt navigation times and uniform
or receipt wrench times.  Usage: python examples/tartan/alignment.py [DATA_DIR]"""

import sys
from pathlib import Path

import numpy as np

from mvp_gnc.analysis import logs

here = Path(__file__).resolve().parent
data = Path(sys.argv[1]) if len(sys.argv) > 1 else here.parents[2] / "shared" / "data" / "logs" / "tartan_auv_sysid"
print("nav time            wrench   median lag u v w r (s)     mean corr u v w r")
for tcol in ("field.header.stamp", "%time"):
    for retime in ("uniform", "none"):
        m = logs.load_mapping(here / "map.yaml")
        m.streams["nav"]["time"] = tcol
        m.streams["cmd"]["retime"] = retime
        res = []
        for i in range(8):
            s = logs.read_mapped(data / f"navigation_state_{i}.csv", m)
            res.append([logs.best_lag(s.time_s, s.wrench[:, j], np.gradient(s.velocity[:, j], s.dt_s), 2.0)
                        for j in (0, 1, 2, 5)])
        res = np.array(res)
        print(f"{tcol:<19} {retime:<8} {np.median(res[:, :, 0], axis=0).round(2)}   {res[:, :, 1].mean(axis=0).round(2)}")
