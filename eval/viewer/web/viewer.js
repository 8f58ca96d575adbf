// trisense viewer: camera, GPR and world views of one run, kept in step.
// The state is one camera frame; its pose (the fused track's index) and its
// scan (the scan sync gave it) follow from fusion.json's sync. Choosing a
// frame anywhere (buttons, slider, keys, a click on the radargram, on a
// pose in 3D or on the deck plan) moves every view. data.js holds the run; frames and their
// overlays are loaded when shown.
'use strict';

(function () {
  const D = window.TRISENSE;
  const $ = (id) => document.getElementById(id);
  const frameCount = D.camera.files.length;
  const state = { frame: 0, playing: false, timer: null };

  // ---- synchronisation -------------------------------------------------
  function poseOf(frame) { return D.sync.pose_of_frame[frame]; }
  function scanOf(frame) { return D.sync.scan_of_frame[frame]; }
  // The frame whose synchronised scan is nearest `scan`.
  function frameOfScan(scan) {
    let best = -1, bestD = Infinity;
    for (let f = 0; f < frameCount; ++f) {
      const s = scanOf(f);
      if (s === null) continue;
      const d = Math.abs(s - scan);
      if (d < bestD) { bestD = d; best = f; }
    }
    return best;
  }

  // ---- camera view -------------------------------------------------------
  const img = $('camera-image');
  const overlay = $('camera-overlay');
  overlay.width = D.camera.width;
  overlay.height = D.camera.height;
  const overlays = {};  // chunk -> {frame: {f, o, e}}
  const pendingChunks = {};
  window.TRISENSE_OVERLAYS = function (chunk, data) {
    overlays[chunk] = data;
    if (Math.floor(state.frame / D.overlays.chunk) === chunk) drawOverlay();
  };
  function loadChunk(chunk) {
    if (chunk < 0 || chunk >= D.overlays.chunks || overlays[chunk] || pendingChunks[chunk]) return;
    pendingChunks[chunk] = true;
    const s = document.createElement('script');
    s.src = 'overlays/' + String(chunk).padStart(4, '0') + '.js';
    document.head.appendChild(s);
  }
  function drawOverlay() {
    const g = overlay.getContext('2d');
    g.clearRect(0, 0, overlay.width, overlay.height);
    const chunk = overlays[Math.floor(state.frame / D.overlays.chunk)];
    const o = chunk && chunk[String(state.frame)];
    if (!o) return;
    const dot = (list, colour, r) => {
      if (!list) return;
      g.fillStyle = colour;
      g.beginPath();  // one path for all, one fill (a call per point is slow on a long list)
      for (let i = 0; i + 1 < list.length; i += 2) g.rect(list[i] - r, list[i + 1] - r, 2 * r, 2 * r);
      g.fill();
    };
    if ($('show-features').checked) dot(o.f, '#00e676', 1.5);
    if ($('show-outlines').checked && o.o) {
      g.strokeStyle = '#ffeb3b';
      g.lineWidth = 2;
      for (const poly of o.o) {
        g.beginPath();
        for (let i = 0; i + 1 < poly.length; i += 2) {
          if (i === 0) g.moveTo(poly[i], poly[i + 1]); else g.lineTo(poly[i], poly[i + 1]);
        }
        g.closePath();
        g.stroke();
      }
    }
    if ($('show-edge-points').checked) dot(o.e, '#00b0ff', 3);
  }
  const preloaded = [];
  function showCamera() {
    $('frame-label').textContent = 'frame ' + state.frame + ' / ' + (frameCount - 1) +
      '  t = ' + D.camera.t_s[state.frame].toFixed(3) + ' s';
    loadChunk(Math.floor(state.frame / D.overlays.chunk));
    loadChunk(Math.floor((state.frame + D.overlays.chunk / 2) / D.overlays.chunk));
    if (!D.camera.images) { drawOverlay(); return; }
    img.src = D.camera.files[state.frame];
    drawOverlay();
    // The next frames, so that stepping and playing do not wait on the disk.
    for (let k = 1; k <= 3 && state.frame + k < frameCount; ++k) {
      const p = new Image();
      p.src = D.camera.files[state.frame + k];
      preloaded[k - 1] = p;
    }
  }

  // ---- GPR view -------------------------------------------------------------
  const rg = D.radargram;
  const canvas = $('radargram');
  const rgImage = new Image();
  rgImage.onload = () => drawRadargram();
  rgImage.src = rg.png;
  const margin = { left: 48, right: 8, top: 14, bottom: 28 };
  const vMPerNs = 0.299792458 / Math.sqrt(Math.max(1, rg.eps_r));
  function plotWidth() { return canvas.width - margin.left - margin.right; }
  function scanToX(scan) { return margin.left + (scan + 0.5) / rg.scans * plotWidth(); }
  function xToScan(x) { return (x - margin.left) / plotWidth() * rg.scans - 0.5; }
  function drawRadargram() {
    const w = canvas.clientWidth, h = canvas.clientHeight;
    if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
    // Where the plot lies in canvas pixels (for scripts and tests).
    canvas.dataset.plotLeft = String(margin.left);
    canvas.dataset.plotWidth = String(plotWidth());
    canvas.dataset.scans = String(rg.scans);
    const g = canvas.getContext('2d');
    g.fillStyle = '#fff';
    g.fillRect(0, 0, w, h);
    const ph = h - margin.top - margin.bottom;
    if (rgImage.complete && rgImage.naturalWidth) g.drawImage(rgImage, margin.left, margin.top, plotWidth(), ph);
    g.fillStyle = '#222';
    g.strokeStyle = '#222';
    g.font = '11px sans-serif';
    // Distance axis (m), from scans per metre.
    const spanM = rg.scans / rg.scans_per_m;
    const step = niceStep(spanM, 10);
    for (let m = 0; m <= spanM + 1e-9; m += step) {
      const x = scanToX(m * rg.scans_per_m);
      g.fillRect(x, margin.top + ph, 1, 4);
      g.fillText(fmt(m), x - 6, margin.top + ph + 15);
    }
    g.fillText('distance (m)', margin.left + plotWidth() / 2 - 30, h - 2);
    // Depth axis (m): d = v t / 2.
    const depthAt = (row) => 0.5 * vMPerNs * (rg.t_first_ns + row / rg.height * rg.samples * rg.dt_ns);
    const maxDepth = depthAt(rg.height);
    const dstep = niceStep(maxDepth, 6);
    for (let d = 0; d <= maxDepth + 1e-9; d += dstep) {
      const row = ((2 * d / vMPerNs) - rg.t_first_ns) / (rg.samples * rg.dt_ns) * rg.height;
      if (row < 0) continue;
      const y = margin.top + row / rg.height * ph;
      g.fillRect(margin.left - 4, y, 4, 1);
      g.fillText(fmt(d), 4, y + 4);
    }
    g.fillText('depth (m)', 2, 10);
    // The plate bars (cyan) and the TSSMs (yellow ticks).
    g.fillStyle = 'rgba(0, 188, 212, 0.8)';
    for (const [a, b] of D.bars) g.fillRect(scanToX(a), margin.top - 10, Math.max(2, scanToX(b) - scanToX(a)), 6);
    g.fillStyle = '#f9a825';
    for (const t of D.tssms) g.fillRect(scanToX(t.scan) - 1, margin.top - 4, 3, 10);
    // The current scan.
    const scan = scanOf(state.frame);
    if (scan !== null) {
      g.fillStyle = '#e53935';
      g.fillRect(scanToX(scan) - 1, margin.top, 2, ph);
    }
  }
  function niceStep(span, count) {
    const raw = span / Math.max(1, count);
    const p = Math.pow(10, Math.floor(Math.log10(raw)));
    for (const m of [1, 2, 5, 10]) if (m * p >= raw) return m * p;
    return 10 * p;
  }
  function fmt(v) { return String(Math.round(v * 1000) / 1000); }
  canvas.addEventListener('click', (ev) => {
    const rect = canvas.getBoundingClientRect();
    const scan = xToScan((ev.clientX - rect.left) * canvas.width / rect.width);
    canvas.dataset.clickedScan = String(scan);
    const f = frameOfScan(Math.max(0, Math.min(rg.scans - 1, scan)));
    if (f >= 0) select(f);
  });

  // ---- world view ---------------------------------------------------------------
  const W = D.world;
  const box = $('world-box');
  $('world-frame').textContent = '(' + W.frame + ')';
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  box.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xfafafa);
  const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 1000);
  camera.up.set(0, 0, 1);
  // The survey is drawn once per view change into a texture; a step draws
  // that texture and the cursors over it, so stepping costs the same on a
  // long deck as on a short one (software WebGL included).
  const cursorScene = new THREE.Scene();
  const backdrop = new THREE.WebGLRenderTarget(1, 1);
  const backdropScene = new THREE.Scene();
  const backdropCamera = new THREE.OrthographicCamera(-1, 1, 1, -1, 0, 1);
  backdropScene.add(new THREE.Mesh(new THREE.PlaneGeometry(2, 2),
    new THREE.MeshBasicMaterial({ map: backdrop.texture, depthTest: false, depthWrite: false })));
  let surveyChanged = true;
  let renderQueued = false;
  function render() {
    if (renderQueued) return;
    renderQueued = true;
    requestAnimationFrame(() => {
      renderQueued = false;
      if (surveyChanged) {
        renderer.setRenderTarget(backdrop);
        renderer.render(scene, camera);
        renderer.setRenderTarget(null);
        surveyChanged = false;
      }
      renderer.render(backdropScene, backdropCamera);
      renderer.autoClear = false;
      renderer.render(cursorScene, camera);  // the cursors stay in front
      renderer.autoClear = true;
    });
  }
  function redrawSurvey() { surveyChanged = true; render(); }
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.addEventListener('change', redrawSurvey);

  function positions(flat) { return new THREE.Float32BufferAttribute(flat, 3); }
  function line(flat, colour) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', positions(flat));
    return new THREE.Line(g, new THREE.LineBasicMaterial({ color: colour }));
  }
  function points(flat, colour, size) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', positions(flat));
    return new THREE.Points(g, new THREE.PointsMaterial({ color: colour, size: size, sizeAttenuation: false }));
  }
  const cameraTrack = line(W.cameras, 0x2962ff);
  const cameraPoses = points(W.cameras, 0x2962ff, 4);
  const gprTrack = line(W.gpr, 0xff6d00);
  const mapPoints = points(W.map, 0x9e9e9e, 2);
  const platePoints = points(W.plate_points, 0xd50000, 4);
  scene.add(cameraTrack, cameraPoses, gprTrack, mapPoints, platePoints);
  const truthGroup = new THREE.Group();
  if (D.truth) {
    truthGroup.add(line(D.truth.cameras, 0x2e7d32));
    for (const corners of D.truth.plates) truthGroup.add(line(corners.concat(corners.slice(0, 3)), 0xb71c1c));
    scene.add(truthGroup);
  }
  // The radargram as a curtain under the GPR track, from its top sample to its deepest.
  const curtain = new THREE.Group();
  (function buildCurtain() {
    const c = W.curtain;
    const n = c.u.length;
    if (n < 2) return;
    const pos = [], uv = [], index = [];
    for (let i = 0; i < n; ++i) {
      const x = c.top[3 * i], y = c.top[3 * i + 1], z = c.top[3 * i + 2];
      pos.push(x, y, z - c.top_m, x, y, z - c.depth_m);
      uv.push(c.u[i], 1, c.u[i], 0);
      if (i + 1 < n) index.push(2 * i, 2 * i + 1, 2 * i + 2, 2 * i + 1, 2 * i + 3, 2 * i + 2);
    }
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
    g.setAttribute('uv', new THREE.Float32BufferAttribute(uv, 2));
    g.setIndex(index);
    const texture = new THREE.TextureLoader().load(c.texture, redrawSurvey);
    const mesh = new THREE.Mesh(g, new THREE.MeshBasicMaterial({ map: texture, side: THREE.DoubleSide }));
    curtain.add(mesh);
    scene.add(curtain);
  })();
  const cursorCamera = new THREE.Mesh(new THREE.SphereGeometry(1, 12, 8), new THREE.MeshBasicMaterial({ color: 0x2962ff }));
  const cursorGpr = new THREE.Mesh(new THREE.SphereGeometry(1, 12, 8), new THREE.MeshBasicMaterial({ color: 0xe53935 }));
  const cursorLink = line([0, 0, 0, 0, 0, 0], 0xe53935);
  cursorScene.add(cursorCamera, cursorGpr, cursorLink);

  // Frame the whole survey.
  const bounds = new THREE.Box3().setFromBufferAttribute(positions(W.cameras.length ? W.cameras : [0, 0, 0]));
  bounds.expandByObject(gprTrack);
  const centre = bounds.getCenter(new THREE.Vector3());
  const radius = Math.max(0.5, bounds.getSize(new THREE.Vector3()).length() / 2);
  for (const c of [cursorCamera, cursorGpr]) c.scale.setScalar(radius / 120);
  controls.target.copy(centre);
  camera.position.set(centre.x, centre.y - 1.6 * radius, centre.z + 1.0 * radius);
  camera.near = radius / 1000;
  camera.far = radius * 100;
  controls.update();

  function resize() {
    const w = box.clientWidth, h = box.clientHeight;
    renderer.setSize(w, h);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
    const size = renderer.getDrawingBufferSize(new THREE.Vector2());
    backdrop.setSize(size.x, size.y);
    redrawSurvey();
    drawRadargram();
  }
  window.addEventListener('resize', resize);
  function showWorld() {
    const k = poseOf(state.frame);
    cursorCamera.visible = k >= 0 && 3 * k + 2 < W.cameras.length;
    if (cursorCamera.visible) cursorCamera.position.fromArray(W.cameras, 3 * k);
    const scan = scanOf(state.frame);
    const g = scan === null ? -1 : Math.round(scan / W.gpr_step);
    cursorGpr.visible = g >= 0 && 3 * g + 2 < W.gpr.length;
    if (cursorGpr.visible) cursorGpr.position.fromArray(W.gpr, 3 * Math.min(g, W.gpr.length / 3 - 1));
    cursorLink.visible = cursorCamera.visible && cursorGpr.visible;
    if (cursorLink.visible) {
      const a = cursorLink.geometry.attributes.position;
      a.setXYZ(0, cursorCamera.position.x, cursorCamera.position.y, cursorCamera.position.z);
      a.setXYZ(1, cursorGpr.position.x, cursorGpr.position.y, cursorGpr.position.z);
      a.needsUpdate = true;
    }
    render();
  }
  // Clicking near a camera pose chooses its frame.
  const raycaster = new THREE.Raycaster();
  let downAt = null;
  renderer.domElement.addEventListener('pointerdown', (ev) => { downAt = [ev.clientX, ev.clientY]; });
  renderer.domElement.addEventListener('pointerup', (ev) => {
    if (!downAt || Math.hypot(ev.clientX - downAt[0], ev.clientY - downAt[1]) > 4) return;
    const rect = renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2((ev.clientX - rect.left) / rect.width * 2 - 1,
                                  -(ev.clientY - rect.top) / rect.height * 2 + 1);
    raycaster.params.Points.threshold = radius / 100;
    raycaster.setFromCamera(ndc, camera);
    const hits = raycaster.intersectObject(cameraPoses);
    if (!hits.length) return;
    // The pose nearest the pointer's ray, not the nearest to the eye.
    const hit = hits.reduce((a, b) => (b.distanceToRay < a.distanceToRay ? b : a));
    select(D.sync.frame_of_pose[hit.index]);
  });
  // For scripts and tests: where camera pose k is drawn, in client pixels.
  window.trisenseViewer = {
    // Where plan point (x, y) (frame P, metres) is on the screen.
    planOnScreen(x, y) {
      const [u, v] = planToCanvas(x, y);
      const r = planCanvas.getBoundingClientRect();
      return [r.left + u * r.width / planCanvas.width, r.top + v * r.height / planCanvas.height];
    },
    poseOnScreen(k) {
      const p = new THREE.Vector3().fromArray(W.cameras, 3 * k).project(camera);
      const rect = renderer.domElement.getBoundingClientRect();
      return [rect.left + (p.x + 1) / 2 * rect.width, rect.top + (1 - p.y) / 2 * rect.height];
    },
  };
  for (const [id, obj] of [['show-truth', truthGroup], ['show-map', mapPoints], ['show-curtain', curtain]]) {
    $(id).addEventListener('change', () => { obj.visible = $(id).checked; redrawSurvey(); });
  }
  for (const id of ['show-features', 'show-outlines', 'show-edge-points']) $(id).addEventListener('change', drawOverlay);


  // ---- plan view --------------------------------------------------------------
  // The deck plans in the plan frame P (x along the lanes, y across; rows
  // of the plan images run from +y down): the surface mosaic, the GPR slice
  // over it when chosen, the picks, plates and lanes, the current frame's
  // camera centre. A click chooses the frame whose centre is nearest.
  const P = D.plans;
  const planCanvas = $('plan');
  const planImages = {};
  let planScale = 1;  // canvas pixels per metre
  function planToCanvas(x, y) { return [(x - P.extent_m.min_x) * planScale, (P.extent_m.max_y - y) * planScale]; }
  function canvasToPlan(u, v) { return [P.extent_m.min_x + u / planScale, P.extent_m.max_y - v / planScale]; }
  function frameOfPlanPoint(x, y) {
    let best = -1, bestD = Infinity;
    for (const [f, fx, fy] of P.frames) {
      const d = (fx - x) * (fx - x) + (fy - y) * (fy - y);
      if (d < bestD) { bestD = d; best = f; }
    }
    return best;
  }
  function drawPlan() {
    if (!P) return;
    const g = planCanvas.getContext('2d');
    g.clearRect(0, 0, planCanvas.width, planCanvas.height);
    const layer = (name, show) => {
      const im = planImages[name];
      if (show && im && im.complete && im.naturalWidth > 0) g.drawImage(im, 0, 0, planCanvas.width, planCanvas.height);
    };
    layer('surface', $('show-surface').checked);
    layer('gpr', $('show-gpr-slice').checked);
    const path = (flat, close) => {
      g.beginPath();
      for (let i = 0; i + 1 < flat.length; i += 2) {
        const [u, v] = planToCanvas(flat[i], flat[i + 1]);
        if (i === 0) g.moveTo(u, v); else g.lineTo(u, v);
      }
      if (close) g.closePath();
      g.stroke();
    };
    if ($('show-lanes').checked) {
      g.strokeStyle = 'rgba(0, 176, 255, 0.8)';
      g.lineWidth = 1.5;
      for (const lane of P.lanes) path(lane, false);
    }
    if ($('show-plates').checked) {
      g.strokeStyle = '#ffeb3b';
      g.lineWidth = 2;
      for (const poly of P.plates) path(poly, true);
    }
    if ($('show-picks').checked) {
      g.fillStyle = '#00e676';
      g.beginPath();
      for (let i = 0; i + 1 < P.picks.length; i += 2) {
        const [u, v] = planToCanvas(P.picks[i], P.picks[i + 1]);
        g.rect(u - 2, v - 2, 4, 4);
      }
      g.fill();
    }
    const here = P.frames.find(([f]) => f === state.frame);
    planCanvas.dataset.frameShown = here ? String(here[0]) : '';
    if (here) {
      const [u, v] = planToCanvas(here[1], here[2]);
      g.strokeStyle = '#e53935';
      g.lineWidth = 3;
      g.beginPath();
      g.arc(u, v, 8, 0, 2 * Math.PI);
      g.stroke();
    }
  }
  function sizePlan() {
    if (!P) return;
    const w = P.extent_m.max_x - P.extent_m.min_x, h = P.extent_m.max_y - P.extent_m.min_y;
    // The box's width, but never under 240 pixels high (a long deck scrolls).
    planScale = Math.max($('plan-box').clientWidth / w, 240 / h);
    planCanvas.width = Math.round(w * planScale);
    planCanvas.height = Math.round(h * planScale);
    drawPlan();
  }
  if (P) {
    $('plan-view').hidden = false;
    $('plan-label').textContent = (P.extent_m.max_x - P.extent_m.min_x).toFixed(1) + ' m x ' +
      (P.extent_m.max_y - P.extent_m.min_y).toFixed(1) + ' m, ' + P.lanes.length + ' lanes, ' +
      P.picks.length / 2 + ' rebar picks, top mat at ' + (100 * P.top_mat_depth_m).toFixed(1) + ' cm';
    if (!P.surface) { $('show-surface').checked = false; $('show-surface').disabled = true; $('show-gpr-slice').checked = true; }
    for (const [name, src] of [['surface', P.surface], ['gpr', P.gpr]]) {
      if (!src) continue;
      const im = new Image();
      im.onload = drawPlan;
      im.src = src;
      planImages[name] = im;
    }
    for (const id of ['show-surface', 'show-gpr-slice', 'show-picks', 'show-plates', 'show-lanes'])
      $(id).addEventListener('change', drawPlan);
    planCanvas.addEventListener('click', (ev) => {
      const r = planCanvas.getBoundingClientRect();
      const [x, y] = canvasToPlan((ev.clientX - r.left) * planCanvas.width / r.width,
                                  (ev.clientY - r.top) * planCanvas.height / r.height);
      planCanvas.dataset.clicked = x.toFixed(4) + ',' + y.toFixed(4);
      const f = frameOfPlanPoint(x, y);
      if (f >= 0) select(f);
    });
    window.addEventListener('resize', sizePlan);
  }

  // ---- metrics panel ----------------------------------------------------------------
  function num(v, digits) { return typeof v === 'number' && isFinite(v) ? v.toFixed(digits) : '-'; }
  function showMetrics() {
    const m = D.metrics;
    let html = '';
    if (D.status !== 'ok') {
      html += '<p class="failure">fusion failed' + (D.failed_stage ? ' in stage ' + esc(D.failed_stage) : '') +
              ': ' + esc(D.reason) + '</p>';
    }
    if (m) {
      if (m.status !== 'ok' && m.reason) html += '<p class="failure">evaluation: ' + esc(m.reason) + '</p>';
      html += '<table><tr><th>Table I</th><th>error (m)</th><th>error (%)</th></tr>' +
        '<tr><th>wheel encoder</th><td>' + num(m.e_wheel_m, 4) + '</td><td>' + num(m.e_wheel_pct, 3) + '</td></tr>' +
        '<tr><th>tri-sensor fusion</th><td>' + num(m.e_tri_m, 4) + '</td><td>' + num(m.e_tri_pct, 3) + '</td></tr>' +
        '<tr><th>d_gt (m)</th><td colspan="2">' + num(m.d_gt_m, 3) + '</td></tr></table>';
      if (m.e_tri_pct_by_stage) {
        html += '<table><tr><th>stage</th><th>e_tri (%)</th></tr>';
        for (const [k, v] of Object.entries(m.e_tri_pct_by_stage)) html += '<tr><th>' + esc(k) + '</th><td>' + num(v, 3) + '</td></tr>';
        html += '</table>';
      }
    }
    html += '<table><tr><th>fusion stage</th><th>wall (s)</th><th>figures</th></tr>';
    for (const [k, s] of Object.entries(D.stages)) {
      const figures = Object.entries(s).filter(([n]) => n !== 'wall_s').map(([n, v]) => esc(n) + ' ' + fmt(v)).join(', ');
      html += '<tr><th>' + esc(k) + '</th><td>' + num(s.wall_s, 2) + '</td><td style="text-align:left">' + figures + '</td></tr>';
    }
    html += '</table>';
    for (const w of D.warnings) html += '<p>warning: ' + esc(w) + '</p>';
    $('metrics-body').innerHTML = html;
  }
  function esc(s) { return String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' }[c])); }

  // ---- the shared state ---------------------------------------------------------------
  const sync = $('sync-state');
  function select(frame) {
    state.frame = Math.max(0, Math.min(frameCount - 1, frame));
    const scan = scanOf(state.frame);
    sync.dataset.frame = String(state.frame);
    sync.dataset.pose = String(poseOf(state.frame));
    sync.dataset.scan = scan === null ? '' : String(Math.round(scan));
    $('slider').value = String(state.frame);
    $('scan-label').textContent = scan === null ? '(frame not synchronised)' :
      'scan ' + Math.round(scan) + '  at ' + (scan / rg.scans_per_m).toFixed(3) + ' m of encoder';
    showCamera();
    drawRadargram();
    showWorld();
    drawPlan();
  }
  function play() {
    if (state.playing) return;
    state.playing = true;
    const tick = () => {
      if (!state.playing) return;
      if (state.frame >= frameCount - 1) { pause(); return; }
      select(state.frame + 1);
      state.timer = setTimeout(tick, 1000 / Math.max(1, D.camera.fps));
    };
    tick();
  }
  function pause() { state.playing = false; clearTimeout(state.timer); }
  $('prev').addEventListener('click', () => select(state.frame - 1));
  $('next').addEventListener('click', () => select(state.frame + 1));
  $('play').addEventListener('click', play);
  $('pause').addEventListener('click', pause);
  const slider = $('slider');
  slider.max = String(frameCount - 1);
  slider.addEventListener('input', () => select(Number(slider.value)));
  document.addEventListener('keydown', (ev) => {
    if (ev.target.tagName === 'INPUT' && ev.target.type !== 'checkbox') return;
    if (ev.key === 'ArrowRight') select(state.frame + 1);
    else if (ev.key === 'ArrowLeft') select(state.frame - 1);
    else if (ev.key === ' ') { state.playing ? pause() : play(); }
    else if (ev.key === 'Home') select(0);
    else if (ev.key === 'End') select(frameCount - 1);
    else return;
    ev.preventDefault();
  });

  $('title').textContent = 'trisense viewer: ' + D.run;
  const status = $('status');
  status.textContent = D.status === 'ok' ? 'fusion ok' : 'fusion failed: ' + D.reason;
  status.className = D.status === 'ok' ? 'ok' : 'failed';
  $('camera-missing').hidden = D.camera.images;
  img.hidden = !D.camera.images;
  if (!D.camera.images) $('camera-box').style.minHeight = '120px';
  showMetrics();
  resize();
  sizePlan();
  // Start at the first synchronised frame.
  let first = 0;
  while (first < frameCount - 1 && scanOf(first) === null) ++first;
  select(first);
  sync.dataset.readyMs = String(Math.round(performance.now()));  // since navigation began
  sync.dataset.ready = 'true';
})();
