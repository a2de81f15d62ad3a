"""The one way a planner says it cannot."""

__all__ = ["NodeFailure"]


class NodeFailure(Exception):
    """A node cannot do what it was asked (a planner found no way): the message, saying why in
    the robot's terms, is the node's feedback."""
