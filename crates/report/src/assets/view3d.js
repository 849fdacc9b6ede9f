/* spacewise report: the 3D view. three.js travels in the page as text (the release's minified
 * ES modules and OrbitControls) and is imported through blob URLs, which works from file://
 * with no server and no network. Built the first time the 3D tab is shown. */
const SW = window.SW;
let view = null;

window.addEventListener('sw-show3d', () => {
  if (!view) {
    view = start().catch((e) => {
      const msg = document.getElementById('view3d-msg');
      msg.textContent = 'The 3D view could not start here: ' + e.message;
      document.documentElement.dataset.ready3d = 'failed';
      console.warn('spacewise 3D view:', e);
    });
  }
});

async function loadThree() {
  const text = (id) => document.getElementById(id).textContent;
  const url = (s) => URL.createObjectURL(new Blob([s], { type: 'text/javascript' }));
  const core = url(text('three-core'));
  const mod = url(text('three-module').split('"./three.core.min.js"').join(JSON.stringify(core)));
  const orbit = url(text('three-orbit').split("'three'").join(JSON.stringify(mod)));
  const THREE = await import(mod);
  const { OrbitControls } = await import(orbit);
  return { THREE, OrbitControls };
}

async function start() {
  const t0 = performance.now();
  const { THREE, OrbitControls } = await loadThree();
  const host = document.getElementById('view3d');
  const { model, points: P, origin: O, bounds: B } = SW;
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  const hint = document.createElement('div');
  hint.className = 'hint3d';
  hint.textContent = 'drag: orbit · right-drag: pan · scroll: zoom · click: select · Fit: home view';
  host.replaceChildren(renderer.domElement, hint);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf4f5f2);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8f96, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(-0.5, -0.8, 1.2);
  scene.add(sun);

  const z = (v) => (v || 0) - O[2];
  const pickable = [];
  const byId = new Map();
  const add = (id, obj) => { obj.userData.id = id; pickable.push(obj); if (!byId.has(id)) byId.set(id, []); byId.get(id).push(obj); };

  // Rooms: their floors.
  const rooms = new THREE.Group();
  (model.spaces || []).forEach((s, k) => {
    const shape = new THREE.Shape(s.polygon.map((p) => new THREE.Vector2(p[0] - O[0], p[1] - O[1])));
    const mesh = new THREE.Mesh(new THREE.ShapeGeometry(shape), new THREE.MeshLambertMaterial({
      color: SW.roomFills[k % SW.roomFills.length], transparent: true, opacity: 0.55, side: THREE.DoubleSide, depthWrite: false,
    }));
    mesh.position.z = z(s.floor_elevation) + 0.01;
    add(s.id, mesh);
    rooms.add(mesh);
  });
  // Walls: boxes along their axes; openings: boxes a little thicker than their wall.
  const walls = new THREE.Group(), openings = new THREE.Group();
  const wallMeshes = [];
  const edgeMat = new THREE.LineBasicMaterial({ color: 0x2a323a, transparent: true, opacity: 0.5 });
  const wallBy = new Map();
  (model.walls || []).forEach((w) => {
    const [p, q] = w.axis, len = Math.hypot(q[0] - p[0], q[1] - p[1]);
    if (len < 1e-6) return;
    const geo = new THREE.BoxGeometry(len, Math.max(w.thickness, 0.02), Math.max(w.height, 0.05));
    const mat = new THREE.MeshLambertMaterial({ color: w.kind === 'exterior' ? 0x8d969e : 0xc3c9ce, transparent: true, opacity: 0.92 });
    const mesh = new THREE.Mesh(geo, mat);
    mesh.position.set((p[0] + q[0]) / 2 - O[0], (p[1] + q[1]) / 2 - O[1], z(w.base_elevation) + w.height / 2);
    mesh.rotation.z = Math.atan2(q[1] - p[1], q[0] - p[0]);
    mesh.add(new THREE.LineSegments(new THREE.EdgesGeometry(geo), edgeMat));
    mesh.userData.base = mat.color.getHex();
    add(w.id, mesh);
    wallMeshes.push([w.id, mesh]);
    wallBy.set(w.id, w);
    walls.add(mesh);
  });
  (model.openings || []).forEach((o) => {
    const w = wallBy.get(o.wall);
    if (!w) return;
    const [p, q] = w.axis, len = Math.hypot(q[0] - p[0], q[1] - p[1]);
    const u = [(q[0] - p[0]) / len, (q[1] - p[1]) / len];
    const mesh = new THREE.Mesh(new THREE.BoxGeometry(o.width, w.thickness + 0.06, o.height),
      new THREE.MeshLambertMaterial({ color: o.type === 'window' ? 0x2f93d6 : 0xe0912b, transparent: true, opacity: 0.9 }));
    mesh.position.set(p[0] + u[0] * o.offset - O[0], p[1] + u[1] * o.offset - O[1], z(w.base_elevation) + (o.sill || 0) + o.height / 2);
    mesh.rotation.z = Math.atan2(u[1], u[0]);
    mesh.userData.base = mesh.material.color.getHex();
    add(o.id, mesh);
    openings.add(mesh);
  });
  // Points, one cloud per class so that each can be hidden.
  const clouds = new Map();
  for (let k = 0; k < P.names.length; k++) {
    let n = 0;
    for (let i = 0; i < P.n; i++) if (P.cls[i] === k) n++;
    if (!n) continue;
    const pos = new Float32Array(n * 3);
    for (let i = 0, j = 0; i < P.n; i++) {
      if (P.cls[i] !== k) continue;
      pos[j++] = P.x[i]; pos[j++] = P.y[i]; pos[j++] = P.z[i];
    }
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
    const name = P.names[k];
    const pts = new THREE.Points(g, new THREE.PointsMaterial({ color: SW.classColours[name] || '#777777', size: 2, sizeAttenuation: false, transparent: true, opacity: name === 'wall' ? 0.5 : 0.7 }));
    clouds.set(name, pts);
    scene.add(pts);
  }
  scene.add(rooms, walls, openings);

  // Camera over the storey's south-west corner, looking at its centre.
  THREE.Object3D.DEFAULT_UP.set(0, 0, 1);
  const camera = new THREE.PerspectiveCamera(45, 1, 0.05, 5000);
  camera.up.set(0, 0, 1);
  const controls = new OrbitControls(camera, renderer.domElement);
  function home() {
    const cx = (B.x0 + B.x1) / 2, cy = (B.y0 + B.y1) / 2, d = Math.max(B.x1 - B.x0, B.y1 - B.y0, 4);
    controls.target.set(cx, cy, 1.2);
    camera.position.set(cx - 0.45 * d, cy - 0.85 * d, 0.9 * d);
    controls.update();
  }
  home();
  const render = () => renderer.render(scene, camera);
  controls.addEventListener('change', render);

  function resize() {
    const w = host.clientWidth, h = host.clientHeight;
    if (!w || !h) return;
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    render();
  }
  new ResizeObserver(resize).observe(host);

  const white = new THREE.Color(0xffffff);
  function paint() {
    const L = SW.layers;
    rooms.visible = L.rooms; walls.visible = L.walls; openings.visible = L.openings;
    for (const [name, pts] of clouds) pts.visible = !!L.classes[name];
    for (const [id, mesh] of wallMeshes) {
      const c = SW.wallColour(id);
      mesh.material.color.set(c || mesh.userData.base);
      if (c) mesh.material.color.lerp(white, 0.2);
    }
    for (const list of byId.values()) list.forEach((m) => m.material.emissive && m.material.emissive.setHex(0x000000));
    const sel = SW.selected;
    if (sel && byId.has(sel)) byId.get(sel).forEach((m) => m.material.emissive && m.material.emissive.setHex(0xc05a00));
    render();
  }
  window.addEventListener('sw-layers', paint);
  window.addEventListener('sw-select', paint);
  window.addEventListener('sw-fit', () => { home(); render(); });

  // Click to select (a press that did not move the camera).
  const ray = new THREE.Raycaster();
  let down = null;
  renderer.domElement.addEventListener('pointerdown', (e) => { down = [e.clientX, e.clientY]; });
  renderer.domElement.addEventListener('pointerup', (e) => {
    if (!down || Math.abs(e.clientX - down[0]) + Math.abs(e.clientY - down[1]) > 3) return;
    const r = renderer.domElement.getBoundingClientRect();
    ray.setFromCamera(new THREE.Vector2(((e.clientX - r.left) / r.width) * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1), camera);
    const hit = ray.intersectObjects(pickable.filter((m) => m.parent.visible), false)[0];
    SW.select(hit ? hit.object.userData.id : null);
  });

  resize();
  paint();
  document.documentElement.dataset.ready3d = (performance.now() - t0).toFixed(0);
}
