"""mvp-gnc: guidance, navigation and control for autonomous underwater vehicles.

The C++ core (``mvp_gnc._core``) re-exported with a Python face. Conventions (docs/conventions.md):
world frame NED, body frame FRD with its origin at the CG, DOFs in the order
``x y z roll pitch yaw u v w p q r``, SI units, angles in radians, quaternions (w, x, y, z).

>>> import mvp_gnc
>>> vehicle = mvp_gnc.load_vehicle("examples/alpha/vehicle.yaml")   # doctest: +SKIP
>>> curve = vehicle.thruster("surge").curve()                       # doctest: +SKIP
>>> curve.command(10.0)                                             # doctest: +SKIP
"""

from ._core import (
    DOF_NAMES,
    HAVE_CALIBRATION,
    MIN_COS_PITCH,
    Articulation,
    ConfigError,
    ConfigIssue,
    ControlMode,
    Dof,
    Hull,
    HullShape,
    Hydrodynamics,
    Limits,
    PidGains,
    Pose,
    RigidBody,
    Sensor,
    SensorType,
    Status,
    Thruster,
    ThrusterKind,
    ThrustCommand,
    ThrustCurve,
    ThrustCurveShape,
    ThrustCurveSpec,
    Vehicle,
    __version__,
    euler_from_quaternion,
    euler_from_rotation,
    euler_rate_matrix,
    load_vehicle,
    load_vehicle_string,
    parse_dof,
    quaternion_from_euler,
    rotation_from_euler,
    save_vehicle,
    wrap_angle,
)

__all__ = [
    "DOF_NAMES",
    "HAVE_CALIBRATION",
    "MIN_COS_PITCH",
    "Articulation",
    "ConfigError",
    "ConfigIssue",
    "ControlMode",
    "Dof",
    "Hull",
    "HullShape",
    "Hydrodynamics",
    "Limits",
    "PidGains",
    "Pose",
    "RigidBody",
    "Sensor",
    "SensorType",
    "Status",
    "Thruster",
    "ThrusterKind",
    "ThrustCommand",
    "ThrustCurve",
    "ThrustCurveShape",
    "ThrustCurveSpec",
    "Vehicle",
    "__version__",
    "euler_from_quaternion",
    "euler_from_rotation",
    "euler_rate_matrix",
    "load_vehicle",
    "load_vehicle_string",
    "parse_dof",
    "quaternion_from_euler",
    "rotation_from_euler",
    "save_vehicle",
    "wrap_angle",
]
