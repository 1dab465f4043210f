// dimrig's replay player: draws one recorded run with meshcat's viewer (three.js), frame by
// frame. The page that dimrig.viz.scene.save_replay writes holds meshcat's bundle, this file
// and the run's data (the element #replay-data); nothing is fetched.
(function () {
  "use strict";
  const data = JSON.parse(document.getElementById("replay-data").textContent);
  const THREE = MeshCat.THREE;
  const viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
  viewer.set_property(["Axes"], "visible", true); // the legend names their colours

  function decode(text, Type) {
    const raw = atob(text);
    const bytes = new Uint8Array(raw.length);
    for (let i = 0; i < raw.length; i++) bytes[i] = raw.charCodeAt(i);
    return new Type(bytes.buffer);
  }

  const T = data.frames, P = data.n_points, G = data.n_grippers;
  const quantized = decode(data.points, Uint16Array); // (T, P, 3), over [low, low + span]
  const poses = decode(data.poses, Float32Array); // (T, G, 16), column-major 4 x 4
  const current = new Float32Array(3 * P);

  function pointsAt(t) {
    for (let i = 0; i < 3 * P; i++) {
      current[i] = data.low[i % 3] + (data.span[i % 3] * quantized[3 * P * t + i]) / 65535;
    }
    return current;
  }

  const green = new THREE.MeshLambertMaterial({ color: data.colors.object, side: THREE.DoubleSide });
  let object;
  if (data.faces) {
    // a cloth: one shaded surface whose vertices are the sensed points
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute("position", new THREE.BufferAttribute(new Float32Array(3 * P), 3));
    geometry.setIndex(data.faces);
    object = new THREE.Mesh(geometry, green);
  } else {
    // a rope: a tube through its points, rebuilt each frame
    object = new THREE.Mesh(new THREE.BufferGeometry(), green);
  }
  viewer.set_object(["replay", "object"], object);

  const grippers = [];
  for (let g = 0; g < G; g++) {
    const box = new THREE.Mesh(
      new THREE.BoxGeometry(data.gripper_size, data.gripper_size, data.gripper_size),
      new THREE.MeshLambertMaterial({ color: data.gripper_colors[g] })
    );
    box.matrixAutoUpdate = false;
    viewer.set_object(["replay", "grippers", String(g)], box);
    grippers.push(box);
  }

  const grey = new THREE.MeshLambertMaterial({
    color: data.colors.obstacle, transparent: true, opacity: 0.6,
  });
  data.cylinders.forEach(function (c, k) {
    const mesh = new THREE.Mesh(new THREE.CylinderGeometry(c[2], c[2], c[3], 48), grey);
    mesh.rotation.x = Math.PI / 2; // three.js cylinders stand along y
    mesh.position.set(c[0], c[1], c[3] / 2);
    viewer.set_object(["replay", "obstacles", "cylinder" + k], mesh);
  });
  data.boxes.forEach(function (b, k) {
    const mesh = new THREE.Mesh(
      new THREE.BoxGeometry(b[1][0], b[1][1], b[1][2]),
      new THREE.MeshLambertMaterial({ color: data.colors.table })
    );
    mesh.position.set(b[0][0], b[0][1], b[0][2]);
    viewer.set_object(["replay", "obstacles", "box" + k], mesh);
  });

  let targets = null;
  const M = data.targets ? data.targets.length / 3 : 0;
  if (M) {
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute("position", new THREE.BufferAttribute(new Float32Array(data.targets), 3));
    geometry.setAttribute("color", new THREE.BufferAttribute(new Float32Array(3 * M), 3));
    targets = new THREE.Points(
      geometry, new THREE.PointsMaterial({ size: data.target_size, vertexColors: true })
    );
    viewer.set_object(["replay", "targets"], targets);
  }

  function colourTargets(points) {
    // red for a target far from the object, fading to black at `covered` or closer
    const colours = targets.geometry.attributes.color.array;
    for (let m = 0; m < M; m++) {
      let best = Infinity;
      for (let i = 0; i < P; i++) {
        const dx = points[3 * i] - data.targets[3 * m];
        const dy = points[3 * i + 1] - data.targets[3 * m + 1];
        const dz = points[3 * i + 2] - data.targets[3 * m + 2];
        best = Math.min(best, dx * dx + dy * dy + dz * dz);
      }
      const far = Math.min(1, Math.max(0, (Math.sqrt(best) - data.covered) / data.far));
      colours[3 * m] = 0.1 + 0.9 * far;
      colours[3 * m + 1] = 0.1 * (1 - far);
      colours[3 * m + 2] = 0.1 * (1 - far);
    }
    targets.geometry.attributes.color.needsUpdate = true;
  }

  // the camera lives in meshcat's y-up frame: world (x, y, z) is (x, z, -y) there
  const eye = data.camera.position, at = data.camera.target;
  viewer.camera.fov = data.camera.fov;
  viewer.camera.position.set(eye[0], eye[2], -eye[1]);
  viewer.controls.target.set(at[0], at[2], -at[1]);
  viewer.camera.updateProjectionMatrix();
  viewer.controls.update();

  const slider = document.getElementById("replay-slider");
  const button = document.getElementById("replay-play");
  const label = document.getElementById("replay-label");
  slider.max = T - 1;

  function show(t) {
    const points = pointsAt(t);
    if (data.faces) {
      const position = object.geometry.attributes.position;
      position.array.set(points);
      position.needsUpdate = true;
      object.geometry.computeVertexNormals();
      object.geometry.computeBoundingSphere();
    } else {
      const curve = [];
      for (let i = 0; i < P; i++) {
        curve.push(new THREE.Vector3(points[3 * i], points[3 * i + 1], points[3 * i + 2]));
      }
      object.geometry.dispose();
      object.geometry = new THREE.TubeGeometry(
        new THREE.CatmullRomCurve3(curve), 4 * P, data.radius, 10, false
      );
    }
    for (let g = 0; g < G; g++) {
      grippers[g].matrix.fromArray(poses.subarray(16 * (G * t + g), 16 * (G * t + g + 1)));
      grippers[g].matrixWorldNeedsUpdate = true;
    }
    if (targets) colourTargets(points);
    slider.value = t;
    label.textContent =
      "iteration " + data.iterations[t] + " of " + data.last_iteration +
      ", rho = " + data.errors[t].toPrecision(3) + " m";
    viewer.set_dirty();
  }

  let frame = 0, timer = null;
  function pause() {
    if (timer !== null) clearInterval(timer);
    timer = null;
    button.textContent = "\u25B6 play";
  }
  function play() {
    if (frame >= T - 1) frame = 0;
    button.textContent = "\u23F8 pause";
    timer = setInterval(function () {
      if (frame >= T - 1) return pause();
      show(++frame);
    }, 1000 / data.fps);
  }
  button.addEventListener("click", function () { (timer === null ? play : pause)(); });
  slider.addEventListener("input", function () { pause(); frame = Number(slider.value); show(frame); });
  show(0);
  if (data.autoplay) play();
})();
