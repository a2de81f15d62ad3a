"""The documented import path of the independent collision replay (docs/states.md:
``cutpour.replay.replay(states, kitchen)``): what :mod:`cutpour.running.replay` defines."""

from cutpour.running.replay import *  # noqa: F401,F403
from cutpour.running.replay import __all__  # noqa: F401
