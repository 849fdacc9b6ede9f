// Validates .glb files with the Khronos glTF validator; prints one line per file and exits
// non-zero when any file has an error. Usage: node scripts/check_glb.js FILE.glb [...]
const path = require('path');
const fs = require('fs');
const v = require(path.join(__dirname, '..', '.tools', 'node_modules', 'gltf-validator'));
(async () => {
  let failed = 0;
  for (const f of process.argv.slice(2)) {
    const r = await v.validateBytes(new Uint8Array(fs.readFileSync(f)));
    const i = r.issues;
    console.log(`${i.numErrors ? 'FAILED' : 'ok'} ${f}: ${i.numErrors} errors, ${i.numWarnings} warnings`);
    if (i.numErrors) { failed++; console.log(JSON.stringify(i.messages.slice(0, 5))); }
  }
  process.exit(failed ? 1 : 0);
})();
