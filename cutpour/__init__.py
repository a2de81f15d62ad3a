"""cutpour: declarative YAML behaviour trees for a simulated PR2 that cuts and pours."""

__version__ = "0.1.0"
__all__ = ["__version__"]
