// Numbers as the page and the element show them: one writer for both (the core writes its own
// texts the same way: `rm501_teachbox::refusal::number_notation`).

/**
 * `value` with `digits` decimals in a language: "12,5" in German, "12.5" in English, a
 * typographic minus ("−3,0"), no "−0,0" for a value that rounds to zero, and "—" for no value.
 * Shown and spoken alike.
 * @param {'de' | 'en'} lang
 * @param {number | null | undefined} value
 * @param {number} digits
 * @returns {string}
 */
export function formatNumber(lang, value, digits) {
  if (value === null || value === undefined || Number.isNaN(value)) return '—';
  const rounded = Math.abs(value) < 0.5 * 10 ** -digits ? 0 : value;
  const text = rounded.toFixed(digits).replace('-', '\u2212');
  return lang === 'de' ? text.replace('.', ',') : text;
}
