#!/usr/bin/env node
// Serves demos/ on 127.0.0.1 (`npm start`), and the API reference under /api/ once
// `npm run docs` has made it. Port from $PORT, default 8080.
import { existsSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { startServer } from './static-server.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..', 'demos');
const api = join(root, '..', 'docs', 'api');
const port = process.env.PORT === undefined ? 8080 : Number(process.env.PORT);
if (!Number.isInteger(port) || port < 0 || port > 65535) {
  console.error(`[serve] PORT must be an integer 0–65535, got "${process.env.PORT}"`);
  process.exit(1);
}

try {
  const { url } = await startServer({
    port,
    root,
    mounts: { '/api/': api },
    log: process.argv.includes('--verbose') ? console.log : undefined,
  });
  console.log(`[serve] demos at ${url}  (Ctrl-C to stop)`);
  console.log(
    existsSync(join(api, 'index.html'))
      ? `[serve] API reference at ${url}api/`
      : '[serve] no API reference yet: `npm run docs` makes it, served at /api/',
  );
} catch (error) {
  if (error.code === 'EADDRINUSE') {
    console.error(
      `[serve] port ${port} on 127.0.0.1 is already in use; stop the other server or pick another port: PORT=8081 npm start`,
    );
  } else {
    console.error(`[serve] cannot listen on 127.0.0.1:${port}: ${error.message}`);
  }
  process.exit(1);
}
