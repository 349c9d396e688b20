# The articulated AUV's hardware links for mvp-vehicle (docs/vehicle_program.md): MVP's motor board
# on its USB CDC port. Channel map: the wiring of OUR example vehicle (check each thruster's
# direction on the bench with examples/tools/check_thruster_directions.py before the first dive).
motor_controller:
  transport: serial
  device: /dev/ttyACM0
  baud: 115200
  thrusters:
    - {thruster: heave_bow, channel: 0}
    - {thruster: sway_bow, channel: 1}
    - {thruster: stern_port, channel: 2}
    - {thruster: stern_starboard, channel: 3, direction: -1}   # a reversed propeller
  servos:
    - {thruster: stern_port, channel: 4, neutral: 0.5, range_rad: 2.356}
    - {thruster: stern_starboard, channel: 5, neutral: 0.5, range_rad: 2.356}
  link_timeout_s: 0.4
clock: wall
watchdog_cycles: 3
realtime_priority: 50          # SCHED_FIFO when permitted (setcap cap_sys_nice+ep mvp-vehicle)
