// SPDX-License-Identifier: BSD-3-Clause
// The 3-D view of a wsm export: scene.glb (glTF 2.0, y-up; its root node "wsm_world" turns wsm's
// z-up world into it) drawn with three.js, orbit controls, layers shown or hidden by the nodes'
// extras.layer, and a marker moving along the gripper's path "path:tcp".
//
// It draws only when something changed (the camera, a layer, the marker): on a CPU renderer a
// continuous loop would keep a core busy for nothing.
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

export const LAYERS = ['planes', 'objects', 'octree_occupied', 'octree_unknown', 'octree_empty', 'points',
  'grasps', 'path', 'robot'];

/** Background of the view, as the test reads it back from the screenshots. */
const BACKGROUND = '#20242c';

/** Colours for nodes that come without a material of their own (glTF's default material). */
const LAYER_COLOURS = {
  planes: 0x8da2bb, objects: 0xe8a33d, octree_occupied: 0xc8524a, octree_unknown: 0x8c86b8,
  octree_empty: 0x5cb85c, points: 0xdddddd, grasps: 0x3fc1ff, path: 0xffd23f, robot: 0xb8bcc4,
};

/** Seconds the marker takes along the whole path. */
const PATH_SECONDS = 6;

function layerMaterial(object, layer) {
  const colour = LAYER_COLOURS[layer] ?? 0xcccccc;
  if (object.isPoints) return new THREE.PointsMaterial({ color: colour, size: 2, sizeAttenuation: false });
  if (object.isLine) return new THREE.LineBasicMaterial({ color: colour });
  const translucent = layer === 'octree_unknown' || layer === 'octree_empty';
  return new THREE.MeshStandardMaterial({
    color: colour, metalness: 0, roughness: 0.8, side: layer === 'planes' ? THREE.DoubleSide : THREE.FrontSide,
    transparent: translucent, opacity: translucent ? 0.35 : 1, depthWrite: !translucent,
  });
}

/**
 * Whether a loaded object's glTF primitive has no material (three.js then gives it its default,
 * white and fully metallic). The loader's associations map objects to their node or primitive.
 */
function hasNoMaterial(o, parser) {
  const a = parser.associations.get(o);
  const json = parser.json;
  let primitive;
  if (a?.meshes !== undefined && a.primitives !== undefined) {
    primitive = json.meshes?.[a.meshes]?.primitives?.[a.primitives];
  } else if (a?.nodes !== undefined && json.nodes?.[a.nodes]?.mesh !== undefined) {
    primitive = json.meshes?.[json.nodes[a.nodes].mesh]?.primitives?.[0];
  }
  return primitive !== undefined && primitive.material === undefined;
}

/**
 * Materials as a viewer with no environment map can show them: nodes without a material get
 * their layer's colour; glTF's default metalness of 1 renders black under plain lights, so it is
 * lowered; glTF points are 1 px, too small to see.
 */
function adjustMaterials(root, parser) {
  root.traverse((o) => {
    if (!o.material) return;
    if (hasNoMaterial(o, parser) && !o.geometry?.getAttribute('color')) {
      o.material = layerMaterial(o, o.userData.wsmLayer);
      return;
    }
    // Unlit boxes read as flat blots: octree cells get a lit material of the same colour.
    if (o.isMesh && o.material.isMeshBasicMaterial && o.userData.wsmLayer?.startsWith('octree_')) {
      const m = o.material;
      o.material = new THREE.MeshStandardMaterial({
        color: m.color, opacity: m.opacity, transparent: m.transparent, depthWrite: m.depthWrite,
        side: m.side, metalness: 0, roughness: 0.9,
      });
      return;
    }
    const materials = Array.isArray(o.material) ? o.material : [o.material];
    for (const m of materials) {
      if (m.isMeshStandardMaterial && m.metalness > 0.5 && !m.metalnessMap) m.metalness = 0.1;
      if (m.isPointsMaterial && m.size <= 1) m.size = 2;
    }
  });
}

/** The layer of every node: its own extras.layer (userData.layer in three.js) or its parent's. */
function assignLayers(root) {
  const layers = Object.fromEntries(LAYERS.map((l) => [l, { present: false, nodes: 0, objects: [] }]));
  root.traverse((o) => {
    const own = typeof o.userData.layer === 'string' ? o.userData.layer : undefined;
    const layer = own ?? o.parent?.userData.wsmLayer;
    if (!layer) return;
    o.userData.wsmLayer = layer;
    if (own) {
      if (!layers[own]) layers[own] = { present: false, nodes: 0, objects: [] };
      layers[own].present = true;
      layers[own].nodes += 1;
      layers[own].objects.push(o);
    }
  });
  return layers;
}

/** The path's points in the scene's frame, with the cumulative length at each. */
function pathPoints(line) {
  const positions = line.geometry.getAttribute('position');
  if (!positions || positions.count < 2) return null;
  line.updateWorldMatrix(true, false);
  const points = [];
  const lengths = [0];
  for (let i = 0; i < positions.count; i++) {
    const p = new THREE.Vector3().fromBufferAttribute(positions, i).applyMatrix4(line.matrixWorld);
    if (i > 0) lengths.push(lengths[i - 1] + p.distanceTo(points[i - 1]));
    points.push(p);
  }
  return { points, lengths, total: lengths[lengths.length - 1] };
}

function pointAlong(path, t, out) {
  if (path.total <= 0) return out.copy(path.points[0]);
  const s = Math.min(Math.max(t, 0), 1) * path.total;
  let i = 1;
  while (i < path.lengths.length - 1 && path.lengths[i] < s) i++;
  const l0 = path.lengths[i - 1];
  const l1 = path.lengths[i];
  return out.lerpVectors(path.points[i - 1], path.points[i], l1 > l0 ? (s - l0) / (l1 - l0) : 0);
}

/**
 * Bounds to frame the view on: the table and what stands on it or reaches it (objects, grasps,
 * path, robot); else the obstacles (points, occupied cells); else the planes; else everything.
 * Not the unknown or empty cells: the octree's unobserved space reaches far beyond the table.
 */
function frameBounds(layers) {
  const nameOf = (o) => o.userData.name ?? o.name;
  const groups = [
    [...['objects', 'grasps', 'path', 'robot'].flatMap((l) => layers[l]?.objects ?? []),
      ...(layers.planes?.objects ?? []).filter((o) => nameOf(o) === 'plane:table')],
    ['points', 'octree_occupied'].flatMap((l) => layers[l]?.objects ?? []),
    layers.planes?.objects ?? [],
    Object.values(layers).flatMap((l) => l.objects),
  ];
  for (const objects of groups) {
    const box = new THREE.Box3();
    for (const o of objects) box.expandByObject(o, true);
    if (!box.isEmpty()) return box;
  }
  return new THREE.Box3();
}

/**
 * Loads opts.url into a three.js view in `container`. Resolves once the scene is loaded and its
 * first frame drawn; rejects with the loader's error.
 */
export async function createScene(container, opts = {}) {
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
  renderer.setSize(Math.max(container.clientWidth, 1), Math.max(container.clientHeight, 1));
  container.append(renderer.domElement);

  const scene = new THREE.Scene();
  scene.background = new THREE.Color(BACKGROUND);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x404850, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 1.8);
  sun.position.set(1, 2, 1.5);
  scene.add(sun);

  const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 100);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.enableDamping = false;

  let frames = 0;
  let pending = false;
  let playing = false;
  let lastTime = null;
  let progress = 0;
  const renderWaiters = [];
  const progressListeners = [];
  let path = null;
  let marker = null;

  const draw = (time) => {
    pending = false;
    if (playing && path) {
      if (lastTime !== null) progress = (progress + (time - lastTime) / 1000 / PATH_SECONDS) % 1;
      lastTime = time;
      pointAlong(path, progress, marker.position);
      for (const f of progressListeners) f(progress);
    } else {
      lastTime = null;
    }
    renderer.render(scene, camera);
    frames += 1;
    for (const resolve of renderWaiters.splice(0)) resolve(frames);
    if (playing && path) requestRender();
  };
  const requestRender = () => {
    if (pending) return;
    pending = true;
    requestAnimationFrame(draw);
  };
  controls.addEventListener('change', requestRender);

  const resize = () => {
    const w = Math.max(container.clientWidth, 1);
    const h = Math.max(container.clientHeight, 1);
    renderer.setSize(w, h);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    requestRender();
  };
  new ResizeObserver(resize).observe(container);

  const gltf = await new GLTFLoader().loadAsync(opts.url ?? 'scene.glb');
  const root = gltf.scene;
  scene.add(root);
  root.updateMatrixWorld(true);
  const layers = assignLayers(root);
  adjustMaterials(root, gltf.parser);

  const box = frameBounds(layers);
  const size = box.isEmpty() ? 1 : Math.max(box.getSize(new THREE.Vector3()).length(), 1e-3);
  const centre = box.isEmpty() ? new THREE.Vector3() : box.getCenter(new THREE.Vector3());

  // three.js strips ':' from node names; the glTF name stays in userData.name.
  const pathNode = layers.path.objects.flatMap((o) => {
    const found = [];
    o.traverse((c) => { if (c.isLine && !c.isLineSegments) found.push(c); });
    return (o.userData.name ?? o.name) === 'path:tcp' ? found : [];
  })[0];
  path = pathNode ? pathPoints(pathNode) : null;
  if (path) {
    marker = new THREE.Mesh(new THREE.SphereGeometry(size * 0.015, 20, 12),
      new THREE.MeshStandardMaterial({ color: 0xff5a1f, emissive: 0x802000, metalness: 0, roughness: 0.5 }));
    marker.name = 'path:marker';
    marker.userData.wsmLayer = 'path';
    pointAlong(path, 0, marker.position);
    scene.add(marker);
    layers.path.objects.push(marker);
    playing = true;
  }

  // A view from the front-right and above, as a robot's operator stands (y is up in glTF).
  camera.near = size / 500;
  camera.far = size * 50;
  camera.position.copy(centre).add(new THREE.Vector3(0.55, 0.55, 0.75).normalize().multiplyScalar(size * 1.6));
  controls.target.copy(centre);
  controls.update();
  resize();

  const api = {
    background: BACKGROUND,
    frames: () => frames,
    /** Resolves after the next frame is drawn. */
    afterRender: () => new Promise((resolve) => { renderWaiters.push(resolve); requestRender(); }),
    /** {name: {present, nodes}} for the nine layers (and any other the glb names). */
    layers: () => Object.fromEntries(Object.entries(layers).map(([k, v]) => [k, { present: v.present, nodes: v.nodes }])),
    /** Shows or hides a layer; false when the glb has no such layer. */
    setLayer: (name, on) => {
      const info = layers[name];
      if (!info || !info.present) return false;
      for (const o of info.objects) o.visible = Boolean(on);
      requestRender();
      return true;
    },
    hasPath: () => path !== null,
    playing: () => playing,
    setPlaying: (on) => {
      playing = Boolean(on) && path !== null;
      requestRender();
    },
    setProgress: (t) => {
      if (!path) return;
      progress = Math.min(Math.max(t, 0), 1);
      pointAlong(path, progress, marker.position);
      requestRender();
    },
    onProgress: (f) => { progressListeners.push(f); },
  };
  await api.afterRender();
  return api;
}
