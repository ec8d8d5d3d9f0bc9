// Runs the Khronos glTF Validator (npm package gltf-validator, installed next to this file
// by scripts/setup.sh) on one .glb/.gltf and prints its report as JSON on stdout.
// Exit status: 0 = no errors, 1 = the asset has errors, 2 = the validator could not run.
'use strict';
const fs = require('fs');
const path = require('path');

let validator;
try {
  validator = require(path.join(__dirname, 'node_modules', 'gltf-validator'));
} catch (e) {
  console.error('gltf-validator is not installed in ' + __dirname + ' (run scripts/setup.sh): ' + e.message);
  process.exit(2);
}
const file = process.argv[2];
if (!file) {
  console.error('usage: node validate_gltf.js FILE.glb');
  process.exit(2);
}
validator.validateBytes(new Uint8Array(fs.readFileSync(file)), { uri: path.basename(file), maxIssues: 100 })
  .then((report) => {
    console.log(JSON.stringify(report, null, 1));
    process.exit(report.issues.numErrors === 0 ? 0 : 1);
  }, (error) => {
    console.error('validator failed: ' + error);
    process.exit(2);
  });
