"""Leaves that need no robot: waiting in simulated time, and reading or writing the blackboard."""

from __future__ import annotations

from typing import Any

from py_trees.common import Status

from cutpour.language.registry import Param, same_value

from .base import Leaf, MissingInput

__all__ = ["Wait", "SetValue", "Check", "Succeed", "Fail"]


class Wait(Leaf):
    """Stay RUNNING for `seconds` of simulated time, then succeed."""

    NODE_TYPE = "wait"
    PARAMS = (Param("seconds", "float", doc="how long", unit="s", minimum=0.0),)

    def setup(self, **kwargs: Any) -> None:
        super().setup(**kwargs)
        if self.context is None:
            raise RuntimeError(f"{self.name}: wait needs the run context's clock (setup(context=...))")

    def initialise(self) -> None:
        self.until = self.context.clock() + float(self.value("seconds"))

    def update(self) -> Status:
        left = self.until - self.context.clock()
        self.feedback_message = f"{max(left, 0.0):.2f} s left"
        return Status.SUCCESS if left <= 1e-12 else Status.RUNNING


class SetValue(Leaf):
    """Write `value` to blackboard key `key` (in this subtree's namespace) and succeed."""

    NODE_TYPE = "set"
    PARAMS = (
        Param("key", "key", doc="blackboard key to write", blackboard=False),
        Param("value", "any", doc="the value (may itself be a \"{key}\" to copy)"),
    )

    def __init__(self, name: str, params: dict[str, Any], namespace: str = ""):
        self.OUTPUTS = (params["key"],)  # per instance: the key is a parameter
        super().__init__(name, params, namespace)

    def update(self) -> Status:
        try:
            value = self.value("value")
        except MissingInput as missing:
            self.feedback_message = str(missing)
            return Status.FAILURE
        self.write(self.params["key"], value)
        self.feedback_message = f"{self.params['key']} = {value!r}"
        return Status.SUCCESS


class Check(Leaf):
    """Succeed when `value` equals `equals`, fail otherwise (a condition). Equal as validation
    types values: `true` is not `1`, `1` and `1.0` are equal, lists and mappings item by item."""

    NODE_TYPE = "check"
    CONDITION = True
    PARAMS = (
        Param("value", "any", doc="what to test, usually \"{key}\""),
        Param("equals", "any", doc="the expected value"),
    )

    def update(self) -> Status:
        try:
            value, expected = self.value("value"), self.value("equals")
        except MissingInput as missing:
            self.feedback_message = str(missing)
            return Status.FAILURE
        equal = same_value(value, expected)  # as validation types them: true is not 1
        self.feedback_message = f"{value!r} {'==' if equal else '!='} {expected!r}"
        return Status.SUCCESS if equal else Status.FAILURE


class Succeed(Leaf):
    """Succeed at once."""

    NODE_TYPE = "succeed"

    def update(self) -> Status:
        return Status.SUCCESS


class Fail(Leaf):
    """Fail at once with `reason` (a branch that must not be reached, or a clear refusal)."""

    NODE_TYPE = "fail"
    PARAMS = (Param("reason", "str", "failed on purpose", "the feedback message"),)

    def update(self) -> Status:
        self.feedback_message = str(self.value("reason"))
        return Status.FAILURE
