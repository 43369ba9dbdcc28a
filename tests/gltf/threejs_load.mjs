// SPDX-License-Identifier: GPL-3.0-or-later
// Loads a skinned glTF with three.js's GLTFLoader under Node, as a web engine would, and
// prints what it made: a SkinnedMesh with its skeleton and animations, and how far the
// animation moves the skinned vertices (three.js's own skinning, getVertexPosition).
// Draco primitives are decoded with Google's draco3d decoder (threejs_draco.mjs), meshopt
// views with three.js's MeshoptDecoder.
// Usage: node threejs_load.mjs NPM_PREFIX FILE. Exit code 0 when the checks hold.
import fs from 'fs';
import path from 'path';
import { pathToFileURL } from 'url';
import { dracoAdapter } from './threejs_draco.mjs';

const [prefix, file] = process.argv.slice(2);
const load = (p) => import(pathToFileURL(path.join(prefix, 'node_modules', p)).href);
const THREE = await load('three/build/three.module.js');
const { GLTFLoader } = await load('three/examples/jsm/loaders/GLTFLoader.js');
const draco3d = (await load('draco3d/draco3d.js')).default;
const { MeshoptDecoder } = await load('three/examples/jsm/libs/meshopt_decoder.module.js');

const fail = (why) => { console.log(`three.js: FAILED: ${why}`); process.exit(1); };
const bytes = fs.readFileSync(file);
const loader = new GLTFLoader();
loader.setMeshoptDecoder(MeshoptDecoder);
if (bytes.includes('KHR_draco_mesh_compression')) loader.setDRACOLoader(dracoAdapter(THREE, await draco3d.createDecoderModule({})));
const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
const gltf = await new Promise((resolve, reject) => loader.parse(buffer, '', resolve, reject)).catch((e) => fail(e.message || e));

const skinned = [];
gltf.scene.traverse((o) => { if (o.isSkinnedMesh) skinned.push(o); });
if (skinned.length !== 1) fail(`${skinned.length} SkinnedMesh objects`);
const mesh = skinned[0];
const geometry = mesh.geometry;
for (const a of ['position', 'skinIndex', 'skinWeight'])
  if (!geometry.attributes[a]) fail(`no ${a} attribute`);
if (!gltf.animations.length) fail('no animations');

// Rest pose, then the middle of the first animation: three.js skins the vertices itself.
gltf.scene.updateMatrixWorld(true);
const n = geometry.attributes.position.count;
const rest = [];
const v = new THREE.Vector3();
for (let i = 0; i < n; i++) rest.push(mesh.getVertexPosition(i, v).clone());
const clip = gltf.animations[0];
const mixer = new THREE.AnimationMixer(gltf.scene);
mixer.clipAction(clip).play();
mixer.setTime(clip.duration / 2);
gltf.scene.updateMatrixWorld(true);
mesh.skeleton.update();
let moved = 0;
for (let i = 0; i < n; i++) moved = Math.max(moved, mesh.getVertexPosition(i, v).distanceTo(rest[i]));
console.log(`three.js: SkinnedMesh with ${mesh.skeleton.bones.length} bones, ${n} vertices, ` +
  `${gltf.animations.length} animation(s) ('${clip.name}', ${clip.tracks.length} tracks, ${clip.duration.toFixed(3)} s); ` +
  `at ${(clip.duration / 2).toFixed(3)} s vertices moved up to ${moved.toFixed(4)}`);
if (!(moved > 0)) fail('the animation does not move the skinned mesh');
