// The cfree viewer: reads the page's JSON (crates/cfree/src/scene/view.rs documents it),
// builds a three.js scene (z up) and animates the robot's bodies along the frames.
// Exposes window.cfreeViewer for tests and scripts: ready (a frame was drawn), renders (how
// many), frame, frames, setFrame(i), bodyPosition(b), toScreen([x, y, z]) (scene coordinates
// to canvas pixels), errors (uncaught, as strings).
(function () {
  'use strict';
  const T = window.CFREE_THREE;
  const api = { ready: false, renders: 0, frame: 0, frames: 0, errors: [] };
  window.cfreeViewer = api;
  window.addEventListener('error', (e) => api.errors.push(String(e.message)));

  const data = JSON.parse(document.getElementById('cfree-data').textContent);
  const bytes = (s) => {
    const bin = atob(s);
    const out = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
    return out.buffer;
  };
  const f32 = (s) => new Float32Array(bytes(s));
  const u32 = (s) => new Uint32Array(bytes(s));

  document.getElementById('cfree-title').textContent =
    data.name + (data.solved ? '' : ' — not solved');
  document.getElementById('cfree-caption').textContent = data.caption || data.description;

  const canvas = document.getElementById('cfree-canvas');
  const renderer = new T.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  const scene = new T.Scene();
  scene.background = new T.Color(0xf4f5f7);

  // Everything drawn hangs from `root`; a planar scene's prisms are flattened (z scaled to
  // at most 8% of the workspace's width) so that the walls do not hide the floor.
  const root = new T.Group();
  scene.add(root);
  const lo = new T.Vector3(...data.bounds.lo);
  const hi = new T.Vector3(...data.bounds.hi);
  if (data.planar) {
    const wide = Math.max(hi.x - lo.x, hi.y - lo.y);
    const tall = hi.z - lo.z;
    const k = tall > 0.08 * wide ? 0.08 * wide / tall : 1;
    root.scale.set(1, 1, k);
    lo.z *= k;
    hi.z *= k;
  }
  api.zScale = root.scale.z;
  const center = lo.clone().add(hi).multiplyScalar(0.5);
  const size = Math.max(hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-6);
  const marker = 0.012 * size;

  const camera = new T.PerspectiveCamera(40, 1, size * 1e-3, size * 100);
  camera.up.set(0, 0, 1);
  const controls = new T.OrbitControls(camera, canvas);
  controls.target.copy(center);

  scene.add(new T.AmbientLight(0xffffff, 0.55));
  const sun = new T.DirectionalLight(0xffffff, 1.6);
  sun.position.set(center.x + size, center.y - 0.6 * size, center.z + 2 * size);
  scene.add(sun);
  const fill = new T.DirectionalLight(0xffffff, 0.5);
  fill.position.set(center.x - size, center.y + size, center.z + 0.5 * size);
  scene.add(fill);

  // The workspace's outline.
  {
    const z = data.planar ? 0 : lo.z;
    const w = [lo.x, lo.y, z, hi.x, lo.y, z, hi.x, lo.y, z, hi.x, hi.y, z,
      hi.x, hi.y, z, lo.x, hi.y, z, lo.x, hi.y, z, lo.x, lo.y, z];
    const g = new T.BufferGeometry();
    g.setAttribute('position', new T.Float32BufferAttribute(w, 3));
    root.add(new T.LineSegments(g, new T.LineBasicMaterial({ color: 0x888888 })));
  }

  // Geometry of each shape, meshes decoded once.
  const meshGeometry = data.meshes.map((m) => {
    const g = new T.BufferGeometry();
    g.setAttribute('position', new T.BufferAttribute(f32(m.positions), 3));
    if (m.triangles > 0) {
      g.setIndex(new T.BufferAttribute(u32(m.indices), 1));
      g.computeVertexNormals();
    }
    return { g, solid: m.triangles > 0 };
  });
  function shapeObject(shape, material) {
    let g;
    switch (shape.type) {
      case 'sphere':
        g = new T.SphereGeometry(shape.radius > 0 ? shape.radius : marker, 32, 16);
        break;
      case 'box': {
        const h = shape.half_extents;
        g = new T.BoxGeometry(2 * h[0], 2 * h[1], 2 * h[2]);
        break;
      }
      case 'capsule':
        g = new T.CapsuleGeometry(shape.radius, 2 * shape.half_height, 8, 24);
        g.rotateX(Math.PI / 2);
        break;
      case 'cylinder':
        g = new T.CylinderGeometry(shape.radius, shape.radius, 2 * shape.half_height, 32);
        g.rotateX(Math.PI / 2);
        break;
      case 'mesh': {
        const m = meshGeometry[shape.mesh];
        if (!m.solid) {
          return new T.Points(m.g, new T.PointsMaterial({ color: material.color, size: marker }));
        }
        return new T.Mesh(m.g, material);
      }
      default:
        throw new Error('cfree viewer: unknown shape type ' + shape.type);
    }
    return new T.Mesh(g, material);
  }
  function place(obj, p) {
    obj.position.set(p[0], p[1], p[2]);
    obj.quaternion.set(p[3], p[4], p[5], p[6]);
  }
  function bodyGroup(body, material) {
    const group = new T.Group();
    for (const part of body.parts) {
      const o = shapeObject(part.shape, material);
      place(o, part.pose);
      group.add(o);
    }
    if (body.parts.length === 0) {
      group.add(shapeObject({ type: 'sphere', radius: 0 }, material));
    }
    return group;
  }

  const obstacleMaterial = new T.MeshPhongMaterial({ color: 0x7d8594, flatShading: true, side: T.DoubleSide });
  for (const o of data.obstacles) {
    const obj = shapeObject(o.shape, obstacleMaterial);
    place(obj, o.pose);
    root.add(obj);
  }

  const ghost = (color) => new T.MeshPhongMaterial({ color, transparent: true, opacity: 0.45, flatShading: true, depthWrite: false });
  // The start (every body, green), the goal (the body the goal constrains, red) and the
  // goal region (a ball of the tolerance, or a slab across x).
  data.bodies.forEach((body, b) => {
    const s = bodyGroup(body, ghost(0x2faa55));
    place(s, data.start.poses[b]);
    root.add(s);
  });
  const region = data.goal.region;
  if (!region || region.shape !== 'slab') {
    const g = bodyGroup(data.bodies[data.goal.body], ghost(0xd03030));
    place(g, data.goal.pose);
    root.add(g);
  }
  if (region) {
    const m = new T.MeshBasicMaterial({ color: 0xd03030, transparent: true, opacity: 0.15, depthWrite: false });
    const c = region.center;
    let g;
    if (region.shape === 'slab') {
      g = new T.BoxGeometry(2 * region.radius, hi.y - lo.y, Math.max(data.bounds.hi[2] - data.bounds.lo[2], 1e-3));
      g.translate(c[0], (lo.y + hi.y) / 2, (data.bounds.lo[2] + data.bounds.hi[2]) / 2);
    } else {
      g = new T.SphereGeometry(region.radius, 32, 16);
      g.translate(c[0], c[1], c[2]);
    }
    root.add(new T.Mesh(g, m));
  }

  const robotMaterial = new T.MeshPhongMaterial({ color: 0xf08c1e, flatShading: true });
  const bodies = data.bodies.map((body) => {
    const g = bodyGroup(body, robotMaterial);
    root.add(g);
    return { group: g, poses: f32(body.poses) };
  });

  // The tree or roadmap and the path's trace.
  const tree = new T.BufferGeometry();
  tree.setAttribute('position', new T.BufferAttribute(f32(data.tree.points), 3));
  tree.setIndex(new T.BufferAttribute(u32(data.tree.segments), 1));
  // A dense tree fades so that it does not hide the scene.
  const treeOpacity = Math.min(0.55, Math.max(0.08, 0.55 * Math.sqrt(500 / Math.max(data.tree.drawn_edges, 1))));
  const treeLines = new T.LineSegments(tree, new T.LineBasicMaterial({ color: 0x5a8fd8, transparent: true, opacity: treeOpacity, depthWrite: false }));
  root.add(treeLines);
  const trace = new T.BufferGeometry();
  trace.setAttribute('position', new T.BufferAttribute(f32(data.path), 3));
  const pathLine = new T.Line(trace, new T.LineBasicMaterial({ color: 0xc81e1e }));
  pathLine.visible = data.solved;
  root.add(pathLine);

  // Views.
  function view(top) {
    if (top) {
      // From above, a hair off the vertical so that the orbit has a direction.
      camera.position.set(center.x, center.y - 1e-3 * size, center.z + 2.2 * size);
    } else {
      camera.position.set(center.x + 1.3 * size, center.y - 1.6 * size, center.z + 1.2 * size);
    }
    controls.target.copy(center);
    controls.update();
    requestRender();
  }

  // Time.
  const times = f32(data.times);
  const n = data.frames;
  api.frames = n;
  const slider = document.getElementById('cfree-slider');
  const timeLabel = document.getElementById('cfree-time');
  const playButton = document.getElementById('cfree-play');
  slider.max = String(Math.max(n - 1, 0));
  const total = times[n - 1] || 0;
  const unit = data.time_unit === 's' ? ' s' : '';
  function setFrame(i) {
    i = Math.max(0, Math.min(n - 1, Math.round(i)));
    api.frame = i;
    for (const b of bodies) place(b.group, b.poses.subarray(7 * i, 7 * i + 7));
    slider.value = String(i);
    timeLabel.textContent = (data.time_unit === 's' ? 't = ' : 'along ') +
      times[i].toFixed(2) + ' / ' + total.toFixed(2) + unit;
    requestRender();
  }
  api.setFrame = setFrame;
  api.bodyPosition = (b) => {
    const p = bodies[b || 0].group.position;
    return [p.x, p.y, p.z];
  };
  // Scene coordinates to canvas pixels.
  api.toScreen = (p) => {
    root.updateMatrixWorld();
    camera.updateMatrixWorld();
    const v = root.localToWorld(new T.Vector3(p[0], p[1], p[2])).project(camera);
    const r = canvas.getBoundingClientRect();
    return [(v.x + 1) / 2 * r.width, (1 - v.y) / 2 * r.height];
  };
  slider.addEventListener('input', () => { stop(); setFrame(Number(slider.value)); });

  // Play: the whole path in about 8 s (a kinodynamic plan in its own time, 2 to 20 s).
  let playing = false;
  let last = 0;
  let clock = 0;
  const playSeconds = data.time_unit === 's' ? Math.min(Math.max(total, 2), 20) : 8;
  function frameAt(t) {
    let a = 0;
    let b = n - 1;
    while (a < b) {
      const m = (a + b + 1) >> 1;
      if (times[m] <= t) a = m; else b = m - 1;
    }
    return a;
  }
  function tick(now) {
    if (!playing) return;
    const dt = last ? (now - last) / 1000 : 0;
    last = now;
    clock += dt * (total > 0 ? total / playSeconds : 0);
    if (clock >= total) {
      clock = total;
      setFrame(n - 1);
      stop();
      return;
    }
    setFrame(frameAt(clock));
    requestAnimationFrame(tick);
  }
  function stop() { playing = false; playButton.textContent = 'Play'; }
  playButton.addEventListener('click', () => {
    if (playing) { stop(); return; }
    if (n < 2) return;
    playing = true;
    playButton.textContent = 'Pause';
    if (api.frame >= n - 1) setFrame(0);
    clock = times[api.frame];
    last = 0;
    requestAnimationFrame(tick);
  });
  playButton.disabled = n < 2;
  slider.disabled = n < 2;

  document.getElementById('cfree-show-tree').addEventListener('change', (e) => { treeLines.visible = e.target.checked; requestRender(); });
  document.getElementById('cfree-show-path').addEventListener('change', (e) => { pathLine.visible = e.target.checked && data.solved; requestRender(); });
  document.getElementById('cfree-top').addEventListener('click', () => view(true));
  document.getElementById('cfree-3d').addEventListener('click', () => view(false));

  // Rendering on demand: after a change of view, frame or size.
  let pending = false;
  function render() {
    pending = false;
    const w = canvas.clientWidth;
    const h = canvas.clientHeight;
    if (canvas.width !== Math.floor(w * renderer.getPixelRatio()) || canvas.height !== Math.floor(h * renderer.getPixelRatio())) {
      renderer.setSize(w, h, false);
      camera.aspect = w / Math.max(h, 1);
      camera.updateProjectionMatrix();
    }
    renderer.render(scene, camera);
    api.renders += 1;
    api.ready = true;
  }
  function requestRender() {
    if (!pending) {
      pending = true;
      requestAnimationFrame(render);
    }
  }
  api.render = render;
  controls.addEventListener('change', requestRender);
  window.addEventListener('resize', requestRender);

  view(data.planar);
  setFrame(0);
})();
