name: m
vehicle: ../../../../../../etc/passwd
behaviors: {}
states: {}
initial: a
