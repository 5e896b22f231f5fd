// Imports the glTF file named by argv[2] with the built library and prints, as JSON,
// the resident memory before the import and the process's peak (VmHWM) after it:
// the peak of a synchronous decode, which no timer in the same process can sample.
import { readFileSync } from 'node:fs';
import { loadGLTF } from '../../dist/gltf-node.js';

const kilobytes = (field) =>
  Number(/(\d+) kB/.exec(readFileSync('/proc/self/status', 'utf8').split(`${field}:`)[1])[1]) * 1024;
const bytes = readFileSync(process.argv[2]);
globalThis.gc?.();
const before = kilobytes('VmRSS');
const imported = await loadGLTF(bytes);
console.log(
  JSON.stringify({ before, peak: kilobytes('VmHWM'), fileBytes: bytes.byteLength, shapes: imported.shapes.length }),
);
