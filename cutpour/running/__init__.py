"""Running and reporting (``cutpour.running``): one run (scenario_run, runner: the tick loop),
what it measures and writes (report, clearance, replay), how a run is stopped and keeps what
it did (interrupts), and sweeps (sweeping, sweep_runner: the cases drawn, run on a pool
or Ray)."""
