// A tiny dependency-free static file server for the playground (www/).
//
//   node scripts/serve.mjs [ROOT]        # ROOT defaults to www/, PORT env defaults to 8000
//
// Why not `python -m http.server`: the wasm must be served as application/wasm
// for WebAssembly.instantiateStreaming, and ES modules as text/javascript;
// this file pins those types and disables caching so a rebuild shows up on reload.
// It also exports startServer() so tests can serve a page on a free port (port 0).
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const MIME = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json; charset=utf-8',
  '.map': 'application/json; charset=utf-8',
  '.wasm': 'application/wasm',
  '.ts': 'text/plain; charset=utf-8',
  '.txt': 'text/plain; charset=utf-8',
  '.md': 'text/markdown; charset=utf-8',
  '.svg': 'image/svg+xml',
  '.png': 'image/png',
  '.jpg': 'image/jpeg',
  '.ico': 'image/x-icon',
};

/**
 * Serve `root` on host:port. Resolves to the listening http.Server;
 * `server.address().port` is the real port (useful with port 0).
 */
export function startServer({ root, port = 8000, host = '127.0.0.1', quiet = false } = {}) {
  const base = path.resolve(root);
  const server = http.createServer((req, res) => {
    const send = (status, body, type = 'text/plain; charset=utf-8') => {
      res.writeHead(status, { 'Content-Type': type, 'Cache-Control': 'no-store' });
      res.end(req.method === 'HEAD' ? undefined : body);
    };
    if (req.method !== 'GET' && req.method !== 'HEAD') return send(405, 'method not allowed\n');

    let rel;
    try {
      rel = decodeURIComponent(new URL(req.url, 'http://x').pathname);
    } catch {
      return send(400, 'bad request\n');
    }
    // Resolve inside the root only: '..' segments must not escape it.
    let file = path.join(base, path.normalize(rel));
    if (file !== base && !file.startsWith(base + path.sep)) return send(403, 'forbidden\n');

    fs.stat(file, (err, st) => {
      if (!err && st.isDirectory()) {
        // Redirect /dir to /dir/ so relative URLs in dir/index.html resolve.
        if (!rel.endsWith('/')) {
          res.writeHead(301, { Location: rel + '/' });
          return res.end();
        }
        file = path.join(file, 'index.html');
      }
      fs.readFile(file, (err2, data) => {
        if (!quiet) console.log(`${req.method} ${req.url} ${err2 ? 404 : 200}`);
        if (err2) return send(404, 'not found\n');
        const type = MIME[path.extname(file).toLowerCase()] || 'application/octet-stream';
        send(200, data, type);
      });
    });
  });
  return new Promise((resolve, reject) => {
    server.once('error', reject);
    server.listen(port, host, () => resolve(server));
  });
}

// Run as a script (not when imported by a test).
if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
  const root = process.argv[2] || path.join(repo, 'www');
  const port = Number(process.env.PORT ?? 8000);
  const host = process.env.HOST || '127.0.0.1';
  startServer({ root, port, host })
    .then((server) => {
      const { port: p } = server.address();
      console.log(`serving ${root} on http://localhost:${p}/ (Ctrl-C to stop)`);
    })
    .catch((e) => {
      console.error(`serve: cannot listen on ${host}:${port}: ${e.message}`);
      process.exit(1);
    });
}
