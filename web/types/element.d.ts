// The embeddable element's tag (web/rm501-teachbox.js), so `document.querySelector('rm501-teachbox')`
// and `document.createElement('rm501-teachbox')` are typed in the example pages.

import type { Rm501Teachbox } from '../rm501-teachbox.js';

declare global {
  interface HTMLElementTagNameMap {
    'rm501-teachbox': Rm501Teachbox;
  }
}
