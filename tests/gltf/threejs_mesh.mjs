// SPDX-License-Identifier: GPL-3.0-or-later
// Loads a ballmesh glTF (float, quantized, Draco or meshopt) with three.js's GLTFLoader under
// Node, as a web engine would: EXT_meshopt_compression through three.js's own MeshoptDecoder,
// Draco through Google's draco3d (threejs_draco.mjs). Prints one JSON line of what three.js
// made of it, in world coordinates: triangles, distinct positions, whether every edge is
// shared by exactly two triangles of opposite direction, the signed volume and the bounds.
// Usage: node threejs_mesh.mjs NPM_PREFIX FILE. Exit code 0 when it loaded one mesh.
import fs from 'fs';
import path from 'path';
import { pathToFileURL } from 'url';
import { dracoAdapter } from './threejs_draco.mjs';

const [prefix, file] = process.argv.slice(2);
const load = (p) => import(pathToFileURL(path.join(prefix, 'node_modules', p)).href);
const THREE = await load('three/build/three.module.js');
const { GLTFLoader } = await load('three/examples/jsm/loaders/GLTFLoader.js');
const { MeshoptDecoder } = await load('three/examples/jsm/libs/meshopt_decoder.module.js');

const fail = (why) => { console.log(`three.js: FAILED: ${why}`); process.exit(1); };
const bytes = fs.readFileSync(file);
const loader = new GLTFLoader();
loader.setMeshoptDecoder(MeshoptDecoder);
if (bytes.includes('KHR_draco_mesh_compression')) {
  const draco3d = (await load('draco3d/draco3d.js')).default;
  loader.setDRACOLoader(dracoAdapter(THREE, await draco3d.createDecoderModule({})));
}
const dir = path.dirname(path.resolve(file));
const parse = (data) => new Promise((resolve, reject) => loader.parse(data, '', resolve, reject));
let data = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
if (!file.endsWith('.glb')) {
  // Inline the external buffers as data: URIs, which GLTFLoader decodes itself.
  const doc = JSON.parse(bytes.toString('utf8'));
  for (const b of doc.buffers || [])
    if (b.uri && !b.uri.startsWith('data:'))
      b.uri = 'data:application/octet-stream;base64,' + fs.readFileSync(path.join(dir, decodeURIComponent(b.uri))).toString('base64');
  data = JSON.stringify(doc);
  // GLTFLoader fetches data: URIs, and reports progress with the browser's ProgressEvent.
  globalThis.ProgressEvent ??= class extends Event {
    constructor(type, init = {}) { super(type); Object.assign(this, init); }
  };
}
const gltf = await parse(data).catch((e) => fail(e.message || e));

const meshes = [];
gltf.scene.traverse((o) => { if (o.isMesh) meshes.push(o); });
if (meshes.length !== 1) fail(`${meshes.length} meshes`);
gltf.scene.updateMatrixWorld(true);
const mesh = meshes[0];
const g = mesh.geometry;
const pos = g.attributes.position;
if (!pos || !g.index) fail('no indexed positions');
const v = new THREE.Vector3();
const world = [];
const ids = new Map();
const id = [];
for (let i = 0; i < pos.count; i++) {
  v.fromBufferAttribute(pos, i).applyMatrix4(mesh.matrixWorld);
  world.push(v.clone());
  const key = `${v.x},${v.y},${v.z}`;
  if (!ids.has(key)) ids.set(key, ids.size);
  id.push(ids.get(key));
}
const index = g.index.array;
const edges = new Map();
let volume = 0;
for (let t = 0; t < index.length; t += 3) {
  const [a, b, c] = [index[t], index[t + 1], index[t + 2]];
  volume += world[a].dot(new THREE.Vector3().crossVectors(world[b], world[c])) / 6;
  for (const [p, q] of [[a, b], [b, c], [c, a]]) {
    const k = `${id[p]} ${id[q]}`;
    edges.set(k, (edges.get(k) || 0) + 1);
  }
}
let closed = true;
for (const [k, n] of edges) {
  const [p, q] = k.split(' ');
  if (n !== 1 || edges.get(`${q} ${p}`) !== 1) { closed = false; break; }
}
const box = new THREE.Box3().setFromObject(mesh);
console.log(JSON.stringify({
  triangles: index.length / 3, positions: ids.size, closed, volume,
  normals: !!g.attributes.normal, min: box.min.toArray(), max: box.max.toArray(),
}));
