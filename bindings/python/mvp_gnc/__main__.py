"""``python -m mvp_gnc`` is the ``mvp-gnc`` command."""

import sys

from .cli import main

sys.exit(main())
