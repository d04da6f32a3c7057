// @ts-check
// compare.html: two elements in the same situation, one applying the task's Δ formula as written
// (`correction="literal"`), one corrected; the page's keys jog both, the menu sets both up.

import { nextEvent, wireLang } from './common.js';

/** @typedef {import('../rm501-teachbox.js').Rm501Teachbox} Rm501Teachbox */

const arms = [...document.querySelectorAll('rm501-teachbox')];
const menu = /** @type {HTMLSelectElement} */ (document.querySelector('#situation'));

/** Fills the situation menu in the page's language, keeping the choice. */
function fillMenu() {
  const chosen = menu.value || arms[0].getAttribute('situation') || '';
  const de = document.documentElement.lang === 'de';
  menu.replaceChildren(...arms[0].situations().map((info) => new Option(de ? info.title_de : info.title_en, info.name, false, info.name === chosen)));
}

/** Sets both arms up in the chosen situation (again, when it is the same). */
function setUp() {
  for (const arm of arms) {
    if (arm.getAttribute('situation') === menu.value) arm.situation(/** @type {import('../types/teachbox').SituationName} */ (menu.value));
    else arm.setAttribute('situation', menu.value);
  }
}

wireLang();
for (const button of document.querySelectorAll('[data-jog]')) {
  button.addEventListener('click', () => {
    const key = button.getAttribute('data-jog') ?? '';
    for (const arm of arms) arm.jog(key);
  });
}
document.querySelector('#armed')?.addEventListener('click', () => {
  for (const arm of arms) {
    const armed = arm.state()?.situation;
    if (armed) arm.jog(armed.jog);
  }
});
document.querySelector('#again')?.addEventListener('click', setUp);
menu.addEventListener('change', setUp);
document.querySelector('#lang-toggle')?.addEventListener('click', fillMenu);
if (!arms[0].ready) await nextEvent(arms[0], 'rm501-ready');
fillMenu();
