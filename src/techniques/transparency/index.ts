/**
 * Transparency: sorted blending, depth peeling, and the transparent display of alternatives.
 */
export * from './alternative-technique.js';
export * from './depth-peeling-technique.js';
export * from './effects.js';
export * from './sorted-technique.js';
