// The Khronos glTF validator (npm: gltf-validator) on one .glb/.gltf: prints
// "errors N warnings M", then one line per error (code, JSON pointer, message).
// Exit 0 when it validated (whatever it found), 3 when the validator is not
// installed (tests/offline/test_gltf_copy.cpp then skips), 4 when it failed to run.
// The tests find it through NODE_PATH (scripts/setup-debian.sh installs it into
// build/npm: npm install --prefix build/npm gltf-validator).
'use strict';
const fs = require('fs');
let validator;
try {
  validator = require('gltf-validator');
} catch (e) {
  console.log('gltf-validator is not installed (npm install --prefix build/npm gltf-validator)');
  process.exit(3);
}
const bytes = new Uint8Array(fs.readFileSync(process.argv[2]));
validator.validateBytes(bytes, { maxIssues: 0 }).then((report) => {
  console.log('errors ' + report.issues.numErrors + ' warnings ' + report.issues.numWarnings);
  for (const m of report.issues.messages)
    if (m.severity === 0) console.log(m.code + ' ' + (m.pointer || '') + ' ' + m.message);
  process.exit(0);
}, (error) => {
  console.log('validation failed: ' + error);
  process.exit(4);
});
