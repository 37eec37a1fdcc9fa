// Copies the browser builds of the npm dependencies into web/vendor/ (git-ignored),
// so `scole serve --web web/` serves them without a CDN and without a bundler.
// Runs as the postinstall step of `npm ci` in web/.
import { cpSync, mkdirSync, existsSync, rmSync, writeFileSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const web = join(dirname(fileURLToPath(import.meta.url)), '..');
const nm = join(web, 'node_modules');
const out = join(web, 'vendor');

const files = [
  ['plotly.js-dist-min/plotly.min.js', 'plotly.min.js'],
  ['three/build/three.module.js', 'three/three.module.js'],
  ['three/build/three.core.js', 'three/three.core.js'],
  ['three/examples/jsm/controls/OrbitControls.js', 'three/addons/controls/OrbitControls.js'],
];

rmSync(out, { recursive: true, force: true });
const versions = {};
for (const [src, dst] of files) {
  const from = join(nm, src);
  if (!existsSync(from)) {
    if (src.endsWith('three.core.js')) continue; // older three builds have no core split
    console.error(`vendor: missing ${from} (run npm ci in web/)`);
    process.exit(1);
  }
  mkdirSync(dirname(join(out, dst)), { recursive: true });
  cpSync(from, join(out, dst));
}
for (const pkg of ['plotly.js-dist-min', 'three']) {
  versions[pkg] = JSON.parse(readFileSync(join(nm, pkg, 'package.json'), 'utf8')).version;
}
writeFileSync(join(out, 'versions.json'), JSON.stringify(versions, null, 2) + '\n');
console.log(`vendor: copied ${files.length} files into web/vendor/ (${Object.entries(versions).map(([k, v]) => `${k}@${v}`).join(', ')})`);
