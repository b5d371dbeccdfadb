"""The exceptions of tf2 (as `tf2_py` defines them) and of tf2_ros's buffer interface."""

from __future__ import annotations


class TransformException(Exception):
    """The root of every tf2 error: a transform could not be looked up or stored."""


class LookupException(TransformException):
    """A frame passed to a lookup is not in the buffer."""


class ConnectivityException(TransformException):
    """The two frames are in the buffer but in trees that do not meet."""


class ExtrapolationException(TransformException):
    """The time asked for lies outside the data the buffer holds for a frame of the chain."""


class InvalidArgumentException(TransformException):
    """An argument is malformed: an empty frame id, or one that starts with '/'."""


class TimeoutException(TransformException):
    """A transform did not become available within the timeout."""


class TypeException(Exception):
    """`Buffer.transform` was given a type it has no conversion for."""


class NotImplementedException(Exception):
    """A buffer interface method that the implementation does not provide."""
