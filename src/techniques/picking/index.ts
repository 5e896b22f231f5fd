/**
 * Picking: which shape instance a ray or a screen position meets, and the id pass it reads.
 */
export * from './id-pass.js';
export * from './picking.js';
