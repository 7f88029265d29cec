"""``python -m dlfkit`` runs the command line (see :mod:`dlfkit.cli`)."""
import sys

from .app.cli import main

sys.exit(main())
