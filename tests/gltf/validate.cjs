// SPDX-License-Identifier: GPL-3.0-or-later
// Runs the Khronos glTF-Validator on one .glb or .gltf (loading its .bin) and prints
// "errors N warnings N infos N" plus the messages. Exit code: 0 when there are no errors
// and no warnings, 1 otherwise, 2 when the file or the validator cannot be loaded.
// Usage: node validate.cjs VALIDATOR_DIR FILE
const fs = require('fs');
const path = require('path');
const [validatorDir, file] = process.argv.slice(2);
let validator;
try {
  validator = require(path.join(validatorDir, 'node_modules', 'gltf-validator'));
} catch (e) {
  console.log(`cannot load gltf-validator from ${validatorDir}: ${e.message}`);
  process.exit(2);
}
let bytes;
try {
  bytes = new Uint8Array(fs.readFileSync(file));
} catch (e) {
  console.log(`cannot read ${file}: ${e.message}`);
  process.exit(2);
}
validator.validateBytes(bytes, {
  uri: path.basename(file),
  maxIssues: 100,
  externalResourceFunction: (uri) => new Promise((resolve, reject) => {
    fs.readFile(path.join(path.dirname(file), decodeURIComponent(uri)), (err, data) => {
      if (err) reject(err.toString()); else resolve(new Uint8Array(data));
    });
  }),
}).then((report) => {
  const i = report.issues;
  console.log(`errors ${i.numErrors} warnings ${i.numWarnings} infos ${i.numInfos}`);
  for (const m of i.messages) console.log(`  ${m.severity} ${m.code} ${m.pointer || ''} ${m.message}`);
  process.exit(i.numErrors === 0 && i.numWarnings === 0 ? 0 : 1);
}, (error) => {
  console.log(`validation failed: ${error}`);
  process.exit(2);
});
