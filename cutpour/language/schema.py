"""JSON Schema of tree files, generated from the node registry (for yaml-language-server).

Each node type becomes a one-key object whose value lists its declared parameters (with
their types, defaults and docs) and its child keys, so an editor completes node types and
parameters, shows their docs on hover, and underlines unknown keys.
"""

from __future__ import annotations

from typing import Any

from cutpour.language.registry import KEY_PATTERN, TYPE_WORDS, NodeType, Param, Registry

__all__ = ["tree_schema", "file_schema"]

_JSON_TYPES = {"str": "string", "int": "integer", "float": "number", "bool": "boolean", "list": "array",
               "dict": "object", "object": "string", "key": "string"}
_REFERENCE = {"type": "string", "pattern": r"^(\$[A-Za-z_][A-Za-z0-9_]*|\{[A-Za-z_][A-Za-z0-9_]*\})$"}


def _param_schema(param: Param) -> dict[str, Any]:
    schema: dict[str, Any] = {}
    if param.type in _JSON_TYPES:
        schema["type"] = _JSON_TYPES[param.type]
    if param.type == "key":
        schema["pattern"] = "^" + KEY_PATTERN + "$"
    if param.type == "xy":
        schema["type"] = ["array", "null"] if param.default is None else "array"
        schema.update(items={"type": "number"}, minItems=2, maxItems=2)
    if param.type == "stand":
        schema.update(type="object", required=["xy"], additionalProperties=False,
                      properties={"xy": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2},
                                  "yaw_deg": {"type": "number"}})
    if param.type == "slice_plan":
        schema.update(type=["object", "null"] if param.default is None else "object", required=["index", "of", "at"],
                      additionalProperties=False,
                      properties={"index": {"type": "integer", "minimum": 1}, "of": {"type": "integer", "minimum": 1},
                                  "at": {"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3},
                                  "turned": {"type": ["boolean", "null"]},
                                  "over_joints": {"type": ["array", "null"], "items": {"type": "number"}}})
    if param.type == "pour_plan":  # only ever read from the blackboard (or left null)
        schema.update({"type": "null"} if param.default is None else {"not": {}})
    if param.choices:
        schema["enum"] = list(param.choices)
    if param.minimum is not None:
        schema["minimum"] = param.minimum
    description = param.doc + (f" [{param.unit}]" if param.unit else "")
    if not param.required:
        schema["default"] = param.default
    literal = schema or {}
    result: dict[str, Any] = {"anyOf": [literal, _REFERENCE]} if literal else {}
    result["description"] = description
    return result


def _node_schema(node_type: NodeType) -> dict[str, Any]:
    properties: dict[str, Any] = {p.name: _param_schema(p) for p in node_type.params}
    properties["name"] = {"type": "string", "description": "a stable label for this node"}
    for key in node_type.child_keys:
        properties[key] = (
            {"type": "array", "items": {"$ref": "#/$defs/node"}, "minItems": 1}
            if key == "children" else {"$ref": "#/$defs/node"}
        )
    body = {
        "type": ["object", "null"] if not node_type.child_keys and not any(p.required for p in node_type.params)
        else "object",
        "properties": properties,
        "additionalProperties": False,
        "required": [p.name for p in node_type.params if p.required] + list(node_type.child_keys),
    }
    return {"type": "object", "description": node_type.doc, "properties": {node_type.name: body},
            "required": [node_type.name], "additionalProperties": False}


def tree_schema(registry: Registry) -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of a cutpour tree file."""
    variants = []
    for node_type in registry:
        variants.append({"$ref": f"#/$defs/{node_type.name}"})
    subtree = {
        "type": "object",
        "description": "Expand another tree file here, with bound parameters.",
        "properties": {"subtree": {
            "type": "object",
            "properties": {"tree": {"type": "string"}, "with": {"type": "object"}, "name": {"type": "string"}},
            "required": ["tree"], "additionalProperties": False,
        }},
        "required": ["subtree"], "additionalProperties": False,
    }
    defs: dict[str, Any] = {t.name: _node_schema(t) for t in registry}
    for node_type in registry:
        for alias in node_type.aliases:
            aliased = _node_schema(node_type)
            aliased["properties"] = {alias: aliased["properties"][node_type.name]}
            aliased["required"] = [alias]
            defs[alias] = aliased
            variants.append({"$ref": f"#/$defs/{alias}"})
    defs["subtree"] = subtree
    variants.append({"$ref": "#/$defs/subtree"})
    defs["node"] = {"oneOf": variants}
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": "https://cutpour.invalid/schema/tree.json",
        "title": "cutpour tree",
        "type": "object",
        "properties": {
            "name": {"type": "string"},
            "doc": {"type": "string"},
            "params": {"type": "object", "additionalProperties": {
                "type": ["object", "null"],
                "properties": {"required": {"type": "boolean"}, "default": {}, "doc": {"type": "string"},
                               "type": {"enum": list(TYPE_WORDS)}},
                "additionalProperties": False,
            }},
            "root": {"$ref": "#/$defs/node"},
        },
        "required": ["name", "root"],
        "additionalProperties": False,
        "$defs": defs,
    }


def file_schema(kind: str, registry: Registry) -> dict[str, Any]:
    """The JSON Schema of ``kind`` files: tree (from the registry), or object, scenario and
    kitchen (from their pydantic models)."""
    if kind == "tree":
        return tree_schema(registry)
    from cutpour.files.knowledge import ObjectKnowledge
    from cutpour.files.scenario import Kitchen, Scenario

    model = {"object": ObjectKnowledge, "scenario": Scenario, "kitchen": Kitchen}[kind]
    schema = model.model_json_schema(by_alias=True)
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = f"cutpour {kind}"
    return schema
