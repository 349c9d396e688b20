# mvp-vehicle in front of the simulated motor board (the project's simulator behind the board's byte
# protocol) on simulated time: the survey runs as fast as the machine allows, every byte over a
# socket pair. Uncomment a fault to see the program handle it (docs/vehicle_program.md).
motor_controller:
  transport: simulated
  # faults:
  #   link_loss: [{from_s: 100, to_s: 103}]      # the cable pulled for 3 s
  #   board_resets: [150]                        # the board restarts
  #   stuck_channels: [{channel: 2, from_s: 120}]
  #   corrupt: [{from_s: 50, to_s: 90, every_s: 0.5}]
clock: lockstep
