// ftdesign task page: an arm following its trajectory along a path, and, when a joint is
// locked, the recovery motion that finishes the path or the waypoint where it is lost.
// Written for ftdesign; BSD-3-Clause. The data come from ftdesign/viewer/task.py (the
// JSON block "ftdesign-task"); three.js is embedded (gzip + base64); no network is used.

const JOINT_COLOURS = [0x1f77b4, 0xff7f0e, 0x2ca02c, 0x9467bd, 0x8c564b, 0xe377c2, 0x17becf];
// strip chart, by outcome of a lock: recovered, then the reasons a task is lost
const OUTCOME_COLOURS = { "completed": "#2ca02c", "out of reach": "#d62728",
                          "joint limit": "#9467bd", "step too large": "#ff7f0e",
                          "not found": "#7f7f7f" };

function redYellowGreen(t) {  // five stops of a red-yellow-green diverging scale
  const stops = [[0.647, 0.0, 0.149], [0.957, 0.427, 0.263], [0.996, 0.878, 0.545],
                 [0.651, 0.851, 0.416], [0.102, 0.596, 0.314]];
  const x = Math.min(Math.max(t, 0), 1) * (stops.length - 1);
  const i = Math.min(Math.floor(x), stops.length - 2), f = x - i;
  return stops[i].map((c, k) => c + f * (stops[i + 1][k] - c));
}

// forward kinematics of the scene's screws (ftdesign/viewer/scene.py), with three.js
function chainOf(THREE, S) {
  const n = S.joints.length;
  const V = (a) => new THREE.Vector3(a[0], a[1], a[2]);
  const home = new THREE.Matrix4();
  home.set(...S.home.flat());
  const transforms = screwTransforms(THREE, S);  // common.js
  return function pose(q) {
    const G = transforms(q);
    const pts = S.points.map((p, k) => V(p).applyMatrix4(G[S.point_bodies[k]]));
    const tip = new THREE.Vector3().setFromMatrixPosition(G[n].clone().multiply(home));
    return { G, pts, tip };
  };
}

function setup(THREE, D) {
  const S = D.scene, n = S.joints.length, K = D.waypoints.length;
  const V = (a) => new THREE.Vector3(a[0], a[1], a[2]);
  const canvas = document.getElementById("view");
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true,
                                             preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  const world = new THREE.Scene();
  world.background = new THREE.Color(0xf4f5f7);
  world.add(new THREE.HemisphereLight(0xffffff, 0x8090a0, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(1, -2, 3);
  world.add(sun);

  // the extent of the arm and the path frames the camera
  const box = new THREE.Box3();
  S.points.forEach((p) => box.expandByPoint(V(p)));
  D.waypoints.forEach((p) => box.expandByPoint(V(p)));
  const size = Math.max(S.size, box.getSize(new THREE.Vector3()).length(), 1e-3);
  const centre = box.getCenter(new THREE.Vector3());
  const base = V(S.base);
  const grid = new THREE.GridHelper(size * 2.5, 10, 0x9aa4b0, 0xd0d5dc);
  grid.rotation.x = Math.PI / 2;
  grid.position.set(base.x, base.y, base.z - 1e-3 * size);
  world.add(grid);

  // the path: a polyline, and one sphere per waypoint coloured by sum_i w_i S_i(k)
  const r = size * 0.012;
  const line = new THREE.Line(new THREE.BufferGeometry().setFromPoints(D.waypoints.map(V)),
                              new THREE.LineBasicMaterial({ color: 0x1a202c }));
  world.add(line);
  const sphere = new THREE.SphereGeometry(1, 16, 12);
  const dots = new THREE.InstancedMesh(sphere, new THREE.MeshStandardMaterial(), K);
  const m = new THREE.Matrix4();
  D.waypoints.forEach((p, k) => {
    m.makeScale(r, r, r).setPosition(p[0], p[1], p[2]);
    dots.setMatrixAt(k, m);
    dots.setColorAt(k, new THREE.Color(...redYellowGreen(D.per_waypoint[k])));
  });
  world.add(dots);
  const lockMark = new THREE.Mesh(new THREE.TorusGeometry(r * 2.6, r * 0.5, 10, 32),
                                  new THREE.MeshStandardMaterial({ color: 0x1a202c }));
  const lostMark = new THREE.Mesh(new THREE.TorusGeometry(r * 3.4, r * 0.8, 10, 32),
                                  new THREE.MeshStandardMaterial({ color: 0xc53030 }));
  lockMark.visible = lostMark.visible = false;
  world.add(lockMark, lostMark);

  // the arm: links, a housing per joint, the end effector
  const pose = chainOf(THREE, S);
  const cyl = new THREE.CylinderGeometry(1, 1, 1, 20);
  const linkMat = new THREE.MeshStandardMaterial({ color: 0x4a5568, roughness: 0.5 });
  const links = S.points.slice(1).map(() => {
    const mesh = new THREE.Mesh(cyl, linkMat);
    world.add(mesh);
    return mesh;
  });
  const housingMats = S.joints.map((_, i) => new THREE.MeshStandardMaterial({
    color: JOINT_COLOURS[i % JOINT_COLOURS.length] }));
  const housings = housingMats.map((mat) => {
    const mesh = new THREE.Mesh(cyl, mat);
    world.add(mesh);
    return mesh;
  });
  const tipMesh = new THREE.Mesh(sphere, new THREE.MeshStandardMaterial({ color: 0xd62728 }));
  tipMesh.scale.setScalar(r * 1.6);
  world.add(tipMesh);
  const baseBox = new THREE.Mesh(new THREE.BoxGeometry(r * 6, r * 6, r * 1.5), linkMat);
  baseBox.position.copy(base);
  world.add(baseBox);
  const up = new THREE.Vector3(0, 1, 0);
  function place(mesh, a, b, radius) {
    const d = new THREE.Vector3().subVectors(b, a), len = d.length();
    mesh.visible = len > 1e-9;
    if (!mesh.visible) return;
    mesh.position.copy(a).addScaledVector(d, 0.5);
    mesh.quaternion.setFromUnitVectors(up, d.normalize());
    mesh.scale.set(radius, len, radius);
  }
  function drawArm(q, locked) {
    const { G, pts, tip } = pose(q);
    for (let k = 0; k + 1 < pts.length; k++) place(links[k], pts[k], pts[k + 1], r * 0.9);
    for (let i = 0; i < n; i++) {
      const at = V(S.anchors[i]).applyMatrix4(G[i + 1]);
      const dir = (S.joints[i].type === "revolute" ? V(S.omega[i]).transformDirection(G[i + 1])
                                                    : V(S.v[i]).transformDirection(G[i]));
      const big = i === locked ? 1.6 : 1.0;
      place(housings[i], at.clone().addScaledVector(dir, -r * 2.2 * big),
            at.clone().addScaledVector(dir, r * 2.2 * big), r * 1.8 * big);
      housingMats[i].color.setHex(i === locked ? 0x111111
                                               : JOINT_COLOURS[i % JOINT_COLOURS.length]);
    }
    tipMesh.position.copy(tip);
    return tip;
  }

  // camera: drag to orbit, wheel to zoom, shift-drag to pan; planar arms seen from above
  const camera = new THREE.PerspectiveCamera(40, 1, size * 1e-3, size * 200);
  camera.up.set(0, 0, 1);
  const view = { azimuth: D.planar ? -Math.PI / 2 : -0.9, elevation: D.planar ? 1.15 : 0.45,
                 distance: size * (D.planar ? 1.9 : 2.2), target: centre.clone() };
  const render = () => renderer.render(world, camera);
  const placeCamera = orbitCamera(THREE, canvas, camera, view, render);  // common.js
  const resize = fitToCanvas(renderer, canvas, camera, render);
  placeCamera();
  resize();
  return { drawArm, render, lockMark, lostMark, V };
}

// the strip chart of S_i(k) in the panel, with the current waypoint as a cursor
function stripChart(D, onPick) {
  const n = D.weights.length, K = D.waypoints.length;
  const canvas = document.getElementById("strip");
  canvas.width = 600;
  canvas.height = 14 * n;
  canvas.style.height = `${14 * n}px`;
  const ctx = canvas.getContext("2d");
  const w = canvas.width / K, h = canvas.height / n;
  function draw(cursor, mark) {
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    for (let k = 0; k < K; k++) {
      for (let i = 0; i < n; i++) {
        ctx.fillStyle = D.recoverable[k][i] ? OUTCOME_COLOURS["completed"]
                                            : OUTCOME_COLOURS[D.reasons[k][i]] || "#000";
        ctx.fillRect(k * w, i * h, w + 0.5, h - 1);
      }
    }
    ctx.fillStyle = "rgba(26, 32, 44, 0.85)";
    ctx.fillRect(Math.min(cursor, K - 1) * w, 0, Math.max(w, 2), canvas.height);
    if (mark) {
      ctx.strokeStyle = "#ffffff";
      ctx.lineWidth = 2;
      ctx.strokeRect(mark.k * w, mark.i * h, Math.max(w, 3), h - 1);
    }
  }
  canvas.addEventListener("click", (e) => {
    const rect = canvas.getBoundingClientRect();
    const k = Math.floor((e.clientX - rect.left) / rect.width * K);
    const i = Math.floor((e.clientY - rect.top) / rect.height * n);
    onPick(Math.min(Math.max(i, 0), n - 1), Math.min(Math.max(k, 0), K - 1));
  });
  return draw;
}

async function main() {
  const THREE = await loadThree();
  const D = JSON.parse(document.getElementById("ftdesign-task").textContent);
  const n = D.weights.length, K = D.waypoints.length;
  const view = setup(THREE, D);
  const recoveries = new Map(D.recoveries.map((r) => [`${r.joint},${r.waypoint}`, r.rows]));

  // what is shown: the trajectory, a recovery (rows from waypoint `start`), or a lost lock
  let motion = { mode: "trajectory", rows: D.trajectory, start: 0 };
  let time = 0, playing = K > 1, lastTip = null;
  const els = (id) => document.getElementById(id);
  const slider = els("time"), label = els("time-label"), status = els("status");
  const playButton = els("play"), jointSelect = els("joint");
  const drawStrip = stripChart(D, (i, k) => { jointSelect.value = String(i); freeze(i, k); });

  function configuration(t) {  // the motion's joint values at waypoint time t
    const rows = motion.rows;
    const x = Math.min(Math.max(t - motion.start, 0), rows.length - 1);
    const j = Math.min(Math.floor(x), rows.length - 1), f = x - j;
    if (f === 0 || j + 1 >= rows.length) return rows[j].slice();
    return rows[j].map((v, c) => v + f * (rows[j + 1][c] - v));
  }
  function describe() {
    const k = motion.waypoint;
    if (motion.mode === "trajectory") {
      return `The ${D.mode}ned trajectory, waypoint ${Math.floor(time) + 1} of ${K}. ` +
        "Choose a joint and lock it at the current waypoint.";
    }
    const head = `Joint ${motion.joint + 1} locked at waypoint ${k + 1}`;
    if (motion.mode === "recovery") {
      return `${head}: recovered. The other joints finish the path (waypoints ${k + 2} to ` +
        `${K}) with joint ${motion.joint + 1} frozen.`;
    }
    if (motion.mode === "failed" && motion.reason === "not found") {  // spatial lower bound
      const proven = D.recoverable_upper && !D.recoverable_upper[k][motion.joint];
      return `${head}: no recovery was found; the search stopped at waypoint ` +
        `${motion.first_failed + 1}. The lower bound counts the task lost; the upper bound ` +
        (proven ? "proves it lost." : "cannot prove it lost.");
    }
    if (motion.mode === "failed") {
      return `${head}: the task is lost. Waypoint ${motion.first_failed + 1} cannot be ` +
        `reached (${motion.reason}).`;
    }
    return `${head}: no segment is left (the last waypoint).`;
  }
  function redraw() {
    const q = configuration(time);
    lastTip = view.drawArm(q, motion.mode === "trajectory" ? -1 : motion.joint);
    slider.value = String(time);
    label.textContent = `${(time + 1).toFixed(1)} / ${K}`;
    status.dataset.mode = motion.mode;
    status.textContent = describe();
    drawStrip(time, motion.mode === "trajectory" ? null : { i: motion.joint, k: motion.waypoint });
    view.render();
    return q;
  }
  function state() {
    const q = configuration(time);
    return { mode: motion.mode, joint: motion.joint ?? null, waypoint: motion.waypoint ?? null,
             first_failed: motion.first_failed ?? null, reason: motion.reason ?? null,
             start: motion.start, frames: motion.rows.length, time, playing, q,
             tip: lastTip ? [lastTip.x, lastTip.y, lastTip.z] : null, stride: D.stride,
             status: status.textContent };
  }
  function seek(t) {
    time = Math.min(Math.max(Number(t), motion.start), K - 1);
    redraw();
    return state();
  }
  function freeze(i, k) {  // lock joint i (0-based) at waypoint k (default: the current one)
    if (!(i >= 0 && i < n)) throw new Error(`joint must be 0 to ${n - 1}, got ${i}`);
    let at = Math.floor(k === undefined ? time : k);
    at = Math.min(Math.max(at, 0), K - 1);
    if (at < K - 1) at -= at % D.stride;  // only these locks' recoveries are embedded
    const q = D.trajectory[at];
    view.lockMark.visible = true;
    view.lockMark.position.copy(view.V(D.waypoints[at]));
    view.lostMark.visible = false;
    if (at >= K - 1) {
      motion = { mode: "finished", rows: [q], start: at, joint: i, waypoint: at };
    } else if (D.recoverable[at][i]) {
      const rows = recoveries.get(`${i},${at}`);
      if (!rows) throw new Error(`no recovery embedded for joint ${i} at waypoint ${at}`);
      motion = { mode: "recovery", rows, start: at, joint: i, waypoint: at };
    } else {
      const lost = D.first_failed[at][i];
      motion = { mode: "failed", rows: [q], start: at, joint: i, waypoint: at,
                 first_failed: lost, reason: D.reasons[at][i] };
      view.lostMark.visible = true;
      view.lostMark.position.copy(view.V(D.waypoints[lost]));
    }
    time = at;
    redraw();
    return state();
  }
  function resume() {
    const at = time;
    motion = { mode: "trajectory", rows: D.trajectory, start: 0 };
    view.lockMark.visible = view.lostMark.visible = false;
    return seek(at);
  }
  function setPlaying(on) {
    playing = Boolean(on) && K > 1;
    playButton.textContent = playing ? "pause" : "play";
    return state();
  }

  playButton.addEventListener("click", () => setPlaying(!playing));
  slider.addEventListener("input", () => { setPlaying(false); seek(slider.value); });
  els("freeze").addEventListener("click", () => freeze(Number(jointSelect.value)));
  els("resume").addEventListener("click", () => resume());

  // play: waypoints per second; a recovery replays from its lock, the trajectory loops
  let before = null, hold = 0;
  function tick(now) {
    if (before !== null && playing) {
      const dt = Math.min((now - before) / 1000, 0.1);
      if (time >= K - 1) {
        hold += dt;
        if (hold > 1.0) { hold = 0; time = motion.start; redraw(); }
      } else {
        time = Math.min(time + dt * Number(els("speed").value), K - 1);
        redraw();
      }
    }
    before = now;
    requestAnimationFrame(tick);
  }
  redraw();
  setPlaying(playing);
  requestAnimationFrame(tick);
  window.ftdesignTask = { freeze, resume, seek, state, play: () => setPlaying(true),
                          pause: () => setPlaying(false) };
  document.body.dataset.ready = "1";
}

startPage(main);  // common.js
