// @ts-check
// slide.html: a view-only arm that plays a scripted jog sequence through the element's methods,
// each step waiting for the element's `rm501-move-end` before the next.

import { nextEvent, sleep, wireLang } from './common.js';

/**
 * The script: what each step does (an element method) and which list item it lights up.
 * @type {{ item: number, run: (arm: import('../rm501-teachbox.js').Rm501Teachbox) => string | null }[]}
 */
const SCRIPT = [
  { item: 0, run: (arm) => arm.setMode('joint') ?? arm.setStep(10) ?? arm.jog('j1+') },
  { item: 0, run: (arm) => arm.jog('j1+') },
  { item: 0, run: (arm) => arm.jog('j1-') },
  { item: 0, run: (arm) => arm.jog('j1-') },
  { item: 1, run: (arm) => arm.jog('j2+') },
  { item: 1, run: (arm) => arm.jog('j3-') },
  { item: 2, run: (arm) => arm.setMode('xyz') ?? arm.setStep(20) ?? arm.jog('y+') },
  { item: 2, run: (arm) => arm.jog('y+') },
  { item: 2, run: (arm) => arm.jog('z+') },
  { item: 2, run: (arm) => arm.jog('x-') },
  { item: 3, run: (arm) => arm.home() },
];

const arm = /** @type {import('../rm501-teachbox.js').Rm501Teachbox} */ (document.querySelector('rm501-teachbox'));
const items = [...document.querySelectorAll('.slide ol li')];
const play = /** @type {HTMLButtonElement} */ (document.querySelector('#play'));
let playing = true;

/** Plays the script again and again while `playing`; a refused step is skipped. */
async function loop() {
  if (!arm.ready) await nextEvent(arm, 'rm501-ready');
  for (;;) {
    for (const step of SCRIPT) {
      while (!playing) await nextEvent(play, 'click');
      items.forEach((item, i) => item.classList.toggle('now', i === step.item));
      const moved = nextEvent(arm, 'rm501-move-end');
      if (step.run(arm) === null) await moved;
      await sleep(500);
    }
  }
}

wireLang();
play.addEventListener('click', () => {
  playing = !playing;
  play.setAttribute('aria-pressed', String(!playing));
});
loop();
