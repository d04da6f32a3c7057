// @ts-check
// Shared by the example pages: the page language (German or English: `?lang=`, else the
// browser's) on <html lang> and on every <rm501-teachbox>, and the switch between the two.

/** @typedef {'de' | 'en'} Lang */

/** @returns {Lang} the language the page opens in */
export function initialLang() {
  const asked = new URLSearchParams(location.search).get('lang');
  if (asked === 'de' || asked === 'en') return asked;
  return navigator.language.toLowerCase().startsWith('de') ? 'de' : 'en';
}

/**
 * Sets the page's and every element's language.
 * @param {Lang} lang
 */
export function setPageLang(lang) {
  document.documentElement.lang = lang;
  for (const element of document.querySelectorAll('rm501-teachbox')) element.setAttribute('lang', lang);
  // The switch names the other language, in that language.
  const toggle = document.querySelector('#lang-toggle');
  if (toggle) {
    toggle.textContent = lang === 'de' ? 'English' : 'Deutsch';
    toggle.setAttribute('lang', lang === 'de' ? 'en' : 'de');
  }
}

/** Applies the initial language and wires the `#lang-toggle` button. */
export function wireLang() {
  setPageLang(initialLang());
  document.querySelector('#lang-toggle')?.addEventListener('click', () => {
    setPageLang(document.documentElement.lang === 'de' ? 'en' : 'de');
  });
}

/**
 * Resolves with the event's detail the next time `element` fires `type`.
 * @param {EventTarget} element
 * @param {string} type
 * @returns {Promise<any>}
 */
export function nextEvent(element, type) {
  return new Promise((resolve) => {
    element.addEventListener(type, (event) => resolve(/** @type {CustomEvent} */ (event).detail), { once: true });
  });
}

/**
 * Resolves after `ms` milliseconds.
 * @param {number} ms
 */
export function sleep(ms) {
  return new Promise((resolve) => setTimeout(resolve, ms));
}
