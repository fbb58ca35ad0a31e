"""``python -m contarm``: see contarm.cli."""
import sys

from .cli import main

sys.exit(main())
