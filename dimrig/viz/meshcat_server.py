"""meshcat's server as dimrig runs it: on 127.0.0.1 only, with a viewer page that works
behind a proxy. `python -m dimrig.viz.meshcat_server` prints meshcat's own `zmq_url=` and
`web_url=` lines, and serves until it is killed or its parent ends (`lifetime`).

meshcat 0.3.2's web server listens on every address (anyone on the reader's network could
open the scene), and its page connects to the websocket at the root of its host, which fails
under a path such as jupyter-server-proxy's `/proxy/7000/`. Here the listening address is
loopback, and `/dimrig/` serves a page that finds the websocket beside itself.
"""

import os

import tornado.web
from meshcat.servers import zmqserver

from ..infra.lifetime import PARENT, die_with_parent

PAGE = """<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>dimrig: live view</title>
<style>body { margin: 0; } #meshcat-pane { width: 100vw; height: 100vh; overflow: hidden; }</style>
</head><body><div id="meshcat-pane"></div>
<script src="../static/main.min.js"></script>
<script>
  var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
  // the websocket is the server's root: one level up from this page, wherever it is served
  var base = location.pathname.replace(/dimrig\\/?$/, "");
  var scheme = location.protocol === "https:" ? "wss://" : "ws://";
  viewer.connect(scheme + location.host + base + location.search);
  // the camera framed by MeshcatView, as #camera=eye x,y,z,target x,y,z,fov in the world frame;
  // meshcat's camera lives in a y-up frame, where world (x, y, z) is (x, z, -y)
  function look(eye, at) {
    viewer.camera.position.set(eye[0], eye[2], -eye[1]);
    viewer.controls.target.set(at[0], at[2], -at[1]);
    viewer.camera.updateProjectionMatrix();
    viewer.controls.update();
    viewer.set_dirty();
  }
  var framed = /camera=([^&]*)/.exec(location.hash);
  if (framed) {
    var v = framed[1].split(",").map(Number);
    viewer.camera.fov = v[6];
    look(v.slice(0, 3), v.slice(3, 6));
  }
  // MeshcatView.refit moves two empty nodes, /meshcat/dimrig_camera/eye and /target, to where the
  // camera should be: follow them when they move (the reader's own turning stays till then)
  var last = "";
  setInterval(function () {
    var eye = viewer.scene_tree.find(["meshcat", "dimrig_camera", "eye"]).object.matrix.elements;
    var at = viewer.scene_tree.find(["meshcat", "dimrig_camera", "target"]).object.matrix.elements;
    var now = [eye[12], eye[13], eye[14], at[12], at[13], at[14]];
    if (now.join() !== last && now.some(function (x) { return x !== 0; })) {
      last = now.join();
      look(now.slice(0, 3), now.slice(3, 6));
    }
  }, 300);
</script></body></html>
"""


class ViewerPage(tornado.web.RequestHandler):
    def get(self):
        self.set_header("Content-Type", "text/html; charset=utf-8")
        self.write(PAGE)


def main():
    # started in a session of its own: it would outlive its kernel
    die_with_parent(os.environ.get(PARENT))
    listen = tornado.web.Application.listen

    def listen_on_loopback(self, port, address="", **kwargs):
        return listen(self, port, address="127.0.0.1", **kwargs)

    make_app = zmqserver.ZMQWebSocketBridge.make_app

    def make_app_with_page(self):
        app = make_app(self)
        app.add_handlers(r".*", [(r"/dimrig/?", ViewerPage)])
        return app

    tornado.web.Application.listen = listen_on_loopback
    zmqserver.ZMQWebSocketBridge.make_app = make_app_with_page
    zmqserver.main()


if __name__ == "__main__":
    main()
