// Press-and-hold of a jog key, shared by the page (web/app.js) and the element
// (web/rm501-teachbox.js): a press shorter than HOLD_DELAY_MS jogs one step when it is released;
// a longer one starts hold-to-jog, which runs until the key is let go.

/** A jog key pressed this long holds (`holdStart`); a shorter press jogs one step. */
export const HOLD_DELAY_MS = 300;

/**
 * What a press drives: the handle of the page, or the element's own calls (which add its refusal
 * events around the handle's).
 * @typedef {{ jog: (name: string) => unknown, holdStart: (name: string) => unknown, holdStop: () => unknown }} JogTarget
 */

/**
 * One key pressed. `holding` once the hold has started; `timer` until then.
 * @typedef {{ name: string, source: string, button: HTMLElement | null, holding: boolean,
 *   timer: ReturnType<typeof setTimeout> | null }} Press
 */

/** The jog key held down, at most one at a time (a second press lets go of the first). */
export class JogPress {
  /** @param {JogTarget} target */
  constructor(target) {
    this.target = target;
    /** @type {Press | null} */
    this.active = null;
  }

  /**
   * @param {string} name a jog key, one of `config().jog_keys`
   * @param {string} source what pressed it (a button or a keyboard key), to release it again
   * @param {HTMLElement | null} [button] marked `pressed` while it is down
   */
  press(name, source, button = null) {
    this.release(false);
    /** @type {Press} */
    const press = { name, source, button, holding: false, timer: null };
    // The hold starts at the next frame after the delay, not in the timer itself: on a slow
    // machine a long frame can queue the key's release behind the timer, and Chromium handles
    // queued input before a frame's callbacks, so a click that was short stays a click (one step).
    press.timer = setTimeout(() => {
      requestAnimationFrame(() => {
        if (this.active !== press) return;
        press.timer = null;
        press.holding = true;
        this.target.holdStart(name);
      });
    }, HOLD_DELAY_MS);
    button?.classList.add('pressed');
    this.active = press;
  }

  /** @param {boolean} [commit] a short press jogs one step; false (pointer left, blur) cancels it */
  release(commit = true) {
    const press = this.active;
    if (!press) return;
    this.active = null;
    press.button?.classList.remove('pressed');
    if (press.timer !== null) {
      clearTimeout(press.timer);
      if (commit) this.target.jog(press.name);
    } else if (press.holding) {
      this.target.holdStop();
    }
  }

  /**
   * Releases the press only if `source` made it (a key's pointerup does not end another key's hold).
   * @param {string} source
   * @param {boolean} [commit]
   */
  releaseSource(source, commit = true) {
    if (this.active?.source === source) this.release(commit);
  }

  /**
   * Wires a jog key button: pointer down presses, up releases (a step or the end of a hold),
   * cancel and leave let go without a step; a click without a pointer (Enter, Space, a screen
   * reader's activation) is one step.
   * @param {HTMLElement} button
   * @param {string} name
   */
  wireButton(button, name) {
    const source = `button:${name}`;
    button.addEventListener('pointerdown', (event) => {
      if (event.button !== 0) return;
      event.preventDefault();
      // Touch captures the pointer implicitly; release it so sliding off the key stops the jog.
      if (button.hasPointerCapture?.(event.pointerId)) button.releasePointerCapture(event.pointerId);
      this.press(name, source, button);
    });
    button.addEventListener('pointerup', () => this.releaseSource(source, true));
    button.addEventListener('pointercancel', () => this.releaseSource(source, false));
    button.addEventListener('pointerleave', () => this.releaseSource(source, false));
    button.addEventListener('contextmenu', (event) => event.preventDefault());
    button.addEventListener('click', (event) => {
      if (event.detail === 0) this.target.jog(name);
    });
  }
}
