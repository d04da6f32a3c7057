// @ts-check
// situations.html: one element per teaching situation. The first element (in the page) asks its
// handle for the list; one element is added for each further situation, each with a button that
// jogs the situation's armed key.

import { nextEvent, wireLang } from './common.js';

/** @typedef {import('../rm501-teachbox.js').Rm501Teachbox} Rm501Teachbox */

const grid = /** @type {HTMLElement} */ (document.querySelector('.grid'));
const template = /** @type {HTMLTemplateElement} */ (document.querySelector('#situation'));

/**
 * The card of one situation: its titles, the element, and the jog button.
 * @param {import('../types/teachbox').SituationInfo} info
 * @param {Rm501Teachbox | null} existing the element already in the page, else a new one
 */
function card(info, existing) {
  const fragment = /** @type {DocumentFragment} */ (template.content.cloneNode(true));
  const article = /** @type {HTMLElement} */ (fragment.firstElementChild);
  article.querySelector('h2 .de')?.append(info.title_de);
  article.querySelector('h2 .en')?.append(info.title_en);
  const arm = existing ?? document.createElement('rm501-teachbox');
  arm.setAttribute('situation', info.name);
  arm.setAttribute('panels', 'view,readouts');
  arm.setAttribute('lang', document.documentElement.lang);
  article.querySelector('.slot')?.replaceWith(arm);
  const explanation = /** @type {HTMLElement} */ (article.querySelector('.explanation'));
  /** Shows the core's sentence on what the armed jog will show (in the element's language). */
  const explain = () => {
    explanation.textContent = arm.state()?.situation?.explanation ?? '';
  };
  arm.addEventListener('rm501-ready', explain);
  arm.addEventListener('rm501-move-end', explain);
  new MutationObserver(() => requestAnimationFrame(explain)).observe(arm, { attributes: true, attributeFilter: ['lang'] });
  article.querySelector('.armed')?.addEventListener('click', () => {
    const armed = arm.state()?.situation;
    if (armed) arm.jog(armed.jog);
  });
  article.querySelector('.again')?.addEventListener('click', () => arm.situation(info.name));
  return article;
}

/** Builds the cards once the first element lists the situations. */
async function build() {
  const first = /** @type {Rm501Teachbox} */ (document.querySelector('rm501-teachbox'));
  if (!first.ready) await nextEvent(first, 'rm501-ready');
  const [head, ...rest] = first.situations();
  grid.replaceChildren(card(head, first), ...rest.map((info) => card(info, null)));
}

wireLang();
build();
