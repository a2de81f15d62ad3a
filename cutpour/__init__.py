"""cutpour: declarative YAML behaviour trees for a simulated PR2 that cuts and pours.

``cutpour.run(scenario, **options)`` runs one scenario and returns its report;
``cutpour.sweep(path, workers=..., ray=...)`` runs a sweep and returns its summary.
"""

__version__ = "0.1.0"

from cutpour.faces.api import run, sweep  # noqa: E402

__all__ = ["__version__", "run", "sweep"]
