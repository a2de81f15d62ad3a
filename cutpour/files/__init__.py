"""The files users write (``cutpour.files``), as models checked with file:line:column: YAML
with line numbers (yamlsource, modelcheck, diagnostics), object knowledge, scenarios and their
kitchens and the checks of a scene (scenario, scene_checks), faults, sweep files, validation
(validate), what the CLI and the API take (arguments) and the cases a sweep draws (sampling)."""
