// SPDX-License-Identifier: GPL-3.0-or-later
// Draco primitives for three.js's GLTFLoader under Node: Google's draco3d decoder behind a
// small adapter in the shape GLTFLoader expects of a DRACOLoader (whose worker pool does not
// run in Node).
// decodeDracoFile(buffer, callback, attributeIDs, attributeTypes): attributeIDs maps three.js
// attribute names to the Draco unique ids the glTF extension gives, attributeTypes to typed
// array names.
export function dracoAdapter(THREE, decoderModule) {
  return {
    preload() { return this; },
    decodeDracoFile(buffer, callback, attributeIDs, attributeTypes, colorSpace, onError) {
      const draco = decoderModule;
      const decoder = new draco.Decoder();
      const mesh = new draco.Mesh();
      try {
        const array = new Int8Array(buffer);
        const status = decoder.DecodeArrayToMesh(array, array.byteLength, mesh);
        if (!status.ok() || mesh.ptr === 0) throw new Error('draco: ' + status.error_msg());
        const geometry = new THREE.BufferGeometry();
        const points = mesh.num_points();
        for (const name in attributeIDs) {
          const attribute = decoder.GetAttributeByUniqueId(mesh, attributeIDs[name]);
          const Type = globalThis[attributeTypes[name]];
          const n = attribute.num_components();
          const bytes = points * n * Type.BYTES_PER_ELEMENT;
          const dataType = { Float32Array: draco.DT_FLOAT32, Uint8Array: draco.DT_UINT8, Uint16Array: draco.DT_UINT16,
            Int8Array: draco.DT_INT8, Int16Array: draco.DT_INT16, Uint32Array: draco.DT_UINT32 }[attributeTypes[name]];
          const ptr = draco._malloc(bytes);
          decoder.GetAttributeDataArrayForAllPoints(mesh, attribute, dataType, bytes, ptr);
          const values = new Type(draco.HEAPF32.buffer, ptr, points * n).slice();
          draco._free(ptr);
          geometry.setAttribute(name, new THREE.BufferAttribute(values, n));
        }
        const faces = mesh.num_faces();
        const ptr = draco._malloc(faces * 12);
        decoder.GetTrianglesUInt32Array(mesh, faces * 12, ptr);
        geometry.setIndex(new THREE.BufferAttribute(new Uint32Array(draco.HEAPF32.buffer, ptr, faces * 3).slice(), 1));
        draco._free(ptr);
        callback(geometry);
      } catch (e) {
        onError(e);
      } finally {
        draco.destroy(mesh);
        draco.destroy(decoder);
      }
    },
  };
}

