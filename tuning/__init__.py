"""Log-driven tuning tools of mvp-gnc: identification of the vehicle's model from logs (Ceres).

>>> from mvp_gnc import tuning
>>> from mvp_gnc.analysis import logs
>>> sig = logs.read_project_log("log.csv", vehicle)                         # doctest: +SKIP
>>> ident = tuning.identify([sig], vehicle, [["u"], ["v", "r"]])              # doctest: +SKIP
>>> tuning.write_vehicle(ident, "vehicle.yaml")                              # doctest: +SKIP

The model identified is the simulator's own (docs/identification.md): total inertia, linear and
quadratic damping per DOF, with the thrusters' lag and the input delay. CLI: ``mvp-gnc identify``.
"""

from .identify import (GroupFit, Identification, IdentificationData, IdentificationOptions,
                       IdentifiedModel, SegmentRules, apply_model, canonical_dofs, damping_force, identify,
                       identify_model, model_acceleration, select_segments, simulate_model,
                       split_chunks, write_summary, write_vehicle)

__all__ = [
    "GroupFit", "Identification", "IdentificationData", "IdentificationOptions", "IdentifiedModel",
    "SegmentRules", "apply_model", "canonical_dofs", "damping_force", "identify", "identify_model",
    "model_acceleration", "select_segments", "simulate_model", "split_chunks", "write_summary",
    "write_vehicle",
]
