// helpers.mjs — what the binding's Node tests share: the reference files (the release
// build's native replay program and sample bank), running the native program, and a
// static file server over the repository for the Chromium tests.
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

export const JS_DIR = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
export const REPO_ROOT = path.resolve(JS_DIR, '../..');
export const SEQUENCE = path.join(REPO_ROOT, 'bindings/tests/sequence.txt');

// MIEN_REFERENCE_BUILD: the native (release) build tree whose replay program and bank
// the WASM must match; default build/release.
export function reference() {
  const build = path.resolve(REPO_ROOT, process.env.MIEN_REFERENCE_BUILD || 'build/release');
  const replay = path.join(build, 'bindings/mien_bindings_replay');
  const bank = path.join(build, 'samples/eca_demo/eca_demo.mienbank');
  for (const f of [replay, bank]) {
    if (!fs.existsSync(f)) {
      throw new Error(`${f} is missing: build the native reference first ` +
        '(cmake --preset release && cmake --build --preset release --target mien_bindings_replay mien_eca_bank)');
    }
  }
  return { replay, bank };
}

export function native(args) {
  return execFileSync(reference().replay, args, { encoding: 'utf8', maxBuffer: 64 << 20 });
}

export function bankBytes() {
  const b = fs.readFileSync(reference().bank);
  return b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength);
}

const TYPES = { '.html': 'text/html', '.mjs': 'text/javascript', '.js': 'text/javascript', '.wasm': 'application/wasm',
  '.json': 'application/json', '.glb': 'model/gltf-binary', '.png': 'image/png', '.css': 'text/css' };

// Serves `root` (and absolute files under `extra` mounts: {'/prefix/': dir}) on
// 127.0.0.1 at a free port. Returns {base, close()}.
export async function serve(root = REPO_ROOT, mounts = {}) {
  const server = http.createServer((req, res) => {
    const url = decodeURIComponent(new URL(req.url, 'http://x').pathname);
    let file = null;
    for (const [prefix, dir] of Object.entries(mounts)) {
      if (url.startsWith(prefix)) file = path.join(dir, url.slice(prefix.length));
    }
    file ??= path.join(root, url);
    if (file.endsWith('/')) file += 'index.html';
    fs.readFile(file, (err, data) => {
      if (err) { res.writeHead(404); res.end(); return; }
      res.writeHead(200, { 'content-type': TYPES[path.extname(file)] || 'application/octet-stream' });
      res.end(data);
    });
  });
  await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
  return { base: `http://127.0.0.1:${server.address().port}`, close: () => new Promise((r) => server.close(r)) };
}
