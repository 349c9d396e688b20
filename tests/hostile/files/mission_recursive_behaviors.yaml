name: m
vehicle: vehicle.yaml
behaviors: &b {x: *b}
states: {}
initial: a
