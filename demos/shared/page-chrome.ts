/**
 * Furniture every gallery page shares, added by `installPageChrome()`: the
 * `explain()` panel folded into one summary line (open it for the whole plan), the
 * current value beside every slider, and a link to the page's source.
 */

/** Whether a panel's text is an error the page shows instead of a plan (`SomeError: …`, `rendering failed — …`). */
function isErrorText(text: string): boolean {
  return /^\w*Error: |^rendering failed/.test(text);
}

/** One line for a plan: its passes, global passes and what was left out; an error's first line as it is. */
export function summarizeExplain(text: string): string {
  const lines = text.split('\n');
  const first = lines[0] ?? '';
  if (isErrorText(text)) return first;
  const passes = lines.filter((l) => /^\d+\. /.test(l)).length;
  const global = lines.filter((l) => /^G\d+\. /.test(l)).length;
  const leftOut = lines.filter((l) => l.startsWith('left out:')).length;
  if (passes + global === 0) return first || 'explain(): nothing rendered yet';
  const parts = [`${passes} pass${passes === 1 ? '' : 'es'}`];
  if (global > 0) parts.push(`${global} global`);
  if (leftOut > 0) parts.push(`${leftOut} left out`);
  return `explain(): ${parts.join(', ')}`;
}

/** Wraps each `pre.explain` in a closed `<details>` whose summary follows the text. */
function foldExplainPanels(): void {
  for (const pre of Array.from(document.querySelectorAll<HTMLPreElement>('pre.explain'))) {
    const details = document.createElement('details');
    details.className = 'explain-panel';
    const summary = document.createElement('summary');
    pre.replaceWith(details);
    details.append(summary, pre);
    const update = (): void => {
      const text = pre.textContent ?? '';
      summary.textContent = summarizeExplain(text);
      details.classList.toggle('failed', pre.classList.contains('failed') || isErrorText(text));
    };
    new MutationObserver(update).observe(pre, {
      childList: true,
      characterData: true,
      subtree: true,
      attributes: true,
    });
    update();
  }
}

/** A slider's value as its step shows it. */
function formatValue(input: HTMLInputElement): string {
  const step = input.step && input.step !== 'any' ? Number(input.step) : 0.01;
  const decimals = Math.min(4, Math.max(0, Math.ceil(-Math.log10(step))));
  return Number(input.value).toFixed(decimals);
}

/** Puts an `<output>` after every range input that has none and keeps it current. */
function showSliderValues(): void {
  for (const input of Array.from(document.querySelectorAll<HTMLInputElement>('input[type="range"]'))) {
    if (input.nextElementSibling?.tagName === 'OUTPUT') continue;
    const output = document.createElement('output');
    output.className = 'slider-value';
    output.htmlFor.add(input.id || (input.id = `slider-${input.name || Math.random().toString(36).slice(2)}`));
    input.after(output);
    const update = (): void => {
      output.textContent = formatValue(input);
    };
    input.addEventListener('input', update);
    input.addEventListener('change', update);
    update();
  }
}

/** Adds "view source" (the page's main.ts, served as text) next to the page's "all demos" link. */
function addSourceLink(): void {
  const home = document.querySelector<HTMLAnchorElement>('.overlay a[href="../"], header a[href="../"]');
  if (!home || document.querySelector('a.view-source')) return;
  const link = document.createElement('a');
  link.className = 'view-source';
  link.href = 'main.ts';
  link.textContent = 'view source';
  home.after(' · ', link);
}

/** Adds the shared furniture to the page (call once, after the page's own controls exist). */
export function installPageChrome(): void {
  foldExplainPanels();
  showSliderValues();
  addSourceLink();
}
