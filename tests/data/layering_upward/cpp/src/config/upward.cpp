// A fixture for scripts/check_layering.py: config including guidance must be reported.
#include "mvp/core/types.hpp"
#include "mvp/guidance/helm.hpp"
