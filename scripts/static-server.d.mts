/** Types of static-server.mjs, for the TypeScript tests that start it in-process. */

/** Options of {@link startServer}. */
export interface StartServerOptions {
  /** TCP port on 127.0.0.1; 0 picks a free one. Default 8080. */
  port?: number;
  /** Folder to serve. */
  root: string;
  /** Other folders served under URL prefixes ending in `/`, e.g. `{ '/api/': 'docs/api' }`. */
  mounts?: Record<string, string>;
  /** Receives one line per request when given. */
  log?: (line: string) => void;
}

/** A running server. */
export interface RunningServer {
  /** Base URL with a trailing slash, e.g. `http://127.0.0.1:8080/`. */
  url: string;
  port: number;
  /** Stops listening and drops open connections. */
  close(): Promise<void>;
}

/** Starts serving `root`; rejects with the listen error (e.g. code EADDRINUSE). */
export function startServer(options: StartServerOptions): Promise<RunningServer>;

/** The MIME type served for a file name. */
export function mimeType(path: string): string;

/** The content security policy sent with the files of the served root. */
export const GALLERY_CSP: string;
