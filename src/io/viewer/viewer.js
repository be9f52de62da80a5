// delfs viewer (viewer.html): draws the scene that write_html_viewer embedded in this page
// (the JSON element "delfs-scene", its shape in src/io/html_viewer.cpp) with three.js.
//
// - The surface is coloured by the estimate on a log scale, with the colours of
//   src/io/colour_map.h (the writer puts its table in the scene): thin is warm (red). Each
//   vertex carries its place t on the scale; WebGL blends t linearly across a triangle and
//   looks the colour up in a texture of the map, so that every pixel has a colour of the
//   map (blending the vertices' colours would give purples between red and blue). Vertices
//   without a positive finite value are grey.
// - 3D: orbit (left drag), zoom (wheel), pan (right drag); 2D: top view, pan and zoom only.
// - The value under the pointer is the barycentric blend of the triangle's vertex values.
// - Toggles for the subsegments, the face mesh (triangle edges) and the thin spots; a click
//   on a spot in the list centres the view on it.
(function () {
  "use strict";
  const startTime = performance.now();
  const root = document.documentElement;

  // --- the scene ---------------------------------------------------------------------

  const scene = JSON.parse(document.getElementById("delfs-scene").textContent);

  /// The bytes of a base64 text, as an ArrayBuffer (little-endian arrays, as written).
  function decodeBase64(text) {
    const binary = atob(text);
    const bytes = new Uint8Array(binary.length);
    for (let i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
    return bytes.buffer;
  }
  // Coordinates are stored as float32 of (p - centre) / scale (scale a power of two, so the
  // page draws numbers near 1 and recovers model units exactly as local * scale + centre);
  // values as float32 of value / value_scale (a power of two too).
  const positions = new Float32Array(decodeBase64(scene.positions));
  const values = new Float32Array(decodeBase64(scene.values));
  const triangles = new Uint32Array(decodeBase64(scene.triangles));
  const triangleFaces = new Int32Array(decodeBase64(scene.triangle_faces));
  const edges = new Uint32Array(decodeBase64(scene.edges));
  const lonePoints = new Uint32Array(decodeBase64(scene.lone_points));
  const is3d = scene.dimension === 3;
  const vertexCount = positions.length / 3;
  const triangleCount = triangles.length / 3;

  function valueAt(vertex) {
    return values[vertex] * scene.value_scale;
  }
  function hasValue(v) {
    return v > 0 && Number.isFinite(v);
  }
  /// A point of the model (model units) in the page's local coordinates.
  function toLocal(p) {
    return new THREE.Vector3((p[0] - scene.centre[0]) / scene.scale,
                             (p[1] - scene.centre[1]) / scene.scale,
                             (p[2] - scene.centre[2]) / scene.scale);
  }
  function toModel(v) {
    return [v.x * scene.scale + scene.centre[0], v.y * scene.scale + scene.centre[1],
            v.z * scene.scale + scene.centre[2]];
  }

  // --- colours: colour_map.h's thin_colour and log_scale_position, the same rules ----------

  const table = scene.colours;
  function thinColour(t) {
    if (!(t > 0)) return table[0];
    if (t >= 1) return table[table.length - 1];
    const x = t * (table.length - 1);
    const i = Math.floor(x);
    const f = x - i;
    return [0, 1, 2].map((k) => Math.round(table[i][k] * (1 - f) + table[i + 1][k] * f));
  }
  function logScalePosition(value, lo, hi) {
    if (!(hi > lo)) return 0;
    return Math.min(1, Math.max(0, Math.log(value / lo) / Math.log(hi / lo)));
  }
  const range = scene.value_range;  // [lo, hi] over the drawn vertices, or null
  /// The colour map as a texture: row 0 holds thin_colour(i / 256) at texel i (257 texels,
  /// so that t = k / 8, the map's control colours, fall on texel centres), row 1 the grey of
  /// the vertices without a value. A vertex is at (t, row 0) or (0, row 1), so a triangle
  /// between a vertex with a value and one without blends towards grey.
  const kTexels = 257;
  function colourMapTexture() {
    const texels = new Uint8Array(4 * kTexels * 2);
    for (let i = 0; i < kTexels; ++i) {
      const c = thinColour(i / (kTexels - 1));
      texels.set([c[0], c[1], c[2], 255], 4 * i);
      const g = scene.no_value_colour;
      texels.set([g[0], g[1], g[2], 255], 4 * (kTexels + i));
    }
    const texture = new THREE.DataTexture(texels, kTexels, 2, THREE.RGBAFormat);
    texture.magFilter = THREE.LinearFilter;
    texture.minFilter = THREE.LinearFilter;
    texture.generateMipmaps = false;
    texture.needsUpdate = true;
    return texture;
  }
  /// The texture coordinates of a vertex valued `value`.
  function scalePlace(value, uv, k) {
    if (range && hasValue(value)) {
      const t = logScalePosition(value, range[0], range[1]);
      uv[k] = (0.5 + t * (kTexels - 1)) / kTexels;
      uv[k + 1] = 0.25;
    } else {
      uv[k] = 0.5 / kTexels;
      uv[k + 1] = 0.75;
    }
  }

  /// Numbers as people read them: three significant digits, no trailing zeros.
  function formatNumber(v, digits) {
    if (!Number.isFinite(v)) return String(v);
    return String(Number(v.toPrecision(digits || 3)));
  }

  /// A coordinate to a ten-thousandth of the model's size (a part far from the origin
  /// keeps its digits after the point).
  function formatCoordinate(x) {
    const size = radius * scene.scale;
    const decimals = Math.max(0, Math.min(20, -Math.floor(Math.log10(size * 1e-4))));
    return String(Number(x.toFixed(decimals)));
  }

  // --- the page around the drawing -----------------------------------------------------

  document.getElementById("title").textContent = scene.title;
  const countText = (n, what) => n.toLocaleString("en-US") + " " + what + (n === 1 ? "" : "s");
  document.getElementById("summary").textContent =
      (is3d ? "3D: " : "2D: ") + countText(triangleCount, "triangle") + ", " +
      countText(vertexCount, "vertex").replace("vertexs", "vertices") + ", " +
      countText(edges.length / 2, "subsegment") + ".";
  document.getElementById("legend-name").textContent = scene.value_name + " (model units)";
  document.getElementById("help").textContent = is3d
      ? "Drag to rotate, wheel to zoom, right-drag (or shift-drag) to pan. " +
        "Point at the surface to read the value."
      : "Drag to pan, wheel to zoom. Point at the domain to read the value.";

  /// The colour bar: thick (blue) at the top, thin (red) at the bottom, log scale, ticks at
  /// 1, 2 and 5 times a power of ten (or the two ends when the range holds fewer than two).
  function drawColourBar() {
    const canvas = document.getElementById("bar");
    const ticks = document.getElementById("ticks");
    if (!range) {
      const bar = document.getElementById("colour-bar");
      bar.textContent = "no vertex has an estimate";
      bar.style.height = "auto";
      return;
    }
    const [lo, hi] = range;
    const context = canvas.getContext("2d");
    const rows = canvas.height;
    for (let row = 0; row < rows; ++row) {
      // One value only (lo == hi): every vertex has the thin end's colour, so has the bar.
      const c = hi > lo ? thinColour(1 - row / (rows - 1)) : thinColour(0);
      context.fillStyle = "rgb(" + c[0] + "," + c[1] + "," + c[2] + ")";
      context.fillRect(0, row, canvas.width, 1);
    }
    let marks = [];
    if (hi > lo) {
      for (const step of [[1, 2, 5], [1]]) {
        marks = [];
        for (let k = Math.floor(Math.log10(lo)) - 1; k <= Math.ceil(Math.log10(hi)) + 1; ++k) {
          for (const m of step) {
            const v = m * Math.pow(10, k);
            if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) marks.push(v);
          }
        }
        if (marks.length <= 8) break;
      }
      if (marks.length < 2) marks = [lo, hi];
    } else {
      marks = [lo];
    }
    for (const v of marks) {
      const t = logScalePosition(v, lo, hi);
      const tick = document.createElement("div");
      tick.className = "tick";
      tick.style.top = ((1 - t) * (rows - 1)) + "px";
      const label = document.createElement("span");
      label.textContent = formatNumber(v);
      tick.appendChild(label);
      ticks.appendChild(tick);
    }
    for (const [name, top] of hi > lo ? [["thick", 0], ["thin", rows - 16]] : [["thin", rows - 16]]) {
      const end = document.createElement("div");
      end.className = "end-name";
      end.style.top = top + "px";
      end.textContent = name === "thin" ? "\u2190 thin (" + formatNumber(lo) + ")"
                                        : "\u2190 thick (" + formatNumber(hi) + ")";
      ticks.appendChild(end);
    }
  }
  drawColourBar();

  // --- the drawing -----------------------------------------------------------------------

  const view = document.getElementById("view");
  const renderer = new THREE.WebGLRenderer({antialias: true});
  if (!renderer.getContext()) throw new Error("this browser cannot draw WebGL");
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0xffffff, 1);
  view.insertBefore(renderer.domElement, view.firstChild);

  const world = new THREE.Scene();

  // The model's box, in local coordinates (every vertex: triangles, edges and lone points).
  const box = new THREE.Box3();
  const corner = new THREE.Vector3();
  for (let v = 0; v < vertexCount; ++v) {
    corner.set(positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]);
    if (Number.isFinite(corner.x) && Number.isFinite(corner.y) && Number.isFinite(corner.z)) {
      box.expandByPoint(corner);
    }
  }
  if (box.isEmpty()) box.set(new THREE.Vector3(-1, -1, -1), new THREE.Vector3(1, 1, 1));
  const centre = box.getCenter(new THREE.Vector3());
  const radius = Math.max(box.getSize(new THREE.Vector3()).length() / 2, 1e-6);

  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute("position", new THREE.BufferAttribute(positions, 3));
  const uv = new Float32Array(2 * vertexCount);
  for (let v = 0; v < vertexCount; ++v) scalePlace(valueAt(v), uv, 2 * v);
  geometry.setAttribute("uv", new THREE.BufferAttribute(uv, 2));
  geometry.setIndex(new THREE.BufferAttribute(triangles, 1));

  // The surface, pushed back in depth a little so that the lines on it are drawn on top.
  // Both sides are drawn. 3D: flat shading, lit from the camera (a face turned to the viewer
  // shows nearly its colour); 2D: unlit, the colours as they are.
  const surfaceOptions = {
    map: colourMapTexture(),
    side: THREE.DoubleSide,
    polygonOffset: true,
    polygonOffsetFactor: 1,
    polygonOffsetUnits: 1,
  };
  const surfaceMaterial = is3d
      ? new THREE.MeshPhongMaterial(Object.assign({flatShading: true, specular: 0x000000,
                                                   shininess: 0}, surfaceOptions))
      : new THREE.MeshBasicMaterial(surfaceOptions);
  const surface = new THREE.Mesh(geometry, surfaceMaterial);
  if (triangleCount > 0) world.add(surface);

  // The face mesh: every triangle's edges (three.js's wireframe index over the same buffer).
  const meshLines = new THREE.Mesh(geometry, new THREE.MeshBasicMaterial(
      {color: 0x303030, wireframe: true, transparent: true, opacity: 0.35}));
  meshLines.visible = false;
  if (triangleCount > 0) world.add(meshLines);

  // The subsegments, black, and the lone points as dots.
  const edgeGeometry = new THREE.BufferGeometry();
  edgeGeometry.setAttribute("position", geometry.getAttribute("position"));
  edgeGeometry.setIndex(new THREE.BufferAttribute(edges, 1));
  const edgeLines = new THREE.LineSegments(edgeGeometry, new THREE.LineBasicMaterial({color: 0x000000}));
  if (edges.length > 0) world.add(edgeLines);
  if (lonePoints.length > 0) {
    const pointGeometry = new THREE.BufferGeometry();
    pointGeometry.setAttribute("position", geometry.getAttribute("position"));
    pointGeometry.setIndex(new THREE.BufferAttribute(lonePoints, 1));
    world.add(new THREE.Points(pointGeometry,
                               new THREE.PointsMaterial({color: 0x000000, size: 5, sizeAttenuation: false})));
  }

  // --- camera and controls ---------------------------------------------------------------

  let camera;
  if (is3d) {
    camera = new THREE.PerspectiveCamera(30, 1, radius * 1e-3, radius * 100);
    camera.up.set(0, 0, 1);  // z up, as CAD parts are drawn
    const light = new THREE.DirectionalLight(0xffffff, 0.45);
    light.position.set(-0.25, 0.35, 1);  // from behind the viewer, a little up and left
    camera.add(light);
    camera.add(light.target);  // the target at the camera's origin: the light turns with it
    world.add(new THREE.AmbientLight(0xffffff, 0.55));
  } else {
    camera = new THREE.OrthographicCamera(-1, 1, 1, -1, -radius * 10, radius * 10);
  }
  world.add(camera);

  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.screenSpacePanning = true;
  controls.enableKeys = false;
  if (!is3d) {
    controls.enableRotate = false;
    controls.mouseButtons = {LEFT: THREE.MOUSE.PAN, MIDDLE: THREE.MOUSE.DOLLY, RIGHT: THREE.MOUSE.PAN};
    controls.touches = {ONE: THREE.TOUCH.PAN, TWO: THREE.TOUCH.DOLLY_PAN};
  }

  const raycaster = new THREE.Raycaster();

  /// Whether `point` (local) is seen from far away along `direction`: nothing of the surface
  /// in the way (the ray starts a little off the point, which lies on the surface).
  function seenFrom(point, direction) {
    const offset = radius * 1e-4;
    raycaster.set(point.clone().addScaledVector(direction, offset), direction);
    raycaster.near = offset;
    raycaster.far = Infinity;
    return raycaster.intersectObject(surface).length === 0;
  }

  /// The direction the 3D view looks from at first: the usual view from the front right
  /// above, or among the 26 directions of a cube's faces, edges and corners the nearest to
  /// it from which spot 1 is seen (none: the usual one).
  function initialDirection() {
    const usual = new THREE.Vector3(1, -1.4, 0.9).normalize();
    if (!scene.spots.length || triangleCount === 0) return usual;
    const spot = toLocal(scene.spots[0].location);
    const candidates = [];
    for (let i = -1; i <= 1; ++i) {
      for (let j = -1; j <= 1; ++j) {
        for (let k = -1; k <= 1; ++k) {
          if (i || j || k) candidates.push(new THREE.Vector3(i, j, k).normalize());
        }
      }
    }
    candidates.sort((a, b) => b.dot(usual) - a.dot(usual));
    candidates.unshift(usual);
    // Each test is a ray against every triangle: on large scenes try the first few only.
    const tries = triangleCount > 500000 ? 4 : candidates.length;
    for (let n = 0; n < tries; ++n) {
      if (seenFrom(spot, candidates[n])) return candidates[n];
    }
    return usual;
  }

  function resize() {
    const width = Math.max(view.clientWidth, 1);
    const height = Math.max(view.clientHeight, 1);
    renderer.setSize(width, height);
    if (is3d) {
      camera.aspect = width / height;
    } else {
      camera.left = -width / 2;
      camera.right = width / 2;
      camera.top = height / 2;
      camera.bottom = -height / 2;
    }
    camera.updateProjectionMatrix();
  }

  /// Looks at `target` (local) so that a ball of `size` around it fills the view; 3D from
  /// `direction` (default: the current one).
  function lookAt(target, size, direction) {
    if (is3d) {
      const from = direction || camera.position.clone().sub(controls.target).normalize();
      const fov = THREE.Math.degToRad(camera.fov) / 2;
      const fit = Math.min(fov, Math.atan(Math.tan(fov) * camera.aspect));
      const distance = 1.1 * size / Math.sin(fit);
      controls.target.copy(target);
      camera.position.copy(target).addScaledVector(from, distance);
    } else {
      controls.target.copy(target);
      camera.position.set(target.x, target.y, radius * 2);
      const width = camera.right - camera.left;
      const height = camera.top - camera.bottom;
      camera.zoom = Math.min(width, height) / (2.2 * size);
      camera.updateProjectionMatrix();
    }
    controls.update();
  }

  /// Keeps the near and far planes around what is seen, so that zooming in on a spot does
  /// not cut it off and the depth buffer keeps its precision.
  function updateClipping() {
    if (!is3d) return;
    const distance = camera.position.distanceTo(controls.target);
    camera.near = Math.max(distance * 1e-3, radius * 1e-7);
    camera.far = distance + radius * 4;
    camera.updateProjectionMatrix();
  }

  // --- thin spots: labels on the drawing and the list beside it ------------------------------

  const labels = document.getElementById("labels");
  const spotMarks = scene.spots.map((spot) => {
    const element = document.createElement("div");
    element.className = "spot-label";
    element.style.zIndex = String(1000 - spot.rank);  // spot 1 over the others
    const number = document.createElement("span");
    number.textContent = String(spot.rank);
    element.appendChild(number);
    labels.appendChild(element);
    return {spot: spot, local: toLocal(spot.location), element: element};
  });
  const spotList = document.getElementById("spot-list");
  if (!scene.spots.length) document.getElementById("spots").hidden = true;
  /// Centres the view on a spot, showing a region some times its width (or its extent)
  /// around it.
  function centreOn(mark) {
    const lo = toLocal(mark.spot.extent_lo);
    const hi = toLocal(mark.spot.extent_hi);
    const extent = Number.isFinite(lo.distanceTo(hi)) ? lo.distanceTo(hi) : 0;
    const size = Math.min(radius, Math.max(extent, 8 * mark.spot.width / scene.scale, radius * 0.02));
    lookAt(mark.local, size);
    render();
  }
  for (const mark of spotMarks) {
    const item = document.createElement("li");
    item.value = mark.spot.rank;
    item.textContent = mark.spot.sentence;
    item.title = "Centre the view on spot " + mark.spot.rank;
    item.addEventListener("click", () => centreOn(mark));
    spotList.appendChild(item);
  }

  const projected = new THREE.Vector3();
  function placeLabels() {
    const show = document.getElementById("show-spots").checked;
    const width = view.clientWidth;
    const height = view.clientHeight;
    for (const mark of spotMarks) {
      projected.copy(mark.local).project(camera);
      const inside = show && projected.z > -1 && projected.z < 1 &&
                     Math.abs(projected.x) <= 1 && Math.abs(projected.y) <= 1;
      mark.element.style.display = inside ? "" : "none";
      if (inside) {
        mark.element.style.left = ((projected.x + 1) / 2 * width) + "px";
        mark.element.style.top = ((1 - projected.y) / 2 * height) + "px";
      }
    }
  }

  // --- drawing on demand -------------------------------------------------------------------

  function render() {
    updateClipping();
    renderer.render(world, camera);
    placeLabels();
  }
  let renderPending = false;
  function requestRender() {
    if (renderPending) return;
    renderPending = true;
    requestAnimationFrame(() => {
      renderPending = false;
      render();
    });
  }
  controls.addEventListener("change", requestRender);
  window.addEventListener("resize", () => {
    resize();
    requestRender();
  });

  for (const [id, object] of [["show-edges", edgeLines], ["show-mesh", meshLines]]) {
    const box = document.getElementById(id);
    object.visible = box.checked;
    box.addEventListener("change", () => {
      object.visible = box.checked;
      requestRender();
    });
  }
  document.getElementById("show-spots").addEventListener("change", requestRender);

  // --- the value under the pointer -----------------------------------------------------------

  const readout = document.getElementById("readout");
  const pointer = new THREE.Vector2();
  let pointerPending = false;
  let buttonsDown = false;
  const triangle = new THREE.Triangle();
  const barycentric = new THREE.Vector3();

  /// "estimated lfs 0.012 at (x, y, z), face 12" for the triangle under the pointer: the
  /// value is the blend of its vertex values by the point's barycentric coordinates.
  function readValue() {
    pointerPending = false;
    if (triangleCount === 0) return;
    raycaster.setFromCamera(pointer, camera);
    raycaster.near = 0;
    raycaster.far = Infinity;
    const hits = raycaster.intersectObject(surface);
    if (!hits.length) {
      readout.textContent = "";
      return;
    }
    const hit = hits[0];
    const t = hit.faceIndex;
    const corners = [triangles[3 * t], triangles[3 * t + 1], triangles[3 * t + 2]];
    const vertex = (v) => new THREE.Vector3(positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]);
    triangle.set(vertex(corners[0]), vertex(corners[1]), vertex(corners[2]));
    triangle.getBarycoord(hit.point, barycentric);
    const weights = [barycentric.x, barycentric.y, barycentric.z];
    let value = 0;
    for (let k = 0; k < 3; ++k) value += weights[k] * valueAt(corners[k]);
    const at = toModel(hit.point).slice(0, is3d ? 3 : 2).map(formatCoordinate);
    let text = (corners.every((v) => hasValue(valueAt(v)))
                    ? scene.value_name + " " + formatNumber(value)
                    : "no estimate") + " at (" + at.join(", ") + ")";
    if (is3d && t < triangleFaces.length) text += ", face " + triangleFaces[t];
    readout.textContent = text;
  }
  renderer.domElement.addEventListener("pointerdown", () => { buttonsDown = true; });
  window.addEventListener("pointerup", () => { buttonsDown = false; });
  renderer.domElement.addEventListener("pointermove", (event) => {
    if (buttonsDown) return;
    const rect = renderer.domElement.getBoundingClientRect();
    pointer.set((event.clientX - rect.left) / rect.width * 2 - 1,
                -((event.clientY - rect.top) / rect.height) * 2 + 1);
    if (!pointerPending) {
      pointerPending = true;
      requestAnimationFrame(readValue);
    }
  });
  renderer.domElement.addEventListener("pointerleave", () => { readout.textContent = ""; });

  // --- first picture -----------------------------------------------------------------------

  resize();
  if (is3d) {
    lookAt(centre, radius, initialDirection());
  } else {
    lookAt(centre, radius);
  }
  render();
  if (triangleCount === 0 && edges.length === 0 && lonePoints.length === 0) {
    readout.textContent = "This scene is empty: nothing to draw.";
  }
  // The address may say what to show, so that a link can point at a spot (and the headless
  // test can check the list and the readout): "#spot=N" centres the view on spot N as a
  // click on it in the list does; "pointer=X,Y" (fractions of the drawing's width and
  // height) reads the value there as if the pointer were on it. E.g. "NAME.html#spot=1".
  const spotAt = /spot=([0-9]+)/.exec(window.location.hash);
  const spotMark = spotAt && spotMarks.find((mark) => mark.spot.rank === Number(spotAt[1]));
  if (spotMark) centreOn(spotMark);
  const pointerAt = /pointer=([0-9.]+),([0-9.]+)/.exec(window.location.hash);
  let readTime = 0;
  if (pointerAt) {
    pointer.set(2 * Number(pointerAt[1]) - 1, 1 - 2 * Number(pointerAt[2]));
    const readStart = performance.now();
    readValue();
    readTime = performance.now() - readStart;
  }
  if (root.getAttribute("data-delfs-viewer") !== "error") {
    root.setAttribute("data-delfs-viewer", "ready");
  }
  console.log("delfs-viewer: ready: " + triangleCount + " triangles, " + vertexCount +
              " vertices; the script started " + Math.round(startTime) + " ms after the page began to load" +
              " and drew the first picture " + Math.round(performance.now() - startTime) + " ms later" +
              (pointerAt ? " (the value under the pointer read in " + Math.round(readTime) + " ms)" : ""));
})();
