"""What users touch (``cutpour.faces``): the command line (cli: ``bt-run``), the Python API
(api: ``cutpour.run``, ``cutpour.sweep``) and the pages a run and a sweep write (view)."""
