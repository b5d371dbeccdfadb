"""`ar4sim moveit plan|execute|go ARM …`: a goal for one arm's move_group, from the command line.

`plan` asks `<arm>/move_action` for a plan only; `go` plans and executes in one goal, as
MoveGroupInterface's `move()` does; `execute` plans first and then runs the plan through
`<arm>/execute_trajectory`, as RViz's Plan then Execute buttons do. The goal is a named state of
the SRDF (`--named upright`, read from the move_group's `robot_description_semantic`), joint
positions (`--joints …`, one per joint of the group) or a pose of the group's tip link
(`--pose x y z qx qy qz qw`, in the planning frame). Each prints the error code's name, the
planning time and the trajectory's duration; the exit status is 0 only when every step answered
SUCCESS (1 otherwise, 2 on bad input).
"""

from __future__ import annotations

import argparse
import time
from typing import TYPE_CHECKING, Any

from ar4sim.cli import _graph
from ar4sim.cli._graph import EXIT_OK, CommandFailedError, UsageError, command, print_line
from ar4sim.planning.goal_messages import joint_constraints, pose_constraints

if TYPE_CHECKING:
    from ar4sim.graph import Node, SingleThreadedExecutor
    from ar4sim.msgs import TypeStore

MOVE_GROUP = "moveit_msgs/action/MoveGroup"
EXECUTE = "moveit_msgs/action/ExecuteTrajectory"
ERROR_CODES = "moveit_msgs/msg/MoveItErrorCodes"
SUCCESS = 1
DEFAULT_GROUP = "ar_manipulator"
# What RViz's MotionPlanning panel sends by default in this example (spec: moveit_left.rviz).
DEFAULT_ATTEMPTS = 10
DEFAULT_PLANNING_TIME_S = 5.0
# A pose goal as MoveGroupInterface builds one: a 1 mm sphere and 1 mrad about each axis.
FAILURE = 1  # exit status when a step did not answer SUCCESS


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `moveit` verb and its sub-verbs."""
    parser = sub.add_parser("moveit", help="plan and move an arm through its move_group")
    verbs = _graph.add_verb_parsers(parser, "moveit_verb")
    for verb, text in (("plan", "plan a motion and print it, without moving"),
                       ("go", "plan and execute in one goal"),
                       ("execute", "plan, then execute the plan through execute_trajectory")):
        p = verbs.add_parser(verb, help=text)
        p.add_argument("arm", help="the arm's namespace: left, right, /left … (/ for a single arm)")
        goal = p.add_mutually_exclusive_group(required=True)
        goal.add_argument("--named", metavar="NAME", help="a group state of the SRDF (upright …)")
        goal.add_argument("--joints", metavar="RAD", type=float, nargs="+",
                          help="one position per joint of the group, in order")
        goal.add_argument("--pose", metavar="V", type=float, nargs=7,
                          help="x y z qx qy qz qw of the tip link in the planning frame")
        p.add_argument("--group", default=DEFAULT_GROUP, help=f"planning group ({DEFAULT_GROUP})")
        p.add_argument("--planner", default="", help="planner id (the group's default)")
        p.add_argument("--attempts", type=_graph.positive_int, default=DEFAULT_ATTEMPTS)
        p.add_argument("--planning-time", type=_graph.positive_float,
                       default=DEFAULT_PLANNING_TIME_S, help="seconds the planner may take")
        p.add_argument("--velocity", type=_scaling, default=1.0, help="velocity scaling (0, 1]")
        p.add_argument("--acceleration", type=_scaling, default=1.0,
                       help="acceleration scaling (0, 1]")
        _graph.add_timeout_argument(p, "the move_group, and then for each answer", default=60.0)
        p.set_defaults(func=command(_run), moveit_action=verb)


def _scaling(text: str) -> float:
    value = _graph.positive_float(text)
    if value > 1.0:
        raise argparse.ArgumentTypeError(f"{text} is not in (0, 1]")
    return value


def namespace_of(arm: str) -> str:
    """Return the arm's namespace as names are built on it: `left`, `/left/` → `/left`, `/` → ``.

    `/` is the root namespace of a single arm (annin_ar4_moveit_config's moveit.launch.py).
    """
    if not arm.strip():
        raise UsageError("the arm is a namespace such as left or /left (/ for a single arm "
                         "without one), not empty")
    name = "/" + arm.strip().strip("/")
    return "" if name == "/" else name


def _run(args: argparse.Namespace) -> int:
    namespace = namespace_of(args.arm)
    store = _graph.message_store()
    with _graph.open_context(needs_store=True) as ctx:
        from ar4sim.graph import ActionClient, SingleThreadedExecutor

        node = _graph.cli_node(ctx, "moveit")
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        try:
            move = ActionClient(node, MOVE_GROUP, f"{namespace}/move_action")
            _wait_for_server(move, f"{namespace}/move_action", args.timeout)
            constraints = _goal_constraints(args, node, namespace, store)
            plan_only = args.moveit_action != "go"
            goal = _graph.fill(store, f"{MOVE_GROUP}_Goal", {
                "request": _request(args, constraints),
                "planning_options": {"plan_only": plan_only, "planning_scene_diff": {
                    "is_diff": True, "robot_state": {"is_diff": True}}},
            }, "goal")
            result = _send(executor, move, goal, args.timeout, f"{namespace}/move_action")
            trajectory = result.planned_trajectory.joint_trajectory
            code = int(result.error_code.val)
            print_line(f"{'plan' if plan_only else 'go'}: {error_name(store, code)}")
            print_line(f"planning time: {float(result.planning_time):.3f} s")
            print_line(f"trajectory: {len(trajectory.points)} points, "
                       f"{duration_s(trajectory):.3f} s")
            if code != SUCCESS or args.moveit_action != "execute":
                return EXIT_OK if code == SUCCESS else FAILURE
            execute = ActionClient(node, EXECUTE, f"{namespace}/execute_trajectory")
            _wait_for_server(execute, f"{namespace}/execute_trajectory", args.timeout)
            goal = store.new(f"{EXECUTE}_Goal", trajectory=result.planned_trajectory)
            done = _send(executor, execute, goal, args.timeout, f"{namespace}/execute_trajectory")
            code = int(done.error_code.val)
            print_line(f"execute: {error_name(store, code)}")
            return EXIT_OK if code == SUCCESS else FAILURE
        finally:
            executor.shutdown()
            node.destroy_node()


def _request(args: argparse.Namespace, constraints: dict[str, Any]) -> dict[str, Any]:
    return {
        "group_name": args.group,
        "start_state": {"is_diff": True},
        "goal_constraints": [constraints],
        "planner_id": args.planner,
        "num_planning_attempts": args.attempts,
        "allowed_planning_time": args.planning_time,
        "max_velocity_scaling_factor": args.velocity,
        "max_acceleration_scaling_factor": args.acceleration,
    }


def _goal_constraints(args: argparse.Namespace, node: Node, namespace: str,
                      store: TypeStore) -> dict[str, Any]:
    """Return the goal's moveit_msgs/Constraints as values to fill a message with."""
    if args.pose is not None:
        return pose_constraints(args.pose, _tip_link(node, namespace, args), "world")
    if args.named is not None:
        positions = named_state(node, namespace, args.group, args.named, args.timeout)
    else:
        joints = _group_joints(node, namespace, args)
        if len(args.joints) != len(joints):
            raise UsageError(f"group {args.group} has {len(joints)} joints "
                             f"({', '.join(joints)}); --joints gave {len(args.joints)} values")
        positions = dict(zip(joints, args.joints, strict=True))
    return joint_constraints(positions)


def _descriptions(node: Node, namespace: str, timeout_s: float | None) -> tuple[Any, Any]:
    """Return the URDF and SRDF models the arm's move_group was given."""
    from ar4sim.cli.param import _ParameterClient
    from ar4sim.description.errors import DescriptionError
    from ar4sim.description.srdf import parse_srdf
    from ar4sim.description.urdf import parse_urdf

    target = f"{namespace}/move_group"
    client = _ParameterClient(node, target, timeout_s if timeout_s is not None else 60.0)
    names = ["robot_description", "robot_description_semantic"]
    texts = [str(v.string_value) for v in client.values(names)]
    if len(texts) != 2 or not all(texts):
        raise CommandFailedError(f"{target} lacks {' or '.join(names)} to read its groups from")
    try:
        return (parse_urdf(texts[0], f"{target} robot_description"),
                parse_srdf(texts[1], f"{target} robot_description_semantic"))
    except DescriptionError as exc:
        raise CommandFailedError(str(exc)) from exc


def _group(semantic: Any, name: str) -> Any:
    groups = semantic.groups
    if name not in groups:
        raise UsageError(f"no planning group {name!r}; the SRDF has: {', '.join(sorted(groups))}")
    return groups[name]


def _group_joints(node: Node, namespace: str, args: argparse.Namespace) -> list[str]:
    """Return the joints of the group that move, in the SRDF's order."""
    urdf, semantic = _descriptions(node, namespace, args.timeout)
    group = _group(semantic, args.group)
    return [j for j in group.joints if j in urdf.joints and urdf.joints[j].moves
            and urdf.joints[j].mimic is None]


def _tip_link(node: Node, namespace: str, args: argparse.Namespace) -> str:
    """Return the group's tip: its chain's tip, else the child of its last joint."""
    urdf, semantic = _descriptions(node, namespace, args.timeout)
    group = _group(semantic, args.group)
    if group.chains:
        return str(group.chains[-1][1])
    if group.joints and group.joints[-1] in urdf.joints:
        return str(urdf.joints[group.joints[-1]].child)
    raise UsageError(f"group {args.group} has no chain or joints to put at a pose")


def named_state(node: Node, namespace: str, group: str, name: str,
                timeout_s: float | None) -> dict[str, float]:
    """Return the joint positions of the SRDF's group state `name` of `group`."""
    _urdf, semantic = _descriptions(node, namespace, timeout_s)
    _group(semantic, group)
    for state in semantic.group_states:
        if state.group == group and state.name == name:
            return {joint: float(value) for joint, value in state.values.items()}
    known = sorted(s.name for s in semantic.group_states if s.group == group)
    raise UsageError(f"group {group} has no named state {name!r}; it has: "
                     f"{', '.join(known) or 'none'}")


def error_name(store: TypeStore, code: int) -> str:
    """Return the MoveItErrorCodes constant named by `code` (or the number)."""
    for name, value in store.constants(ERROR_CODES).items():
        if value == code:
            return str(name)
    return f"error code {code}"


def duration_s(trajectory: Any) -> float:
    """Return the time of a JointTrajectory's last point."""
    if not trajectory.points:
        return 0.0
    last = trajectory.points[-1].time_from_start
    return float(last.sec) + float(last.nanosec) * 1e-9


def _wait_for_server(client: Any, name: str, timeout_s: float | None) -> None:
    _graph.wait_until(lambda: True if client.server_is_ready() else None, timeout_s,
                      f"action server {name}",
                      notice=f"waiting for {name} (is the arm's move_group running?)")


def _send(executor: SingleThreadedExecutor, client: Any, goal: Any, timeout_s: float | None,
          name: str) -> Any:
    """Send `goal` and return its result message; CommandFailedError where there is none."""
    deadline = None if timeout_s is None else time.monotonic() + timeout_s
    handle = _spin(executor, client.send_goal_async(goal), deadline, f"answer of {name}")
    if not handle.accepted:
        raise CommandFailedError(f"{name} rejected the goal")
    answer = _spin(executor, handle.get_result_async(), deadline, f"result of {name}")
    return answer.result


def _spin(executor: SingleThreadedExecutor, future: Any, deadline: float | None,
          what: str) -> Any:
    while not future.done():
        if deadline is not None and time.monotonic() >= deadline:
            raise _graph.WaitTimeoutError(f"no {what} within the --timeout")
        executor.spin_once(timeout_s=0.05)
    error = future.exception()
    if error is not None or future.result() is None:
        raise CommandFailedError(f"no {what}: {error or 'no answer'}")
    return future.result()
