"""The rclpy-compatible API over the ar4sim graph: `init`, `spin`, `create_node`, `shutdown`.

Nodes, executors and the rest live in the modules rclpy has (`rclpy.node`, `rclpy.executors`,
...); all of them are one layer of names over `ar4sim.graph`, never a second graph.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ar4sim.graph.logger import add_console_handler as _add_console_handler
from ar4sim.rclpy.context import Context
from ar4sim.rclpy.signals import (
    SignalHandlerOptions,
    install_signal_handlers,
    uninstall_signal_handlers,
)
from ar4sim.rclpy.task import Future
from ar4sim.rclpy.utilities import get_default_context, ok, remove_ros_args, try_shutdown
from ar4sim.rclpy.utilities import shutdown as _shutdown

if TYPE_CHECKING:
    from ar4sim.rclpy.executors import Executor
    from ar4sim.rclpy.node import Node
    from ar4sim.rclpy.parameter import Parameter

__all__ = [
    "Context",
    "Future",
    "SignalHandlerOptions",
    "create_node",
    "get_default_context",
    "get_global_executor",
    "init",
    "ok",
    "remove_ros_args",
    "shutdown",
    "spin",
    "spin_once",
    "spin_until_future_complete",
    "try_shutdown",
]


def init(
    args: list[str] | None = None,
    *,
    context: Context | None = None,
    domain_id: int | None = None,
    signal_handler_options: SignalHandlerOptions | None = None,
) -> None:
    """Initialise `context` (default: the default context) with `args` (`--ros-args ...`)."""
    context = get_default_context() if context is None else context
    if signal_handler_options is None:
        signal_handler_options = (
            SignalHandlerOptions.ALL
            if context is get_default_context()
            else SignalHandlerOptions.NO
        )
    context.init(args, domain_id=domain_id)
    install_signal_handlers(signal_handler_options)
    # rclpy's init sets up rcutils' console output: node loggers print INFO and above to
    # stderr from here on (for the rest of the process, as in rclpy).
    _add_console_handler()


# rclpy's global executor: one per default context, dropped at its shutdown.
_global_executor: Executor | None = None


def get_global_executor() -> Executor:
    """Return the SingleThreadedExecutor that `spin` uses when given none."""
    global _global_executor
    if _global_executor is None:
        from ar4sim.rclpy.executors import SingleThreadedExecutor

        executor = SingleThreadedExecutor()
        _global_executor = executor

        def reset() -> None:
            global _global_executor
            executor.shutdown()
            if _global_executor is executor:
                _global_executor = None

        get_default_context().on_shutdown(reset)
    return _global_executor


def shutdown(*, context: Context | None = None, uninstall_handlers: bool | None = None) -> None:
    """Shut down `context` (default: the default context): its nodes leave the graph."""
    _shutdown(context=context)
    if uninstall_handlers or (
        uninstall_handlers is None and (context is None or context is get_default_context())
    ):
        uninstall_signal_handlers()


def create_node(
    node_name: str,
    *,
    context: Context | None = None,
    cli_args: list[str] | None = None,
    namespace: str | None = None,
    use_global_arguments: bool = True,
    enable_rosout: bool = True,
    start_parameter_services: bool = True,
    parameter_overrides: list[Parameter] | None = None,
    allow_undeclared_parameters: bool = False,
    automatically_declare_parameters_from_overrides: bool = False,
    enable_logger_service: bool = False,
) -> Node:
    """Return a new `rclpy.node.Node`."""
    from ar4sim.rclpy.node import Node

    return Node(
        node_name,
        context=context,
        cli_args=cli_args,
        namespace=namespace,
        use_global_arguments=use_global_arguments,
        enable_rosout=enable_rosout,
        start_parameter_services=start_parameter_services,
        parameter_overrides=parameter_overrides,
        allow_undeclared_parameters=allow_undeclared_parameters,
        automatically_declare_parameters_from_overrides=(
            automatically_declare_parameters_from_overrides
        ),
        enable_logger_service=enable_logger_service,
    )


def spin_once(
    node: Node, *, executor: Executor | None = None, timeout_sec: float | None = None
) -> None:
    """Run one callback of `node` (waiting up to `timeout_sec`)."""
    executor = get_global_executor() if executor is None else executor
    added = False
    try:
        added = executor.add_node(node)
        executor.spin_once(timeout_sec=timeout_sec)
    finally:
        if added:
            executor.remove_node(node)


def spin(node: Node, executor: Executor | None = None) -> None:
    """Run the callbacks of `node` until its context is shut down."""
    executor = get_global_executor() if executor is None else executor
    try:
        executor.add_node(node)
        while executor.context.ok():
            executor.spin_once()
    finally:
        executor.remove_node(node)


def spin_until_future_complete(
    node: Node, future: Any, executor: Executor | None = None, timeout_sec: float | None = None
) -> None:
    """Run the callbacks of `node` until `future` is done or `timeout_sec` passed."""
    executor = get_global_executor() if executor is None else executor
    added = False
    try:
        added = executor.add_node(node)
        executor.spin_until_future_complete(future, timeout_sec)
    finally:
        if added:
            executor.remove_node(node)
