/**
 * The gallery's static server sends nothing outside its folders, not even through
 * a symbolic link planted inside one, and sends its safety headers.
 */
import assert from 'node:assert/strict';
import { mkdirSync, mkdtempSync, rmSync, symlinkSync, writeFileSync } from 'node:fs';
import { request } from 'node:http';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { after, before, test } from 'node:test';
import { GALLERY_CSP, type RunningServer, startServer } from '../scripts/static-server.mjs';

const base = mkdtempSync(join(tmpdir(), 'effectgraph-server-'));
const site = join(base, 'site');
const api = join(base, 'api');
const secret = join(base, 'secret');
let server: RunningServer;

before(async () => {
  for (const dir of [site, api, secret, join(site, 'page')]) mkdirSync(dir, { recursive: true });
  writeFileSync(join(site, 'index.html'), '<!doctype html><title>gallery</title>');
  writeFileSync(join(site, 'page', 'index.html'), '<!doctype html><title>page</title>');
  writeFileSync(join(api, 'index.html'), '<!doctype html><title>api</title>');
  writeFileSync(join(secret, 'passwd'), 'root:x:0:0\n');
  symlinkSync(secret, join(site, 'linked-dir'), 'dir');
  symlinkSync(join(secret, 'passwd'), join(site, 'linked-file.txt'));
  symlinkSync(join(site, 'index.html'), join(site, 'inner-link.html'));
  symlinkSync(secret, join(api, 'linked'), 'dir');
  server = await startServer({ port: 0, root: site, mounts: { '/api/': api } });
});

after(async () => {
  await server?.close();
  rmSync(base, { recursive: true, force: true });
});

/** A raw GET, so that `..` reaches the server unnormalised. */
function get(path: string): Promise<{ status: number; headers: Record<string, unknown>; body: string }> {
  return new Promise((resolve, reject) => {
    const req = request({ host: '127.0.0.1', port: server.port, path, method: 'GET' }, (res) => {
      let body = '';
      res.setEncoding('utf8');
      res.on('data', (chunk) => {
        body += chunk;
      });
      res.on('end', () => resolve({ status: res.statusCode ?? 0, headers: res.headers, body }));
    });
    req.on('error', reject);
    req.end();
  });
}

test('links and .. out of the served folder are refused', async () => {
  for (const path of [
    '/linked-dir/passwd',
    '/linked-file.txt',
    '/../secret/passwd',
    '/%2e%2e/secret/passwd',
    '/api/../secret/passwd',
    '/api/%2e%2e/secret/passwd',
  ]) {
    const res = await get(path);
    // Not even a redirect: that would tell the linked folder exists.
    assert.ok(res.status === 403 || res.status === 404, `${path}: ${res.status}`);
    assert.ok(!res.body.includes('root:x'), `${path} leaks the file`);
  }
  const inner = await get('/inner-link.html');
  assert.equal(inner.status, 200, 'a link that stays inside the folder is served');
});

test('a served root that is itself a link serves its files', async () => {
  const linkedRoot = join(base, 'linked-root');
  symlinkSync(site, linkedRoot, 'dir');
  const other = await startServer({ port: 0, root: linkedRoot });
  try {
    const res = await new Promise<number>((resolve, reject) => {
      request({ host: '127.0.0.1', port: other.port, path: '/page/', method: 'GET' }, (r) => {
        r.resume();
        resolve(r.statusCode ?? 0);
      })
        .on('error', reject)
        .end();
    });
    assert.equal(res, 200);
  } finally {
    await other.close();
  }
});

test('every response says nosniff; the gallery files carry its CSP, the API reference none', async () => {
  const page = await get('/page/');
  assert.equal(page.status, 200);
  assert.equal(page.headers['x-content-type-options'], 'nosniff');
  assert.equal(page.headers['content-security-policy'], GALLERY_CSP);
  const missing = await get('/nothing-here');
  assert.equal(missing.status, 404);
  assert.equal(missing.headers['x-content-type-options'], 'nosniff');
  const reference = await get('/api/');
  assert.equal(reference.status, 200);
  assert.equal(reference.headers['content-security-policy'], undefined);
});
