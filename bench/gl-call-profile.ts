/**
 * Counts and times every WebGL call made while `run` runs, on either backend: each
 * method of the context is shadowed by a timed wrapper on the instance for the
 * duration and put back after. A call that waits for the GPU (readPixels, a query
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
  // Methods on the prototypes (browsers) or on the instance itself (headless-gl puts them there).
  const names = new Set<string>(Object.getOwnPropertyNames(gl));
  for (let proto = Object.getPrototypeOf(gl); proto && proto !== Object.prototype; proto = Object.getPrototypeOf(proto))
    for (const name of Object.getOwnPropertyNames(proto)) names.add(name);
  const own = new Map<string, PropertyDescriptor>();
  for (const name of names) {
    if (name === 'constructor') continue;
    let value: unknown;
    try {
      value = target[name];
    } catch {
      continue;
    }
    if (typeof value !== 'function') continue;
    const original = value as (...args: unknown[]) => unknown;
    const descriptor = Object.getOwnPropertyDescriptor(gl, name);
    if (descriptor) {
      if (!descriptor.writable && !descriptor.configurable) continue;
      own.set(name, descriptor);
    }
    const figure: CallFigure = { calls: 0, ms: 0 };
    calls[name] = figure;
    target[name] = (...args: unknown[]) => {
      const start = performance.now();
      try {
        return original.apply(gl, args);
      } finally {
        figure.ms += performance.now() - start;
        figure.calls++;
      }
    };
  }
  const restore = () => {
    for (const name of Object.keys(calls)) {
      const descriptor = own.get(name);
      if (descriptor) Object.defineProperty(gl, name, descriptor);
      else delete target[name];
      if (calls[name]!.calls === 0) delete calls[name];
    }
  };
  const start = performance.now();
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
