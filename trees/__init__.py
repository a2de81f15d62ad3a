"""Package data: the built-in YAML files of this folder (docs/architecture.md)."""
