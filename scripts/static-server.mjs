// A small static file server for the demos and the browser tests (node:http only, so
// `npm start` and the tests need no server dependency).
import { createReadStream } from 'node:fs';
import { realpath, stat } from 'node:fs/promises';
import { createServer } from 'node:http';
import { extname, join, normalize, resolve, sep } from 'node:path';

const mimeTypes = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json; charset=utf-8',
  '.map': 'application/json; charset=utf-8',
  '.ts': 'text/plain; charset=utf-8',
  '.txt': 'text/plain; charset=utf-8',
  '.svg': 'image/svg+xml',
  '.png': 'image/png',
  '.jpg': 'image/jpeg',
  '.jpeg': 'image/jpeg',
  '.webp': 'image/webp',
  '.ico': 'image/x-icon',
  '.gltf': 'model/gltf+json',
  '.glb': 'model/gltf-binary',
  '.bin': 'application/octet-stream',
  '.hdr': 'application/octet-stream',
  '.wasm': 'application/wasm',
};

/**
 * The gallery's content security policy: its own scripts only, no plugins, no
 * framing. Styles may be inline (pages set them from script); images may be data:
 * and blob: URLs (textures and glTF images a user drops in).
 */
export const GALLERY_CSP = [
  "default-src 'self'",
  "script-src 'self'",
  "style-src 'self' 'unsafe-inline'",
  "img-src 'self' data: blob:",
  "connect-src 'self' data: blob:",
  "object-src 'none'",
  "base-uri 'self'",
  "frame-ancestors 'none'",
].join('; ');

/** The MIME type for a file name; unknown extensions are served as bytes. */
export function mimeType(path) {
  return mimeTypes[extname(path).toLowerCase()] ?? 'application/octet-stream';
}

/**
 * Starts serving `root` on 127.0.0.1. `port: 0` picks a free port (for tests).
 * A directory request serves its index.html; a directory without a trailing slash is
 * redirected so that the page's relative URLs resolve inside it. `mounts` serves other
 * folders under URL prefixes, e.g. `{ '/api/': 'docs/api' }`. Nothing outside a served
 * folder is sent, not even through a symbolic link inside it; every response says
 * `nosniff`, and files of `root` carry the gallery's CSP (the API reference under a
 * mount is generated with inline scripts, so it carries none).
 * @param {{ port?: number, root: string, mounts?: Record<string, string>, log?: (line: string) => void }} options
 * @returns {Promise<{ url: string, port: number, close(): Promise<void> }>}
 */
export function startServer({ port = 8080, root, mounts = {}, log }) {
  const mounted = Object.entries(mounts).map(([prefix, dir]) => [prefix, resolve(dir)]);
  const server = createServer(async (req, res) => {
    const send = (status, body, headers = {}) => {
      res.writeHead(status, {
        'content-type': 'text/plain; charset=utf-8',
        'x-content-type-options': 'nosniff',
        ...headers,
      });
      res.end(body);
      log?.(`${status} ${req.method} ${req.url}`);
    };
    if (req.method !== 'GET' && req.method !== 'HEAD') return send(405, 'method not allowed\n', { allow: 'GET, HEAD' });
    let pathname;
    try {
      pathname = decodeURIComponent(new URL(req.url ?? '/', 'http://localhost').pathname);
    } catch {
      return send(400, 'bad request\n');
    }
    if (mounted.some(([p]) => `${pathname}/` === p)) return send(301, '', { location: `${pathname}/` });
    const [prefix, rootDir] = mounted.find(([p]) => pathname.startsWith(p)) ?? ['/', resolve(root)];
    // normalize() collapses "..", and the prefix check refuses whatever still escapes root.
    let file = join(rootDir, normalize(pathname.slice(prefix.length - 1)));
    if (file !== rootDir && !file.startsWith(rootDir + sep)) return send(403, 'forbidden\n');
    try {
      // The path check above sees names only; a link inside the folder may point anywhere,
      // so the real path is checked before anything about the file is told.
      const realRoot = await realpath(rootDir);
      const inside = async (path) => {
        const real = await realpath(path);
        return real === realRoot || real.startsWith(realRoot.endsWith(sep) ? realRoot : realRoot + sep);
      };
      if (!(await inside(file))) return send(403, 'forbidden\n');
      let info = await stat(file);
      if (info.isDirectory()) {
        if (!pathname.endsWith('/')) return send(301, '', { location: `${pathname}/` });
        file = join(file, 'index.html');
        if (!(await inside(file))) return send(403, 'forbidden\n');
        info = await stat(file);
      }
      if (!info.isFile()) return send(404, `not found: ${pathname}\n`);
      res.writeHead(200, {
        'content-type': mimeType(file),
        'content-length': info.size,
        'x-content-type-options': 'nosniff',
        ...(prefix === '/' ? { 'content-security-policy': GALLERY_CSP } : {}),
        // Demos are rebuilt while the server runs; never let the browser serve a stale bundle.
        'cache-control': 'no-store',
      });
      log?.(`200 ${req.method} ${req.url}`);
      if (req.method === 'HEAD') return res.end();
      createReadStream(file)
        .on('error', () => res.destroy())
        .pipe(res);
    } catch {
      send(404, `not found: ${pathname}\n`);
    }
  });
  return new Promise((resolvePromise, reject) => {
    server.once('error', reject);
    server.listen(port, '127.0.0.1', () => {
      server.off('error', reject);
      const address = server.address();
      const actualPort = typeof address === 'object' && address ? address.port : port;
      resolvePromise({
        url: `http://127.0.0.1:${actualPort}/`,
        port: actualPort,
        close: () =>
          new Promise((done) => {
            server.closeAllConnections();
            server.close(() => done());
          }),
      });
    });
  });
}
