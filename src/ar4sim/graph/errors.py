"""Errors of the node graph: one root, and the few cases a caller wants to tell apart."""

from __future__ import annotations


class GraphError(Exception):
    """Root of every error the graph raises."""


class InvalidQoSError(GraphError, ValueError):
    """A QoS profile holds a value the graph cannot honour."""


class ContextClosedError(GraphError, RuntimeError):
    """The Context (or the node) was used after it was closed."""


class ServiceTimeoutError(GraphError, TimeoutError):
    """A service call got no response within its timeout."""


class ServiceUnavailableError(ServiceTimeoutError):
    """A service call found no server to answer it: the call ended before its timeout."""


class ServiceCallError(GraphError, RuntimeError):
    """A service answered with an error, or its response could not be read."""


class ActionError(GraphError, RuntimeError):
    """An action goal could not be sent, tracked or answered."""
