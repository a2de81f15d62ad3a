"""Pages that show what a run or a sweep did: ``view.html``, one self-contained file beside
the run's own files (every script and style inlined, the data as JSON, the video linked
relatively), drawn in the browser with Chart.js (bundled, MIT)."""

from cutpour.faces.view.run_page import run_data, write_run_page
from cutpour.faces.view.sweep_page import sweep_data, write_sweep_page

__all__ = ["run_data", "write_run_page", "sweep_data", "write_sweep_page"]
