"""The live view: its server listens on loopback only, and a Jupyter server with
jupyter-server-proxy serves the viewer (page, bundle and websocket) under its own URL."""

import asyncio
import os
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import numpy as np
import pytest

from dimrig.scenes import CYLINDER, cylinder_targets
from dimrig.viz.scene import MeshcatView


def listening(pid):
    """The (address, port) pairs that process `pid` listens on, read from /proc."""
    inodes = set()
    for fd in Path(f"/proc/{pid}/fd").iterdir():
        try:
            target = os.readlink(fd)
        except OSError:
            continue
        if target.startswith("socket:["):
            inodes.add(target[8:-1])
    found = set()
    for table in ("tcp", "tcp6"):
        for line in Path(f"/proc/{pid}/net/{table}").read_text().splitlines()[1:]:
            fields = line.split()
            if fields[3] == "0A" and fields[9] in inodes:  # 0A: LISTEN
                address, port = fields[1].split(":")
                found.add((table, address, int(port, 16)))
    return found


@pytest.fixture
def view():
    rope = np.c_[np.linspace(-0.6, 0.6, 5), np.zeros(5), np.zeros(5)]
    with MeshcatView(5, 1, cylinders=[CYLINDER], targets=cylinder_targets(), points=rope) as view:
        view.update(rope, np.eye(4)[None])
        yield view


def test_the_viewer_listens_on_loopback_only(view):
    sockets = listening(view.process.pid)
    assert len(sockets) == 2  # the web server and meshcat's ZMQ socket
    assert {(table, address) for table, address, _ in sockets} == {("tcp", "0100007F")}
    assert view.url().startswith("http://127.0.0.1:") and "#camera=" in view.url()
    page = urllib.request.urlopen(view.url().split("#")[0], timeout=10).read().decode()
    assert "MeshCat.Viewer" in page and "../static/main.min.js" in page


def test_show_picks_a_route_the_reader_can_reach(view):
    assert view.show(via="proxy").src.startswith("/proxy/")
    assert view.show(via="direct").src.startswith("http://127.0.0.1:")
    picture = view.show(via="picture")
    view.update(np.zeros((5, 3)), np.eye(4)[None])
    assert bytes(picture.value).startswith(b"\x89PNG")  # update() redrew it
    with pytest.raises(ValueError, match="via must be"):
        view.show(via="ngrok")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def jupyter(tmp_path):
    pytest.importorskip("jupyter_server_proxy")
    port, token = free_port(), "dimrig-test-token"
    server = subprocess.Popen(
        [
            str(Path(sys.executable).parent / "jupyter-server"),
            "--no-browser",
            f"--port={port}",
            "--ip=127.0.0.1",
            f"--IdentityProvider.token={token}",
            f"--ServerApp.root_dir={tmp_path}",
            "--allow-root",
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env={**os.environ, "HOME": str(tmp_path), "JUPYTER_RUNTIME_DIR": str(tmp_path / "rt")},
    )
    base = f"http://127.0.0.1:{port}"
    try:
        for _ in range(150):
            try:
                urllib.request.urlopen(f"{base}/api/status?token={token}", timeout=2)
                break
            except OSError:
                time.sleep(0.2)
        else:
            raise RuntimeError("the Jupyter server did not start")
        yield base, token
    finally:
        server.terminate()
        server.wait(timeout=30)


def test_the_viewer_is_reachable_through_the_jupyter_server(view, jupyter):
    base, token = jupyter
    route = view.show(via="proxy").src.split("#")[0]  # /proxy/PORT/dimrig/
    page = urllib.request.urlopen(f"{base}{route}?token={token}", timeout=10).read().decode()
    assert "MeshCat.Viewer" in page
    script = route.replace("dimrig/", "static/main.min.js")  # what the page's ../static/ is
    bundle = urllib.request.urlopen(f"{base}{script}?token={token}", timeout=10)
    assert len(bundle.read()) > 100_000

    async def scene_over_the_websocket():
        from tornado.websocket import websocket_connect

        socket_url = f"{base.replace('http', 'ws')}{route.removesuffix('dimrig/')}?token={token}"
        connection = await websocket_connect(socket_url)
        message = await asyncio.wait_for(connection.read_message(), timeout=10)
        connection.close()
        return message

    assert isinstance(asyncio.run(scene_over_the_websocket()), bytes)  # the scene's commands


def test_the_view_follows_the_object_and_tells_the_grippers_apart():
    from dimrig.viz.replay import in_view

    cloth = np.c_[np.random.default_rng(0).uniform(-0.25, 0.25, (30, 2)), np.full(30, 0.8)]
    colors = ["0.5", "0.5", "tab:blue", "tab:blue"]
    legend = "grey: your grippers 0 and 1; blue: the robot's 2 and 3"
    with MeshcatView(30, 4, points=cloth, gripper_colors=colors, legend=legend) as view:
        first = dict(view.camera)
        assert in_view(cloth, view.camera, margin=0.1)
        view.update(cloth, np.tile(np.eye(4), (4, 1, 1)))
        assert view.camera == first  # still in the middle of the view: no refit
        fallen = cloth - [0.0, 0.0, 0.7]  # the cloth drops 70 cm
        assert not in_view(fallen, view.camera)
        view.update(fallen, np.tile(np.eye(4), (4, 1, 1)))
        assert view.camera != first and in_view(fallen, view.camera, margin=0.1)
        shown = view.show(via="direct")
        key = shown.children[0].value
        assert "grey: your grippers" in key and "x red" in key
    with pytest.raises(ValueError, match="gripper_colors"):
        MeshcatView(30, 4, points=cloth, gripper_colors=colors[:3])
