/**
 * Errors raised by the scene description. Each message names the node, mesh or
 * attribute at fault and, where it can, says what to do about it.
 */

/** Base class of every error about the scene description. */
export class SceneError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'SceneError';
  }
}

/** Raised when an insertion would make a node its own descendant (the graph must stay a DAG). */
export class SceneCycleError extends SceneError {
  constructor(message: string) {
    super(message);
    this.name = 'SceneCycleError';
  }
}

/** Raised for malformed geometry: bad array lengths, NaN, indices out of range, non-planar facets. */
export class GeometryError extends SceneError {
  constructor(message: string) {
    super(message);
    this.name = 'GeometryError';
  }
}

/**
 * Raised when a property gets a value it cannot take. `subject` is what owns the
 * property (`Material "red"`, `box`), `property` its name and `detail` what was
 * expected and what came; the scene-file loader re-targets the error at a JSON path
 * from `property` and `detail`.
 */
export class InvalidValueError extends SceneError {
  /** Name of the offending property, e.g. `alpha`. */
  readonly property: string;
  /** What was expected and what was given, e.g. `expected number in [0,1], got 2`. */
  readonly detail: string;

  constructor(subject: string, property: string, detail: string) {
    super(`${subject}.${property}: ${detail}`);
    this.name = 'InvalidValueError';
    this.property = property;
    this.detail = detail;
  }
}

/** Raised by the scene-file loader; `path` is the JSON path of the first problem found. */
export class SceneFileError extends SceneError {
  /** JSON path of the offending value, e.g. `scene.children[3].material.alpha`. */
  readonly path: string;

  constructor(path: string, detail: string) {
    super(`${path}: ${detail}`);
    this.name = 'SceneFileError';
    this.path = path;
  }
}

/**
 * Raised when a light's world frame is missing or ambiguous: its beacon is reached
 * zero times or several times. A light without a beacon that is reached
 * along several paths is several light instances, one per path.
 */
export class BeaconError extends SceneError {
  constructor(message: string) {
    super(message);
    this.name = 'BeaconError';
  }
}

/**
 * Raised when a logical `Highlight` names a style the scene's style sheet does not
 * define: the message names the Highlight node and the style, and lists the
 * styles the sheet has.
 */
export class HighlightStyleError extends SceneError {
  /** The undefined style. */
  readonly style: string;

  constructor(message: string, style: string) {
    super(message);
    this.name = 'HighlightStyleError';
    this.style = style;
  }
}
