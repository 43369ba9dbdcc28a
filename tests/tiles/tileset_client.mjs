// SPDX-License-Identifier: GPL-3.0-or-later
// Loads a 3D Tiles tileset the way a streaming viewer does: 3d-tiles-renderer's TilesRenderer
// for three.js, under Node (no Chromium here: the page's window is only its URL), fetching
// over HTTP from a server started here. The camera looks
// at the whole object from close enough that every tile is wanted; the script waits until
// the renderer has loaded them all, then checks what it drew:
//   - every tile with content was loaded and parsed (no load error),
//   - the triangles drawn add up to the count given (the joined mesh's),
//   - each tile's mesh, in the tileset's frame (after the renderer's Y-up to Z-up turn),
//     lies inside the tile's bounding box.
// Usage: node tileset_client.mjs NODE_MODULES TILESET_DIR EXPECTED_TRIANGLES
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [modules, folderArg, expectedText] = process.argv.slice(2);
const folder = path.resolve(folderArg);
const expected = Number(expectedText);
const load = (name) => import(pathToFileURL(path.join(modules, name)).href);
const THREE = await load('three/build/three.module.js');
const { TilesRenderer } = await load('3d-tiles-renderer/build/index.three.js');

const server = http.createServer((req, res) => {
  // Served under /set/, as a viewer's tilesets usually are (not at the server's root).
  const url = decodeURIComponent(req.url.split('?')[0]);
  const file = url.startsWith('/set/') ? path.join(folder, url.slice(5)) : '';
  if (!file.startsWith(folder + path.sep) || !fs.existsSync(file)) {
    res.writeHead(404);
    res.end();
    return;
  }
  res.writeHead(200, { 'Content-Type': file.endsWith('.json') ? 'application/json' : 'model/gltf-binary' });
  res.end(fs.readFileSync(file));
});
await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
const base = `http://127.0.0.1:${server.address().port}/set/`;

// The renderer resolves relative URLs against the page's: a page served from the same place.
// Its frame loop schedules the loads: a browser's frames, one every 16 ms.
globalThis.window ??= { location: { href: base }, devicePixelRatio: 1, addEventListener() {}, removeEventListener() {} };
globalThis.requestAnimationFrame ??= (f) => setTimeout(() => f(performance.now()), 16);
globalThis.cancelAnimationFrame ??= (id) => clearTimeout(id);

const tileset = JSON.parse(fs.readFileSync(path.join(folder, 'tileset.json'), 'utf8'));
const wanted = tileset.root.children.filter((c) => c.content).length;
const tiles = new TilesRenderer(base + 'tileset.json');
const errors = [];
tiles.addEventListener('load-error', (e) => errors.push(String(e.error && e.error.message || e.error)));
const loaded = new Map();  // uri -> scene
tiles.addEventListener('load-model', (e) => loaded.set(e.tile.content.uri, { scene: e.scene, tile: e.tile }));

const [cx, cy, cz, hx, , , , hy, , , , hz] = tileset.root.boundingVolume.box;
const camera = new THREE.PerspectiveCamera(60, 16 / 9, 0.01, 1e7);
const reach = 2 * Math.hypot(hx, hy, hz);
camera.position.set(cx + reach, cy + reach, cz + reach);
camera.lookAt(cx, cy, cz);
camera.updateMatrixWorld();
tiles.setCamera(camera);
tiles.setResolution(camera, 1920, 1080);
tiles.errorTarget = 1e-6;  // want every tile

const deadline = Date.now() + 60000;
while (loaded.size < wanted && errors.length === 0 && Date.now() < deadline) {
  camera.updateMatrixWorld();
  tiles.update();
  await new Promise((r) => setTimeout(r, 20));
}
server.close();
let failures = [...errors];
if (loaded.size !== wanted) failures.push(`loaded ${loaded.size} of ${wanted} tiles`);
let triangles = 0;
tiles.group.updateMatrixWorld(true);
for (const [uri, { scene, tile }] of loaded) {
  const box = new THREE.Box3();
  scene.updateMatrixWorld(true);
  scene.traverse((o) => {
    if (!o.isMesh) return;
    const g = o.geometry;
    triangles += (g.index ? g.index.count : g.attributes.position.count) / 3;
    box.expandByObject(o);
  });
  const [bx, by, bz, ax, , , , ay, , , , az] = tile.boundingVolume.box;
  const slack = 1e-5 * Math.hypot(ax, ay, az);
  const inside = box.min.x >= bx - ax - slack && box.max.x <= bx + ax + slack && box.min.y >= by - ay - slack &&
                 box.max.y <= by + ay + slack && box.min.z >= bz - az - slack && box.max.z <= bz + az + slack;
  if (!inside) failures.push(`${uri}: the mesh [${box.min.toArray()}]..[${box.max.toArray()}] leaves its box`);
}
if (triangles !== expected) failures.push(`drew ${triangles} triangles, the mesh has ${expected}`);
tiles.dispose();
console.log(JSON.stringify({ tiles: loaded.size, wanted, triangles, failures }));
process.exit(failures.length ? 1 : 0);
