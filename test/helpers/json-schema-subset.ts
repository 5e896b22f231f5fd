/**
 * A validator for the subset of JSON Schema 2020-12 the scene-file schema uses (no npm
 * dependency). A keyword outside the subset throws, so the schema cannot use one this
 * validator would silently ignore.
 */

type Schema = { [key: string]: unknown };

const annotations = new Set(['$schema', '$id', '$defs', 'title', 'description']);
const assertions = new Set([
  '$ref',
  'type',
  'properties',
  'required',
  'additionalProperties',
  'items',
  'minItems',
  'maxItems',
  'enum',
  'const',
  'minimum',
  'maximum',
  'exclusiveMinimum',
  'anyOf',
]);

const isObject = (v: unknown): v is Record<string, unknown> => typeof v === 'object' && v !== null && !Array.isArray(v);

function typeMatches(type: string, value: unknown): boolean {
  switch (type) {
    case 'object':
      return isObject(value);
    case 'array':
      return Array.isArray(value);
    case 'string':
      return typeof value === 'string';
    case 'boolean':
      return typeof value === 'boolean';
    case 'number':
      return typeof value === 'number' && Number.isFinite(value);
    case 'integer':
      return typeof value === 'number' && Number.isInteger(value);
    default:
      throw new Error(`unsupported type ${type}`);
  }
}

/** Validates `value` against `root`; returns the errors, each `path: what`, empty when valid. */
export function validate(root: Schema, value: unknown): string[] {
  const errors: string[] = [];
  const check = (schema: Schema, v: unknown, path: string, out: string[]): void => {
    for (const key of Object.keys(schema)) {
      if (!annotations.has(key) && !assertions.has(key)) throw new Error(`unsupported keyword ${key} at ${path}`);
    }
    if (typeof schema.$ref === 'string') {
      const name = schema.$ref.replace('#/$defs/', '');
      const target = (root.$defs as Record<string, Schema>)[name];
      if (!target) throw new Error(`unresolved $ref ${schema.$ref}`);
      check(target, v, path, out);
    }
    if (typeof schema.type === 'string' && !typeMatches(schema.type, v)) {
      out.push(`${path}: expected ${schema.type}, got ${JSON.stringify(v)}`);
      return;
    }
    if ('const' in schema && JSON.stringify(schema.const) !== JSON.stringify(v))
      out.push(`${path}: expected ${JSON.stringify(schema.const)}`);
    if (Array.isArray(schema.enum) && !schema.enum.some((e) => JSON.stringify(e) === JSON.stringify(v)))
      out.push(`${path}: expected one of ${JSON.stringify(schema.enum)}, got ${JSON.stringify(v)}`);
    if (typeof v === 'number') {
      if (typeof schema.minimum === 'number' && v < schema.minimum) out.push(`${path}: below ${schema.minimum}`);
      if (typeof schema.maximum === 'number' && v > schema.maximum) out.push(`${path}: above ${schema.maximum}`);
      if (typeof schema.exclusiveMinimum === 'number' && v <= schema.exclusiveMinimum)
        out.push(`${path}: not above ${schema.exclusiveMinimum}`);
    }
    if (Array.isArray(v)) {
      if (typeof schema.minItems === 'number' && v.length < schema.minItems)
        out.push(`${path}: fewer than ${schema.minItems} items`);
      if (typeof schema.maxItems === 'number' && v.length > schema.maxItems)
        out.push(`${path}: more than ${schema.maxItems} items`);
      if (isObject(schema.items))
        for (const [i, item] of v.entries()) check(schema.items as Schema, item, `${path}[${i}]`, out);
    }
    if (isObject(v)) {
      const properties = (schema.properties ?? {}) as Record<string, Schema>;
      for (const key of (schema.required ?? []) as string[]) if (!(key in v)) out.push(`${path}.${key}: required`);
      for (const [key, item] of Object.entries(v)) {
        if (properties[key]) check(properties[key]!, item, `${path}.${key}`, out);
        else if (schema.additionalProperties === false) out.push(`${path}.${key}: unknown key`);
        else if (isObject(schema.additionalProperties))
          check(schema.additionalProperties as Schema, item, `${path}.${key}`, out);
      }
    }
    if (Array.isArray(schema.anyOf)) {
      const tries = (schema.anyOf as Schema[]).map((s) => {
        const sub: string[] = [];
        check(s, v, path, sub);
        return sub;
      });
      if (!tries.some((t) => t.length === 0)) {
        // Report the alternative that came closest (fewest errors), as editors do.
        out.push(...tries.reduce((a, b) => (b.length < a.length ? b : a)));
      }
    }
  };
  check(root, value, 'scene', errors);
  return errors;
}
