"""
mvp-gnc C++ core (use the mvp_gnc package, which re-exports it).
"""
from __future__ import annotations
from . import core
from . import actuators
from . import config
from . import allocation
from . import control
from . import simulation
from . import guidance
from . import runtime
from . import navigation
from . import calibration
from . import tuning
from . import reference
from . import imaging
__all__: list[str] = ['HAVE_CALIBRATION', 'HAVE_IMAGING', 'HAVE_REFERENCE', 'HAVE_TUNING', 'actuators', 'allocation', 'calibration', 'config', 'control', 'core', 'guidance', 'imaging', 'navigation', 'reference', 'runtime', 'simulation', 'tuning']
HAVE_CALIBRATION: bool = True
HAVE_IMAGING: bool = True
HAVE_REFERENCE: bool = True
HAVE_TUNING: bool = True
__version__: str = '0.1.0'
