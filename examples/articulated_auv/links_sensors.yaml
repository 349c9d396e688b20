# mvp-vehicle in front of the simulated motor board with every navigation sensor behind its own
# bytes (docs/vehicle_program.md, docs/sensor_protocols.md): the DVL A50's JSON on a loopback TCP
# port, the GNSS's NMEA 0183 and the AHRS's VectorNav VNYMR on socket pairs (ptys on the wall
# clock), the depth from the board's BARR. Simulated time: the survey runs as fast as the machine
# allows. Faults to try: `simulation.faults` in the mission (a DVL outage), or the board's
# depth_garbage below.
motor_controller:
  transport: simulated
  # faults:
  #   depth_garbage: [{from_s: 100, to_s: 110}]   # BARR reports with garbage numbers
sensors:
  dvl: {transport: simulated}
  gnss: {transport: simulated, uere_m: 2.0}
  ahrs: {transport: simulated}   # VectorNav VNYMR at the IMU's 100 Hz: the filter's predict
clock: lockstep
