#!/usr/bin/env node
// Serves demos/ on 127.0.0.1 (`npm start`). Port from $PORT, default 8080.
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { startServer } from './static-server.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..', 'demos');
const port = process.env.PORT === undefined ? 8080 : Number(process.env.PORT);
if (!Number.isInteger(port) || port < 0 || port > 65535) {
  console.error(`[serve] PORT must be an integer 0–65535, got "${process.env.PORT}"`);
  process.exit(1);
}

try {
  const { url } = await startServer({ port, root, log: process.argv.includes('--verbose') ? console.log : undefined });
  console.log(`[serve] demos at ${url}  (Ctrl-C to stop)`);
} catch (error) {
  if (error.code === 'EADDRINUSE') {
    console.error(`[serve] port ${port} on 127.0.0.1 is already in use; stop the other server or pick another port: PORT=8081 npm start`);
  } else {
    console.error(`[serve] cannot listen on 127.0.0.1:${port}: ${error.message}`);
  }
  process.exit(1);
}
