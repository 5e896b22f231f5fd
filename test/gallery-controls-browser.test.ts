/**
 * Every gallery page in Chromium, used as a visitor would: each control operated once
 * (every radio button and checkbox clicked, every select set to each of its other
 * choices, every slider moved to its end), the explain panel opened, the source link
 * followed. Any page error, console error or failed request fails the page. The CSG
 * page refuses SCS for its concave scene in the form instead of failing every frame.
 */
import assert from 'node:assert/strict';
import { patient } from './helpers/patience.js';
import { existsSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import { describe, test } from 'node:test';
import type { Page } from 'puppeteer-core';
import { useGallerySession } from './helpers/gallery-session.js';

const root = join(import.meta.dirname, '..');
const session = useGallerySession();
const pages = readdirSync(join(root, 'demos'))
  .filter((d) => d !== 'test-harness' && existsSync(join(root, 'demos', d, 'index.html')))
  .sort();

interface Opened {
  page: Page;
  problems: string[];
  warnings: string[];
}

async function open(path: string): Promise<Opened> {
  const page = await session.chromium.browser.newPage();
  await page.setViewport({ width: 720, height: 480 });
  const opened: Opened = { page, problems: [], warnings: [] };
  page.on('pageerror', (error) => opened.problems.push(`page error: ${(error as Error).message ?? String(error)}`));
  page.on('console', (message) => {
    if (message.type() === 'error') opened.problems.push(`console error: ${message.text()}`);
    if (message.type() === 'warn') opened.warnings.push(message.text().split('\n')[0]!);
  });
  page.on('requestfailed', (r) => opened.problems.push(`request failed: ${r.url()} (${r.failure()?.errorText})`));
  page.on('response', (r) => {
    if (r.status() >= 400) opened.problems.push(`HTTP ${r.status()}: ${r.url()}`);
  });
  const response = await page.goto(new URL(path, session.server.url).href, { waitUntil: 'load' });
  assert.equal(response?.status(), 200, `GET ${path}`);
  return opened;
}

/** Lets the page draw `n` animation frames (the render loops run in rAF). */
async function frames(page: Page, n = 2): Promise<void> {
  // A string, so that the test runner's transform adds no helper the page lacks.
  await page.evaluate(
    `new Promise((done) => { let left = ${n}; const step = () => (--left <= 0 ? done() : requestAnimationFrame(step)); requestAnimationFrame(step); })`,
  );
}

/** Operates every control of the page once; returns what was done, one entry per action. */
async function operateEveryControl(page: Page): Promise<string[]> {
  const done: string[] = [];
  const controls = await page.$$eval('input, select, button, summary', (elements) =>
    elements.map((e, index) => {
      const input = e as HTMLInputElement;
      return {
        index,
        tag: e.tagName.toLowerCase(),
        type: input.type ?? '',
        name: input.name || e.id || e.textContent?.trim().slice(0, 30) || '',
        options: e.tagName === 'SELECT' ? Array.from((e as HTMLSelectElement).options).map((o) => o.value) : [],
        visible: (e as HTMLElement).offsetParent !== null || getComputedStyle(e).position === 'fixed',
      };
    }),
  );
  for (const control of controls) {
    const selector = `:is(input, select, button, summary)`;
    const act = async (
      what: string,
      action: (all: Element[], index: number, value?: string) => void,
      value?: string,
    ) => {
      await page.$$eval(selector, action as never, control.index, value);
      done.push(what);
      await frames(page);
    };
    if (control.tag === 'select') {
      const initial = await page.$$eval(
        selector,
        (all, i) => (all[i as number] as HTMLSelectElement).value,
        control.index,
      );
      for (const value of [...control.options.filter((o) => o !== initial), initial]) {
        await act(
          `select ${control.name} = ${value}`,
          (all, i, v) => {
            const select = all[i] as HTMLSelectElement;
            select.value = v!;
            select.dispatchEvent(new Event('input', { bubbles: true }));
            select.dispatchEvent(new Event('change', { bubbles: true }));
          },
          value,
        );
      }
    } else if (control.type === 'range') {
      await act(`slider ${control.name} to its end`, (all, i) => {
        const input = all[i] as HTMLInputElement;
        input.value = input.value === input.max ? input.min : input.max;
        input.dispatchEvent(new Event('input', { bubbles: true }));
        input.dispatchEvent(new Event('change', { bubbles: true }));
      });
    } else if (
      control.type === 'checkbox' ||
      control.type === 'radio' ||
      control.tag === 'button' ||
      control.tag === 'summary'
    ) {
      if (!control.visible) continue;
      await act(`click ${control.tag}${control.type ? `[${control.type}]` : ''} ${control.name}`, (all, i) => {
        (all[i] as HTMLElement).click();
      });
    }
  }
  return done;
}

describe('every gallery page works control by control with no page error', () => {
  test('the gallery has its pages', () => {
    assert.ok(pages.length >= 14, `pages: ${pages.join(', ')}`);
  });

  for (const name of pages) {
    test(`${name}: every control once, 0 page errors`, { timeout: patient(600_000) }, async () => {
      const opened = await open(`/${name}/`);
      const { page } = opened;
      try {
        await frames(page, 3);
        // The furniture every page shares: a folded explain panel, slider values and a source link.
        const chrome = await page.evaluate(() => ({
          panels: Array.from(document.querySelectorAll('details.explain-panel')).map((d) => ({
            open: (d as HTMLDetailsElement).open,
            summary: d.querySelector('summary')?.textContent ?? '',
          })),
          sliders: document.querySelectorAll('input[type="range"]').length,
          values: Array.from(document.querySelectorAll('input[type="range"] + output')).map((o) => o.textContent),
          source: document.querySelector<HTMLAnchorElement>('a.view-source')?.href,
        }));
        for (const panel of chrome.panels) {
          assert.equal(panel.open, false, 'the explain panel starts folded');
          assert.ok(panel.summary.length > 0 && !panel.summary.includes('\n'), `a one-line summary: ${panel.summary}`);
        }
        assert.equal(chrome.values.length, chrome.sliders, 'every slider shows its value');
        assert.ok(
          chrome.values.every((v) => v !== null && v !== ''),
          `slider values: ${chrome.values.join(', ')}`,
        );
        assert.ok(chrome.source, 'a view-source link');
        const source = await fetch(chrome.source!);
        assert.equal(source.status, 200, `GET ${chrome.source}`);
        assert.match(await source.text(), /^\/\*\*|^import /m, 'the link shows the page module');

        const done = await operateEveryControl(page);
        await frames(page, 3);
        const panelText = await page.evaluate(() =>
          Array.from(document.querySelectorAll('details.explain-panel summary')).map((s) => s.textContent),
        );
        console.log(
          `${name}: ${done.length} actions, ${chrome.sliders} sliders, panels ${JSON.stringify(chrome.panels.map((p) => p.summary))} → ${JSON.stringify(panelText)}; ${opened.warnings.length} warnings${opened.warnings.length ? ` (${[...new Set(opened.warnings)].slice(0, 3).join(' | ')})` : ''}`,
        );
        assert.ok(
          done.length > 0 || name === 'basic' || name === 'gltf' || name === 'surface-shadings',
          `${name} has controls`,
        );
        assert.deepEqual(opened.problems, [], `${name}: ${opened.problems.join('\n')}`);
      } finally {
        await page.close();
      }
    });
  }

  test('csg: SCS is refused in the form for the concave scene, and a chosen SCS falls back to auto', async () => {
    const opened = await open('/csg/');
    const { page } = opened;
    try {
      await frames(page, 2);
      const state = () =>
        page.evaluate(() => {
          const form = document.getElementById('controls') as HTMLFormElement;
          const algorithm = form.elements.namedItem('algorithm') as HTMLSelectElement;
          const rect = form.getBoundingClientRect();
          return {
            algorithm: algorithm.value,
            scsDisabled: algorithm.querySelector<HTMLOptionElement>('option[value="scs"]')!.disabled,
            note: document.getElementById('note')!.textContent,
            errorShown: !document.getElementById('error')!.hidden,
            panelHeight: rect.height,
            windowHeight: window.innerHeight,
          };
        });
      const choose = async (name: string, value: string) => {
        await page.select(`select[name="${name}"]`, value);
        await frames(page, 3);
      };
      await choose('algorithm', 'scs');
      const convex = await state();
      assert.equal(convex.algorithm, 'scs');
      assert.equal(convex.scsDisabled, false);
      assert.ok(convex.panelHeight < convex.windowHeight / 2, `the controls panel is ${convex.panelHeight} px high`);
      await choose('scene', 'concave');
      const fallen = await state();
      console.log(`csg: SCS, then the concave scene: ${JSON.stringify(fallen)}`);
      assert.equal(fallen.algorithm, 'auto', 'SCS falls back to auto');
      assert.equal(fallen.scsDisabled, true, 'SCS cannot be chosen for the concave scene');
      assert.match(fallen.note!, /SCS handles convex primitives only/);
      assert.equal(fallen.errorShown, false);
      const report = await page.evaluate(() => window.effectgraphCsgDemo!.report?.algorithm);
      assert.notEqual(report, 'scs');
      assert.deepEqual(opened.problems, []);
      assert.equal(opened.warnings.length, 0, `warnings: ${opened.warnings.join(' | ')}`);
    } finally {
      await page.close();
    }
  });
});
