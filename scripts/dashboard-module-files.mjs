// Prints the files a browser loads for the given ES modules of one npm package: each entry
// and everything it reaches through relative static imports (`from './x.js'`), as paths
// relative to the package. scripts/dashboard-assets.sh copies exactly these, so a package
// upgrade that splits a module into new files still ships them.
//
// Usage: node scripts/dashboard-module-files.mjs PACKAGE_DIR ENTRY...
import { readFileSync } from 'node:fs';
import { dirname, join, normalize } from 'node:path';

const RELATIVE_IMPORT = /(?:\bfrom\s*|\bimport\s*\(?\s*)['"](\.{1,2}\/[^'"]+)['"]/g;

const [packageDir, ...entries] = process.argv.slice(2);
const seen = new Set();
const pending = entries.map((entry) => normalize(entry));
while (pending.length) {
  const file = pending.pop();
  if (seen.has(file)) continue;
  seen.add(file);
  const source = readFileSync(join(packageDir, file), 'utf8');
  for (const [, target] of source.matchAll(RELATIVE_IMPORT)) {
    pending.push(normalize(join(dirname(file), target)));
  }
}
console.log([...seen].sort().join('\n'));
