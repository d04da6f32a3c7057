// @ts-check
// compare.html: two elements at the same pose, one applying the task's Δ formula as written
// (`correction="literal"`), one corrected; each key of the page's pad jogs both.

import { wireLang } from './common.js';

const arms = [...document.querySelectorAll('rm501-teachbox')];

wireLang();
for (const button of document.querySelectorAll('[data-jog]')) {
  button.addEventListener('click', () => {
    const key = button.getAttribute('data-jog') ?? '';
    for (const arm of arms) arm.jog(key);
  });
}
document.querySelector('#home')?.addEventListener('click', () => {
  for (const arm of arms) arm.placeAt([0, 60, -60, -60, 15]);
});
