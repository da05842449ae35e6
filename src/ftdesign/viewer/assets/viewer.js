// ftdesign 3-D page: a serial chain drawn with three.js from its screws (product of
// exponentials, see ftdesign/viewer/scene.py). Written for ftdesign; BSD-3-Clause.
// The page embeds three.js (gzip + base64) and this script; it needs no network.

const JOINT_COLORS = [0x1f77b4, 0xff7f0e, 0x2ca02c, 0x9467bd, 0x8c564b, 0xe377c2, 0x17becf,
                      0xbcbd22, 0x7f7f7f, 0xd62728];

function viridis(t) {  // a few stops of matplotlib's viridis, linearly interpolated
  const stops = [[0.267, 0.005, 0.329], [0.231, 0.322, 0.545], [0.128, 0.567, 0.551],
                 [0.369, 0.789, 0.383], [0.993, 0.906, 0.144]];
  const x = Math.min(Math.max(t, 0), 1) * (stops.length - 1);
  const i = Math.min(Math.floor(x), stops.length - 2), f = x - i;
  return stops[i].map((c, k) => c + f * (stops[i + 1][k] - c));
}

function fmt(x, digits = 4) { return (Math.abs(x) < 5e-13 ? 0 : x).toFixed(digits); }

// One robot of the page, built into `root` (a group of the three.js scene) with its
// sliders in the panel; `render` redraws. Returns what the page needs to switch robots.
function buildRobot(THREE, root, S, render) {
  const n = S.joints.length, size = S.size;
  const V = (a) => new THREE.Vector3(a[0], a[1], a[2]);
  const base = V(S.base);
  const centre = V(S.points[0]).add(V(S.home.map((r) => r[3]))).multiplyScalar(0.5);

  // ground grid in the base's xy plane (robotics: z up)
  const grid = new THREE.GridHelper(size * 3, 12, 0x9aa4b0, 0xd0d5dc);
  grid.rotation.x = Math.PI / 2;
  grid.position.set(base.x, base.y, base.z);
  root.add(grid);
  const worldAxes = new THREE.AxesHelper(size * 0.25);
  worldAxes.position.copy(base);
  root.add(worldAxes);

  const r = size * 0.018;
  const linkMat = new THREE.MeshStandardMaterial({ color: 0x4a5568, roughness: 0.5 });
  const ghostMat = new THREE.MeshStandardMaterial({ color: 0x4a5568, transparent: true,
                                                    opacity: 0.18, depthWrite: false });
  const unitCyl = new THREE.CylinderGeometry(1, 1, 1, 20);
  const unitSph = new THREE.SphereGeometry(1, 20, 14);

  const ghost = new THREE.Group();  // the design configuration, faint, stays put
  root.add(ghost);
  function segment(mat, parent) {
    const m = new THREE.Mesh(unitCyl, mat);
    parent.add(m);
    return m;
  }
  function place(mesh, a, b, radius) {  // a cylinder from a to b
    const d = new THREE.Vector3().subVectors(b, a), len = d.length();
    mesh.visible = len > 1e-9;
    if (!mesh.visible) return;
    mesh.position.copy(a).addScaledVector(d, 0.5);
    mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), d.normalize());
    mesh.scale.set(radius, len, radius);
  }

  const K = S.points.length;
  const links = [], ghosts = [];
  for (let k = 0; k + 1 < K; k++) {
    links.push(segment(linkMat, root));
    ghosts.push(segment(ghostMat, ghost));
  }
  const ee = new THREE.Mesh(unitSph, new THREE.MeshStandardMaterial({ color: 0xd62728 }));
  ee.scale.setScalar(r * 2.2);
  root.add(ee);
  const eeGhost = new THREE.Mesh(unitSph, new THREE.MeshStandardMaterial({
    color: 0xd62728, transparent: true, opacity: 0.3, depthWrite: false }));
  eeGhost.scale.setScalar(r * 2.2);
  ghost.add(eeGhost);
  const baseBox = new THREE.Mesh(new THREE.BoxGeometry(r * 8, r * 8, r * 2), linkMat);
  baseBox.position.copy(base);
  root.add(baseBox);

  // joint axes: a housing cylinder and an arrow along the axis, one colour per joint
  const axes = new THREE.Group();
  root.add(axes);
  const housings = [], arrows = [];
  for (let i = 0; i < n; i++) {
    const color = JOINT_COLORS[i % JOINT_COLORS.length];
    const h = new THREE.Mesh(unitCyl, new THREE.MeshStandardMaterial({ color }));
    const a = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(),
                                    size * 0.22, color, size * 0.05, size * 0.025);
    axes.add(h);
    axes.add(a);
    housings.push(h);
    arrows.push(a);
  }

  // optional point cloud (for example the failure-tolerant workspace)
  let cloud = null;
  const range = document.getElementById("cloud-range");
  range.textContent = "";
  document.getElementById("cloud-name").textContent = S.cloud.length
    ? `${S.cloud_label || "point cloud"} (${S.cloud.length} points)` : "point cloud";
  if (S.cloud.length) {
    const pos = new Float32Array(S.cloud.flat());
    const geo = new THREE.BufferGeometry();
    geo.setAttribute("position", new THREE.BufferAttribute(pos, 3));
    const vals = S.cloud_values;
    let material;
    if (vals) {
      const finite = vals.filter((x) => x !== null);
      // a fixed scale when the scene gives one (a reliability lives on [0, 1])
      const [lo, hi] = S.cloud_range || [finite.reduce((a, b) => Math.min(a, b), Infinity),
                                         finite.reduce((a, b) => Math.max(a, b), -Infinity)];
      const span = hi > lo ? hi - lo : 1;
      const col = new Float32Array(vals.length * 3);
      vals.forEach((x, k) => {
        const c = x === null ? [0.6, 0.6, 0.6] : viridis((x - lo) / span);
        col.set(c, 3 * k);
      });
      geo.setAttribute("color", new THREE.BufferAttribute(col, 3));
      material = new THREE.PointsMaterial({ size: size * 0.02, vertexColors: true });
      range.textContent =
        `${S.cloud_label || "value"}: ${fmt(lo, 3)} (dark) to ${fmt(hi, 3)} (yellow)`;
    } else {
      material = new THREE.PointsMaterial({ size: size * 0.02, color: 0x2ca02c });
    }
    cloud = new THREE.Points(geo, material);
    root.add(cloud);
  }

  const transforms = screwTransforms(THREE, S);  // common.js
  function skeleton(q) {
    const G = transforms(q);
    const pts = S.points.map((p, k) => V(p).applyMatrix4(G[S.point_bodies[k]]));
    const home = new THREE.Matrix4();
    home.set(...S.home.flat());
    const tool = G[n].clone().multiply(home);
    return { G, pts, tip: new THREE.Vector3().setFromMatrixPosition(tool) };
  }
  function drawSegments(meshes, pts, radius) {
    for (let k = 0; k + 1 < pts.length; k++) place(meshes[k], pts[k], pts[k + 1], radius);
  }

  const design = skeleton(S.joints.map((j) => j.q0));
  drawSegments(ghosts, design.pts, r);
  eeGhost.position.copy(design.tip);

  const readout = document.getElementById("ee-readout");
  function update(q) {
    const { G, pts, tip } = skeleton(q);
    drawSegments(links, pts, r);
    ee.position.copy(tip);
    for (let i = 0; i < n; i++) {
      const at = V(S.anchors[i]).applyMatrix4(G[i + 1]);
      let dir;
      if (S.joints[i].type === "revolute") {
        dir = V(S.omega[i]).transformDirection(G[i + 1]);
      } else {
        dir = V(S.v[i]).transformDirection(G[i]);
      }
      arrows[i].position.copy(at);
      arrows[i].setDirection(dir);
      place(housings[i], at.clone().addScaledVector(dir, -r * 2.5),
            at.clone().addScaledVector(dir, r * 2.5), r * 1.9);
    }
    readout.textContent = `end effector: ${fmt(tip.x)}, ${fmt(tip.y)}, ${fmt(tip.z)} m`;
    readout.dataset.xyz = [tip.x, tip.y, tip.z].join(",");
    readout.dataset.q = q.join(",");
    render();
  }

  // sliders, one per joint (the panel holds those of the robot shown)
  const panel = document.getElementById("joints");
  panel.replaceChildren();
  const sliders = [];
  S.joints.forEach((j, i) => {
    const row = document.createElement("div");
    row.className = "joint";
    const label = document.createElement("label");
    const swatch = `#${JOINT_COLORS[i % JOINT_COLORS.length].toString(16).padStart(6, "0")}`;
    label.innerHTML = `<span class="swatch" style="background:${swatch}"></span>`;
    label.appendChild(document.createTextNode(`${i + 1}. ${j.name}`));
    const value = document.createElement("span");
    value.className = "value";
    const input = document.createElement("input");
    input.type = "range";
    input.id = `joint-${i + 1}`;
    const lo = j.lower ?? j.q0 - Math.PI, hi = j.upper ?? j.q0 + Math.PI;
    input.min = lo;
    input.max = hi;
    input.step = (hi - lo) / 2000;
    input.value = j.q0;
    const show = () => {
      const x = Number(input.value);
      value.textContent = j.type === "revolute" ? `${(x * 180 / Math.PI).toFixed(1)}°`
                                                : `${x.toFixed(4)} m`;
    };
    input.addEventListener("input", () => { show(); update(sliders.map((s) => Number(s.value))); });
    label.appendChild(value);
    row.appendChild(label);
    row.appendChild(input);
    panel.appendChild(row);
    sliders.push(input);
    show();
  });
  document.getElementById("reset").onclick = () => {
    sliders.forEach((s, i) => { s.value = S.joints[i].q0; s.dispatchEvent(new Event("input")); });
  };
  const toggle = (id, object) => {  // the boxes stay as the user set them across robots
    const box = document.getElementById(id);
    box.parentElement.style.display = object ? "" : "none";
    box.onchange = object ? () => { object.visible = box.checked; render(); } : null;
    if (object) object.visible = box.checked;
  };
  toggle("show-axes", axes);
  toggle("show-design", ghost);
  toggle("show-cloud", cloud);

  function dispose() {  // free the GPU buffers of everything built here
    root.traverse((o) => {
      if (o.geometry) o.geometry.dispose();
      const m = o.material;
      if (m) (Array.isArray(m) ? m : [m]).forEach((x) => x.dispose());
    });
    root.clear();
  }
  return { centre, size, update: () => update(S.joints.map((j) => j.q0)), dispose };
}

async function main() {
  const THREE = await loadThree();
  const first = JSON.parse(document.getElementById("ftdesign-scene").textContent);
  const listing = document.getElementById("ftdesign-members");
  const members = listing ? JSON.parse(listing.textContent) : null;
  const canvas = document.getElementById("view");
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true,
                                             preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf4f5f7);
  const camera = new THREE.PerspectiveCamera(40, 1, 1e-3, 1e3);
  camera.up.set(0, 0, 1);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x8090a0, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(1, -2, 3);
  scene.add(sun);
  const root = new THREE.Group();  // the robot shown
  scene.add(root);

  // camera: drag to orbit, wheel to zoom, shift-drag to pan (common.js)
  const view = { azimuth: -0.9, elevation: 0.45, distance: 1, target: new THREE.Vector3() };
  function render() { renderer.render(scene, camera); }
  const placeCamera = orbitCamera(THREE, canvas, camera, view, render);
  const resize = fitToCanvas(renderer, canvas, camera, render);

  let robot = null;
  function show(S, index) {  // build the robot of scene S (member `index`) and frame it
    if (robot) robot.dispose();
    robot = buildRobot(THREE, root, S, render);
    document.getElementById("title").textContent = S.title;
    camera.near = robot.size * 1e-3;
    camera.far = robot.size * 200;
    camera.updateProjectionMatrix();
    view.target.copy(robot.centre);
    view.distance = robot.size * 2.6;
    placeCamera();
    robot.update();
    if (index !== null) document.body.dataset.member = String(index);
  }
  resize();
  show(first, members ? members.initial : null);
  if (members) {
    const scenes = members.members.map((m, k) => (k === members.initial ? first : m.scene));
    const select = document.getElementById("member");
    select.addEventListener("change", () => {
      const k = Number(select.value);
      show(scenes[k], k);
    });
  }
  document.body.dataset.ready = "1";
}

startPage(main);  // common.js
