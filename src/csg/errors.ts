/** Errors raised by the CSG library. */

/** A partial product or an option that renderCSG cannot render; the message says what to change. */
export class CSGError extends Error {
  constructor(message: string) {
    super(message);
    this.name = new.target.name;
  }
}
