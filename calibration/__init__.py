"""Calibration tools of mvp-gnc: thrust curves fitted from manufacturer bench data, and the sensors'
mountings (DVL rotation, scale, lever arm, time offset; GNSS lever arm; depth zero; the
magnetometer's hard and soft iron and mount; the IMU's biases from static segments and its mount) from logs
(``calibrate_sensors``, docs/sensor_calibration.md; CLI ``mvp-gnc calibrate-sensors``).

>>> from mvp_gnc import calibration as cal
>>> table = cal.read_thrust_data(["T200_12V.csv", "T200_16V.csv"])      # doctest: +SKIP
>>> fit = cal.fit_thrust(table)                                           # doctest: +SKIP
>>> fit.force(0.5, 14.0)                                                  # doctest: +SKIP
>>> cal.write_curve_yaml("curve.yaml", fit.spec())                        # doctest: +SKIP

Commands are the vehicle's normalised command u in [-1, 1] (PWM mapped with u = (PWM − neutral) /
half_range, 1500 µs and 400 µs for the Blue Robotics ESCs); forces in N (kgf and lbf converted);
voltages in V. The fit (C++, Ceres) is monotone by construction, models the dead band, fits the
forward and reverse branches apart, and with data at several voltages a surface F(u, V) that is
written into the vehicle config as a ``voltage_table``. CLI: ``mvp-gnc fit-thrust``.
"""

from .fit import (CURRENT_TOLERANCE_A, MVP_T200_POLYNOMIAL, RobustLoss, ThrustCurveFit, ThrustFit, ThrustFitOptions,
                  ThrustObjective, ThrustTableFit, fit_thrust, fit_thrust_table,
                  current_table, make_options, polynomial_force, table_voltages, with_current)
from .metrics import curve_figures, data_dead_band, figures_frame, polyfit_curve
from .readers import (COMMAND_UNITS, FORCE_UNITS, CommandMapping, ThrustDataError,
                      normalize_command_unit, normalize_force_unit, read_thrust_csv,
                      read_thrust_data, read_thrust_xlsx, table_from_arrays)
from .maneuver import calibration_mission
from .imu import calibrate_imu, floating_port_depth, static_segments
from .sensors import (CalibrationInputError, SensorCalibration, calibrate_magnetometer, calibrate_sensors,
                      calibration_updates, dead_reckon, heading_from_magnetometer, magnetic_reference, mount_updates,
                      plot_magnetometer, plot_report, prepare_inputs, write_vehicle)
from .tracks import TrackAlignmentResult, TrackInputError, align_track_file, plot_alignment
from .yaml_io import (curve_block_lines, format_curve_block, update_vehicle_section,
                      update_vehicle_sensor_mounts, update_vehicle_thruster, write_curve_yaml)

__all__ = [
    "COMMAND_UNITS", "FORCE_UNITS", "CalibrationInputError", "SensorCalibration", "calibrate_magnetometer",
    "calibrate_sensors", "heading_from_magnetometer", "magnetic_reference", "plot_magnetometer",
    "TrackAlignmentResult", "TrackInputError", "align_track_file", "plot_alignment",
    "calibrate_imu", "floating_port_depth", "static_segments",
    "calibration_mission", "calibration_updates", "dead_reckon", "mount_updates", "plot_report", "prepare_inputs", "write_vehicle",
    "update_vehicle_sensor_mounts", "MVP_T200_POLYNOMIAL", "CommandMapping", "RobustLoss",
    "ThrustCurveFit", "ThrustDataError", "ThrustFit", "ThrustFitOptions", "ThrustObjective",
    "ThrustTableFit", "curve_block_lines", "curve_figures", "data_dead_band", "figures_frame",
    "fit_thrust", "fit_thrust_table",
    "format_curve_block", "make_options", "normalize_command_unit", "normalize_force_unit",
    "polyfit_curve", "polynomial_force", "read_thrust_csv", "read_thrust_data", "read_thrust_xlsx",
    "table_from_arrays", "table_voltages", "update_vehicle_section", "update_vehicle_thruster", "write_curve_yaml",
    "CURRENT_TOLERANCE_A", "current_table", "with_current",
]
