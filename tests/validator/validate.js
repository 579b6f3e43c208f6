// Runs the Khronos glTF-Validator on one file: prints the issue counts and the errors, exits 1 on errors.
//   node validate.js FILE.glb
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

const file = process.argv[2];
const bytes = new Uint8Array(fs.readFileSync(file));
const readExternal = (uri) => Promise.resolve(new Uint8Array(fs.readFileSync(path.join(path.dirname(file), decodeURIComponent(uri)))));
validator.validateBytes(bytes, {uri: path.basename(file), maxIssues: 50, externalResourceFunction: readExternal}).then((report) => {
  const i = report.issues;
  console.log(`${file}: numErrors=${i.numErrors} numWarnings=${i.numWarnings} numInfos=${i.numInfos} numHints=${i.numHints}`);
  for (const m of i.messages) if (m.severity <= 1) console.log(`  [${m.severity}] ${m.code} ${m.pointer || ''}: ${m.message}`);
  process.exit(i.numErrors > 0 ? 1 : 0);
}, (error) => { console.error(`${file}: ${error}`); process.exit(2); });
