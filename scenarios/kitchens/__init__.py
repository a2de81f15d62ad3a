"""Package data: the built-in YAML files of this folder (see DESIGN.md)."""
