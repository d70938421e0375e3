"""A meshcat window that needs no server: it keeps the scene tree exactly as meshcat's
ZMQ/websocket bridge does and renders the same self-contained static HTML
(``Visualizer.static_html()``: the viewer's ``main.min.js`` inlined, one base64
msgpack command per object, property, transform and animation).

Use it as ``meshcat.Visualizer(window=OfflineWindow())``; pinocchio's
``MeshcatVisualizer.initViewer(viewer=...)`` accepts that visualizer unchanged.
"""

from __future__ import annotations

import os
from typing import Any


def require_meshcat() -> Any:
    try:
        import meshcat
        import meshcat.servers.zmqserver  # noqa: F401  (create_command, VIEWER_ROOT)
        import umsgpack  # noqa: F401
    except ImportError as exc:  # pragma: no cover - the stack pins meshcat
        from ..exceptions import DependencyError

        raise DependencyError("meshcat is required for replays: pip install 'meshcat>=0.3.2'") from exc
    return meshcat


class OfflineWindow:
    """Stand-in for ``meshcat.visualizer.ViewerWindow`` that records commands offline."""

    web_url = ""

    def __init__(self) -> None:
        require_meshcat()
        from meshcat.servers.tree import SceneTree

        self._SceneTree = SceneTree
        self.tree = SceneTree()

    def send(self, command: Any) -> None:
        """Apply a meshcat command to the scene tree (same semantics as the bridge)."""
        import umsgpack
        from meshcat.servers.tree import find_node

        data = command.lower()
        cmd = data["type"]
        path = [p for p in data["path"].split("/") if p]
        packed = umsgpack.packb(data)
        node = find_node(self.tree, path)
        if cmd == "set_transform":
            node.transform = packed
        elif cmd == "set_object":
            node.object = packed
            node.properties = []
        elif cmd == "set_property":
            node.properties.append(packed)
        elif cmd == "set_animation":
            node.animation = packed
        elif cmd == "delete":
            if path:
                parent = find_node(self.tree, path[:-1])
                parent.pop(path[-1], None)
            else:
                self.tree = self._SceneTree()
        else:
            raise ValueError(f"unsupported meshcat command {cmd!r}")

    def commands(self) -> list[bytes]:
        """The packed commands that rebuild the scene, in the bridge's order."""
        from meshcat.servers.tree import walk

        out: list[bytes] = []
        for node in walk(self.tree):
            if node.object is not None:
                out.append(node.object)
            out.extend(node.properties)
            if node.transform is not None:
                out.append(node.transform)
            if node.animation is not None:
                out.append(node.animation)
        return out

    def static_html(self, title: str = "MeshCat", caption_html: str = "") -> str:
        """Self-contained HTML (no network access needed) of the current scene; ``caption_html``
        is shown in a small box at the bottom left (trusted text, already escaped)."""
        from meshcat.servers.zmqserver import VIEWER_ROOT, create_command

        with open(os.path.join(VIEWER_ROOT, "main.min.js")) as stream:
            mainminjs = stream.read()
        commands = "".join(create_command(c) for c in self.commands())
        return f"""<!DOCTYPE html>
<html>
<head><meta charset="utf-8"><title>{title}</title></head>
<body>
<div id="meshcat-pane"></div>
{'<div id="wholebody-caption">' + caption_html + '</div>' if caption_html else ''}
<script>
{mainminjs}
</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
{commands}
</script>
<style>
body {{ margin: 0; }}
#meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}
#wholebody-caption {{ position: absolute; left: 8px; bottom: 8px; padding: 6px 9px; font: 12px sans-serif;
  color: #fff; background: rgba(0, 0, 0, 0.55); border-radius: 4px; pointer-events: none; }}
</style>
<script id="embedded-json"></script>
</body>
</html>
"""

    def get_scene(self) -> str:
        """What ``meshcat.Visualizer.static_html()`` asks its window for."""
        return self.static_html()

    # ViewerWindow API used by meshcat.Visualizer / pinocchio that has no meaning offline
    def get_image(self) -> Any:  # pragma: no cover
        raise NotImplementedError("an offline meshcat window cannot capture images")

    def close(self) -> None:
        pass


def offline_visualizer() -> Any:
    """A ``meshcat.Visualizer`` drawing into a fresh :class:`OfflineWindow`."""
    meshcat = require_meshcat()
    return meshcat.Visualizer(window=OfflineWindow())
