"""The ``bt-run`` command line (placeholder replaced below)."""
def main() -> int:
    return 0
