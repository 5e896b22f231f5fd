/**
 * Counts and times every WebGL call made while `run` runs, on either backend: each
 * method of the context is shadowed by a timed wrapper on the instance for the
 * duration and removed after. A call that waits for the GPU (readPixels, a query
 * result, getError in a browser) shows its wait as its own time, so the split shows
 * where a frame blocks rather than what the GPU spends on each draw.
 */

/** Calls and wall time (ms) of one WebGL method. */
export interface CallFigure {
  calls: number;
  ms: number;
}

/** Runs `run` with every method of `gl` counted and timed; returns the figures by method name and the total ms. */
export function profileCalls(
  gl: WebGL2RenderingContext,
  run: () => void | Promise<void>,
): Promise<{ total: number; calls: Record<string, CallFigure> }> {
  const calls: Record<string, CallFigure> = {};
  const target = gl as unknown as Record<string, unknown>;
  const names = new Set<string>();
  for (let proto = Object.getPrototypeOf(gl); proto && proto !== Object.prototype; proto = Object.getPrototypeOf(proto))
    for (const name of Object.getOwnPropertyNames(proto)) names.add(name);
  const wrapped: string[] = [];
  for (const name of names) {
    if (name === 'constructor' || Object.hasOwn(target, name)) continue;
    const descriptor = Object.getOwnPropertyDescriptor(
      (() => {
        for (let p = Object.getPrototypeOf(gl); p; p = Object.getPrototypeOf(p)) if (Object.hasOwn(p, name)) return p;
        return Object.prototype;
      })(),
      name,
    );
    if (!descriptor || typeof descriptor.value !== 'function') continue;
    const original = descriptor.value as (...args: unknown[]) => unknown;
    const figure: CallFigure = { calls: 0, ms: 0 };
    calls[name] = figure;
    target[name] = function (this: unknown, ...args: unknown[]) {
      const start = performance.now();
      try {
        return original.apply(gl, args);
      } finally {
        figure.ms += performance.now() - start;
        figure.calls++;
      }
    };
    wrapped.push(name);
  }
  const start = performance.now();
  const restore = () => {
    for (const name of wrapped) delete target[name];
    for (const name of Object.keys(calls)) if (calls[name]!.calls === 0) delete calls[name];
  };
  return Promise.resolve()
    .then(run)
    .then(
      () => {
        const total = performance.now() - start;
        restore();
        return { total, calls };
      },
      (error: unknown) => {
        restore();
        throw error;
      },
    );
}
