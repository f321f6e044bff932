// A static file server for the browser tests and benches that need more
// than scripts/serve.mjs: several roots under URL prefixes (the test pages
// in tests/e2e/pages/, a second checkout's www/), and response headers
// chosen per request (Access-Control-Allow-Origin on or off, to test how
// the element is hosted from another origin). Loopback only.

import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';

const MIME = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json; charset=utf-8',
  '.wasm': 'application/wasm',
  '.svg': 'image/svg+xml',
  '.png': 'image/png',
};

/**
 * Serve `mounts` ({'/': dir, '/pages/': dir, …}; the longest matching prefix
 * wins) on 127.0.0.1, a free port. `headers(req)` returns extra response
 * headers. Resolves to {server, port, url(path), close()}.
 */
export async function serveStatic(mounts, { headers = () => ({}) } = {}) {
  const prefixes = Object.keys(mounts).sort((a, b) => b.length - a.length);
  const server = http.createServer((req, res) => {
    const send = (status, body, type = 'text/plain; charset=utf-8') => {
      res.writeHead(status, { 'Content-Type': type, 'Cache-Control': 'no-store', ...headers(req) });
      res.end(req.method === 'HEAD' ? undefined : body);
    };
    if (req.method !== 'GET' && req.method !== 'HEAD') return send(405, 'method not allowed\n');
    let rel;
    try {
      rel = decodeURIComponent(new URL(req.url, 'http://x').pathname);
    } catch {
      return send(400, 'bad request\n');
    }
    const prefix = prefixes.find((p) => rel.startsWith(p));
    if (!prefix) return send(404, 'not found\n');
    const base = path.resolve(mounts[prefix]);
    let file = path.join(base, path.normalize(rel.slice(prefix.length) || '/'));
    if (file !== base && !file.startsWith(base + path.sep)) return send(403, 'forbidden\n');
    if (fs.existsSync(file) && fs.statSync(file).isDirectory()) file = path.join(file, 'index.html');
    fs.readFile(file, (err, data) => {
      if (err) return send(404, 'not found\n');
      send(200, data, MIME[path.extname(file).toLowerCase()] || 'application/octet-stream');
    });
  });
  await new Promise((resolve, reject) => {
    server.once('error', reject);
    server.listen(0, '127.0.0.1', resolve);
  });
  const port = server.address().port;
  return {
    server,
    port,
    url: (p = '/') => `http://127.0.0.1:${port}${p}`,
    close: () =>
      new Promise((resolve) => {
        server.closeAllConnections();
        server.close(resolve);
      }),
  };
}
