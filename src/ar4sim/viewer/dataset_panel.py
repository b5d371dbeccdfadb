"""The "dataset" folder: start, save and discard the episodes of a running `ar4sim dataset record`.

The buttons call the recorder's std_srvs/Trigger services and show its answer; the line above
them follows the recorder's latched `~/status` topic, so the page says what is being recorded
whichever way the episode was started (keyboard, pad or page). Without a recorder a button
says that none answers and how to start one.
"""

from __future__ import annotations

import html
from typing import TYPE_CHECKING, Any

from ar4sim.viewer.service_calls import call_service

if TYPE_CHECKING:
    from ar4sim.graph import Node

RECORDER = "/dataset_recorder"
TRIGGER = "std_srvs/srv/Trigger"
BUTTONS = (("start episode", "start_episode"), ("save episode", "stop_episode"),
           ("discard episode", "discard_episode"))
HINT = (" (start one: `ar4sim dataset record --arm left --task TEXT -o DIR`, "
        "on this ROS_DOMAIN_ID)")


class DatasetPanel:
    """The folder's buttons and status line, acting on the recorder at `recorder`."""

    def __init__(self, gui: Any, node: Node, recorder: str = RECORDER) -> None:
        from ar4sim.graph import DurabilityPolicy, QoSProfile

        self.node = node
        self._clients = {
            service: node.create_client(TRIGGER, f"{recorder}/{service}")
            for _, service in BUTTONS
        }
        with gui.add_folder("dataset", expand_by_default=False):
            self.status_md = gui.add_markdown("*no recorder has said anything yet*")
            self.buttons = {}
            for label, service in BUTTONS:
                button = gui.add_button(label)
                button.on_click(lambda _event, s=service: self.press(s))
                self.buttons[service] = button
            self.answer_md = gui.add_markdown("")
        self._status = node.create_subscription(
            "std_msgs/msg/String", f"{recorder}/status", self._on_status,
            QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL))

    def close(self) -> None:
        """Leave the graph (the viewer's node stays): no status or answer updates the folder."""
        self.node.destroy_subscription(self._status)
        for client in self._clients.values():
            self.node.destroy_client(client)

    def _on_status(self, msg: Any) -> None:
        self.status_md.content = f"recorder: {html.escape(msg.data)}"

    def press(self, service: str) -> None:
        """Call the recorder's `service` (a Trigger) and show its answer when it comes."""
        client = self._clients[service]
        self.answer_md.content = f"*{service}…*"
        call_service(self.node, client, client.new_request(), self._answered, "dataset panel",
                     HINT)

    def _answered(self, answer: Any, error: str) -> None:
        if answer is None:
            self.answer_md.content = html.escape(error)
        else:
            mark = "" if answer.success else "refused: "
            self.answer_md.content = html.escape(mark + answer.message)
