# Mapping of the Tartan AUV `rostopic echo -p` CSV logs (../shared/data/logs/tartan_auv_sysid) for
# mvp_gnc.analysis.logs.read_mapped / `mvp-gnc identify --map`. A log is given by its
# navigation_state_N.csv; its wrench_N.csv is found beside it.
format: rostopic_csv
time_unit: ns
rate_Hz: 20
# The navigation comes at an irregular 8-17 Hz with holes of up to 0.33 s: those are interpolated
# (0.33 s is short against the vehicle's response); only holes above 8 x 0.05 s = 0.4 s are gaps.
gap_factor: 8
streams:
  # Navigation by its header stamp (when the state was estimated), not %time (when rostopic received
  # it; the receipts come in bursts). The wrench topic has no header and its receipts come in bursts
  # too (pauses of about 0.25 s): 3000 messages over 60 s are a 50 Hz publisher, so its times are
  # spread uniformly over the receipt span (retime: uniform).
  # docs/log_readers.md shows the cross-correlation behind this choice.
  nav: {file: "navigation_state{suffix}", time: field.header.stamp}
  cmd: {file: "wrench{suffix}", time: "%time", retime: uniform}
signals:
  position: {stream: nav, fields: [field.position.x, field.position.y, field.position.z], frame: ned}
  attitude: {stream: nav, fields: [field.orientation.x, field.orientation.y, field.orientation.z], frame: euler_zyx}
  velocity: {stream: nav, fields: [field.velocity.x, field.velocity.y, field.velocity.z], frame: world}
  rates: {derive: attitude}   # angular_velocity is logged empty (about 1e-7)
  wrench: {stream: cmd, fields: [field.force.x, field.force.y, field.force.z, field.torque.x, field.torque.y, field.torque.z], frame: body}
