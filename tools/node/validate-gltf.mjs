// Runs the Khronos glTF-Validator on each file given and prints one line per
// file: "<path>: <errors> errors, <warnings> warnings, <infos> infos,
// <a> animations" (the validator's own count), then every error and
// warning. Exit 1 when any file has an error or a warning.
// A 100 000-bird export needs about 5 GB of heap: run node with
// --max-old-space-size=8192 (its default stops at 4 GB).
import { readFile } from 'node:fs/promises';
import { dirname, join } from 'node:path';
import validator from 'gltf-validator';

let bad = 0;
for (const path of process.argv.slice(2)) {
  const data = new Uint8Array(await readFile(path));
  const report = await validator.validateBytes(data, {
    uri: path,
    maxIssues: 0,
    externalResourceFunction: (uri) =>
      readFile(join(dirname(path), decodeURIComponent(uri))).then((b) => new Uint8Array(b)),
  });
  const i = report.issues;
  const info = report.info ?? {};
  console.log(
    `${path}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ` +
      `${info.animationCount ?? 0} animations`,
  );
  for (const m of i.messages)
    if (m.severity <= 1) console.log(`  ${m.severity === 0 ? 'error' : 'warning'} ${m.code} ${m.pointer ?? ''}: ${m.message}`);
  if (i.numErrors > 0 || i.numWarnings > 0) bad = 1;
}
process.exit(bad);
