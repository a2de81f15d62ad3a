"""The tree language (``cutpour.language``): YAML trees compiled to py_trees (compiler), the
node types and their typed parameters (registry, nodes_registry), the control nodes (control),
the blackboard's reads checked against its writes before the first tick (contracts), and what
is made from a tree without running it: renderings, the JSON schema, the node reference."""
