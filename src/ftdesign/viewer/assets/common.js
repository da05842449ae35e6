// ftdesign page helpers shared by viewer.js and task.js (each page embeds this file before
// its own script). Written for ftdesign; BSD-3-Clause. No network is used.

async function gunzipText(id) {  // a gzip + base64 <script> block of the page, as text
  const b64 = document.getElementById(id).textContent.trim();
  const bytes = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
  const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("gzip"));
  return await new Response(stream).text();
}

async function loadThree() {  // the embedded three.js module (its core linked by a blob URL)
  const core = await gunzipText("three-core");
  const coreUrl = URL.createObjectURL(new Blob([core], { type: "text/javascript" }));
  const main = (await gunzipText("three-module")).split("'./three.core.js'").join(`'${coreUrl}'`);
  const mainUrl = URL.createObjectURL(new Blob([main], { type: "text/javascript" }));
  return await import(mainUrl);
}

// kinematics of a scene's screws (ftdesign/viewer/scene.py): q -> the transforms
// G_i = exp([S_1] dq_1) ... exp([S_i] dq_i), i = 0 ... n
function screwTransforms(THREE, S) {
  const n = S.joints.length;
  const V = (a) => new THREE.Vector3(a[0], a[1], a[2]);
  return function transforms(q) {
    const G = [new THREE.Matrix4()];
    for (let i = 0; i < n; i++) {
      const dq = q[i] - S.joints[i].q0, E = new THREE.Matrix4();
      if (S.joints[i].type === "revolute") {
        const u = V(S.omega[i]), p = new THREE.Vector3().crossVectors(u, V(S.v[i]));
        E.makeTranslation(p.x, p.y, p.z)
          .multiply(new THREE.Matrix4().makeRotationAxis(u, dq))
          .multiply(new THREE.Matrix4().makeTranslation(-p.x, -p.y, -p.z));
      } else {
        const t = V(S.v[i]).multiplyScalar(dq);
        E.makeTranslation(t.x, t.y, t.z);
      }
      G.push(G[i].clone().multiply(E));
    }
    return G;
  };
}

// the camera about `view.target` at `view.azimuth`, `view.elevation`, `view.distance`:
// drag to orbit, wheel to zoom, shift-drag to pan; returns the function placing it
function orbitCamera(THREE, canvas, camera, view, render) {
  function placeCamera() {
    const { target, distance, azimuth, elevation } = view;
    camera.position.set(target.x + distance * Math.cos(elevation) * Math.cos(azimuth),
                        target.y + distance * Math.cos(elevation) * Math.sin(azimuth),
                        target.z + distance * Math.sin(elevation));
    camera.lookAt(target);
  }
  let drag = null;
  canvas.addEventListener("pointerdown", (e) => {
    drag = { x: e.clientX, y: e.clientY, pan: e.shiftKey || e.button === 2 };
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener("pointerup", () => { drag = null; });
  canvas.addEventListener("contextmenu", (e) => e.preventDefault());
  canvas.addEventListener("pointermove", (e) => {
    if (!drag) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    drag.x = e.clientX;
    drag.y = e.clientY;
    if (drag.pan) {
      const right = new THREE.Vector3().setFromMatrixColumn(camera.matrixWorld, 0);
      const up = new THREE.Vector3().setFromMatrixColumn(camera.matrixWorld, 1);
      const k = view.distance / canvas.clientHeight;
      view.target.addScaledVector(right, -dx * k).addScaledVector(up, dy * k);
    } else {
      view.azimuth -= dx * 0.008;
      view.elevation = Math.min(Math.max(view.elevation + dy * 0.008, -1.5), 1.5);
    }
    placeCamera();
    render();
  });
  canvas.addEventListener("wheel", (e) => {
    e.preventDefault();
    view.distance *= Math.exp(e.deltaY * 0.001);
    placeCamera();
    render();
  }, { passive: false });
  return placeCamera;
}

// the renderer follows the canvas's size; returns the resize function (also on resize)
function fitToCanvas(renderer, canvas, camera, render) {
  function resize() {
    const w = canvas.clientWidth, h = canvas.clientHeight;
    renderer.setSize(w, h, false);
    camera.aspect = w / Math.max(h, 1);
    camera.updateProjectionMatrix();
    render();
  }
  window.addEventListener("resize", resize);
  return resize;
}

// run the page's main(); if it fails, say why in the page's #error box (and in
// document.body.dataset.error, for tests)
function startPage(main) {
  main().catch((err) => {
    document.body.dataset.error = String(err && err.message ? err.message : err);
    const box = document.getElementById("error");
    box.textContent = `The 3-D view could not start: ${document.body.dataset.error}`;
    box.style.display = "block";
  });
}
