"""Log-driven tuning tools of mvp-gnc: identification of the vehicle's model from logs (Ceres) and
PID auto-tuning of a control mode on that model (NLopt).

>>> from mvp_gnc import tuning
>>> from mvp_gnc.analysis import logs
>>> sig = logs.read_project_log("log.csv", vehicle)                         # doctest: +SKIP
>>> ident = tuning.identify([sig], vehicle, [["u"], ["v", "r"]])              # doctest: +SKIP
>>> tuning.write_vehicle(ident, "vehicle.yaml")                              # doctest: +SKIP
>>> t = tuning.tune(mvp_gnc.load_vehicle("vehicle.yaml"), "hold6", settle_s=10)  # doctest: +SKIP
>>> t.write_vehicle("vehicle.yaml")                                         # doctest: +SKIP

The model identified is the simulator's own (docs/identification.md): total inertia, linear and
quadratic damping per DOF, with the thrusters' lag and the input delay. CLI: ``mvp-gnc identify``.
Auto-tuning (docs/tuning.md): ``tune`` chooses the p, i, d of a mode by closed-loop simulation on the
model and its robustness corners, against SIMC and the config's gains. CLI: ``mvp-gnc tune``.
"""

from .identify import (GroupFit, Identification, IdentificationData, IdentificationOptions,
                       IdentifiedModel, SegmentRules, apply_model, canonical_dofs, damping_force, identify,
                       identify_model, model_acceleration, select_segments, simulate_model,
                       split_chunks, write_summary, write_vehicle)

from .autotune import (CORNERS, HAVE_AUTOTUNE, Tuning, gains_vehicle, make_options, round_gains,
                       spread_from_identification, tune)
from .autotune import write_summary as write_tuning_summary

__all__ = [
    "CORNERS", "HAVE_AUTOTUNE", "Tuning", "gains_vehicle", "make_options", "round_gains",
    "spread_from_identification", "tune", "write_tuning_summary",
    "GroupFit", "Identification", "IdentificationData", "IdentificationOptions", "IdentifiedModel",
    "SegmentRules", "apply_model", "canonical_dofs", "damping_force", "identify", "identify_model",
    "model_acceleration", "select_segments", "simulate_model", "split_chunks", "write_summary",
    "write_vehicle",
]
