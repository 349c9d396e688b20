// Fixture for scripts/check_layering.py: the vehicle's loop may not include the simulator.

#include "mvp/simulation/simulator.hpp"
