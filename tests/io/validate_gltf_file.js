// Validates one .glb/.gltf with the Khronos glTF-Validator (node module in tests/validator/node_modules).
// Prints one JSON line: {"numErrors":N,"numWarnings":N,"errors":["code pointer message", ...]}.
const fs = require('fs');
const path = require('path');
const validator = require(path.join(__dirname, '..', 'validator', 'node_modules', 'gltf-validator'));
const file = process.argv[2];
const bytes = new Uint8Array(fs.readFileSync(file));
validator.validateBytes(bytes, {
  uri: path.basename(file),
  maxIssues: 200,
  externalResourceFunction: (uri) => Promise.resolve(new Uint8Array(fs.readFileSync(path.join(path.dirname(file), decodeURIComponent(uri))))),
}).then((report) => {
  const errors = report.issues.messages.filter((m) => m.severity === 0).map((m) => `${m.code} ${m.pointer || ''} ${m.message}`);
  console.log(JSON.stringify({numErrors: report.issues.numErrors, numWarnings: report.issues.numWarnings, errors}));
}, (err) => { console.log(JSON.stringify({numErrors: -1, errors: [String(err)]})); process.exit(2); });
