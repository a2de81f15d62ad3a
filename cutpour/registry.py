"""The plug-in API's import path for node types and their parameters (docs/authoring.md:
``from cutpour.registry import Param``): what :mod:`cutpour.language.registry` defines."""

from cutpour.language.registry import *  # noqa: F401,F403
from cutpour.language.registry import __all__  # noqa: F401
