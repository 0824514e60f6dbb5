// npm run build: bundles src/main.js with three.js into dist/ and copies the page beside it.
// dist/ is generated (gitignored); nothing is fetched at run time.
import { build } from 'esbuild';
import { copyFile, mkdir, rm } from 'node:fs/promises';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = dirname(fileURLToPath(import.meta.url));
const dist = join(root, 'dist');

await rm(dist, { recursive: true, force: true });
await mkdir(dist, { recursive: true });
await build({
  // The viewer, and the MCAP page (mcap.html) with its own bundle.
  entryPoints: { main: join(root, 'src', 'main.js'), mcap: join(root, 'src', 'mcap-main.js') },
  outdir: dist,
  bundle: true,
  format: 'esm',
  target: 'es2022',
  minify: true,
  sourcemap: true,
  legalComments: 'eof',
  logLevel: 'warning',
});
for (const file of ['index.html', 'mcap.html', 'style.css']) await copyFile(join(root, file), join(dist, file));
console.log(`built ${dist}`);
