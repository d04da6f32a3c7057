// @ts-check
// Deep links: the page's state in the URL fragment, e.g.
//   #joints=10,60,-60,-60,0&mode=xyz&step=10&lang=de&view=top&situation=antiparallel
//    &correction=literal&backend=webgl2&doc=1.<compressed document>
// This module only reads and writes the text (pure, no page, no handle): what each part means is
// checked by the core when the page applies it (`placeAt`, `setStep`, `situation`, …), and a
// part refused there is reported like a part refused here.
//
// The document travels compressed: an LZ77 coder of its UTF-8 bytes in base64url, prefixed with
// the format version (`1.`). It is synchronous, so `link()` can return a whole URL at once.

/** The parts a link can carry, in the order they are written. */
export const LINK_PARTS = /** @type {const} */ (['joints', 'mode', 'step', 'lang', 'view', 'situation', 'correction', 'backend', 'doc']);

/** @typedef {typeof LINK_PARTS[number]} LinkPart */

/**
 * What a fragment asks for (each part only when present and well-formed).
 * @typedef {{
 *   joints?: number[],
 *   mode?: string,
 *   step?: number,
 *   lang?: string,
 *   view?: string,
 *   situation?: string,
 *   correction?: string,
 *   backend?: string,
 *   doc?: string,
 * }} LinkState
 */

/**
 * A part of the fragment that was not used, with why (`reason` is a key of the page's texts:
 * `link_unknown`, `link_malformed`, `link_duplicate`, or a refusal sentence of the core).
 * @typedef {{ part: string, value: string, reason: string }} IgnoredPart
 */

/** Longest fragment read (a document of 629 positions compresses to well below this). */
export const MAX_FRAGMENT_CHARS = 200_000;
/** Longest document a link carries, characters once decompressed. */
export const MAX_DOC_CHARS = 1_000_000;

/** The choices of the parts that are words (the core's names; checked again by the core). */
const WORDS = {
  mode: ['joint', 'xyz', 'tool'],
  lang: ['de', 'en'],
  view: ['perspective', 'top', 'front', 'side'],
  correction: ['corrected', 'literal'],
  backend: ['webgpu', 'webgl2'],
};

/** A situation's name: lowercase words with hyphens (the core knows which exist). */
const SITUATION_NAME = /^[a-z][a-z0-9-]{0,40}$/;
/** A number as a link writes it: no exponent tricks, no hex, no spaces. */
const NUMBER = /^-?(\d+(\.\d*)?|\.\d+)$/;

/**
 * Reads a fragment (`#a=1&b=2`, with or without the `#`).
 * @param {string} fragment
 * @returns {{ state: LinkState, ignored: IgnoredPart[] }}
 */
export function parseFragment(fragment) {
  /** @type {LinkState} */
  const state = {};
  /** @type {IgnoredPart[]} */
  const ignored = [];
  let text = fragment.startsWith('#') ? fragment.slice(1) : fragment;
  if (text === '') return { state, ignored };
  if (text.length > MAX_FRAGMENT_CHARS) {
    ignored.push({ part: '#', value: `${text.slice(0, 40)}…`, reason: 'link_too_long' });
    return { state, ignored };
  }
  /** @type {Set<string>} */
  const seen = new Set();
  for (const piece of text.split('&')) {
    if (piece === '') continue;
    const eq = piece.indexOf('=');
    const rawKey = eq < 0 ? piece : piece.slice(0, eq);
    const rawValue = eq < 0 ? '' : piece.slice(eq + 1);
    const key = decodePiece(rawKey);
    const value = decodePiece(rawValue);
    if (key === null || value === null) {
      ignored.push({ part: shorten(rawKey), value: shorten(rawValue), reason: 'link_malformed' });
      continue;
    }
    if (!isPart(key)) {
      ignored.push({ part: shorten(key), value: shorten(value), reason: 'link_unknown' });
      continue;
    }
    if (seen.has(key)) {
      ignored.push({ part: key, value: shorten(value), reason: 'link_duplicate' });
      continue;
    }
    seen.add(key);
    if (!readPart(state, key, value)) ignored.push({ part: key, value: shorten(value), reason: 'link_malformed' });
  }
  return { state, ignored };
}

/**
 * Writes `state` as a fragment (with the `#`; empty parts are left out).
 * @param {LinkState} state
 * @returns {string}
 */
export function formatFragment(state) {
  /** @type {string[]} */
  const pieces = [];
  for (const part of LINK_PARTS) {
    const value = state[part];
    if (value === undefined) continue;
    let text;
    if (part === 'joints') text = /** @type {number[]} */ (value).map(formatNumber).join(',');
    else if (part === 'step') text = formatNumber(/** @type {number} */ (value));
    else text = String(value);
    pieces.push(`${part}=${encodeURIComponent(text).replaceAll('%2C', ',')}`);
  }
  return pieces.length === 0 ? '' : `#${pieces.join('&')}`;
}

/**
 * A number as short as it reads back exactly (at most 9 decimals: a link is for people).
 * @param {number} value
 */
export function formatNumber(value) {
  const rounded = Number(value.toFixed(9));
  return String(Object.is(rounded, -0) ? 0 : rounded);
}

/** @param {string} key @returns {key is LinkPart} */
function isPart(key) {
  return /** @type {readonly string[]} */ (LINK_PARTS).includes(key);
}

/** @param {string} text @returns {string | null} */
function decodePiece(text) {
  try {
    return decodeURIComponent(text.replaceAll('+', ' '));
  } catch {
    return null;
  }
}

/** @param {string} text */
function shorten(text) {
  return text.length > 60 ? `${text.slice(0, 60)}…` : text;
}

/**
 * Puts `value` into `state[key]` when it is well-formed; `false` otherwise.
 * @param {LinkState} state
 * @param {LinkPart} key
 * @param {string} value
 */
function readPart(state, key, value) {
  switch (key) {
    case 'joints': {
      const pieces = value.split(',');
      if (pieces.length !== 5 || !pieces.every((p) => NUMBER.test(p.trim()))) return false;
      state.joints = pieces.map(Number);
      return state.joints.every(Number.isFinite);
    }
    case 'step': {
      if (!NUMBER.test(value)) return false;
      state.step = Number(value);
      return Number.isFinite(state.step);
    }
    case 'situation':
      if (!SITUATION_NAME.test(value)) return false;
      state.situation = value;
      return true;
    case 'doc':
      if (!/^1\.[A-Za-z0-9_-]*$/.test(value)) return false;
      state.doc = value;
      return true;
    default:
      if (!WORDS[key].includes(value)) return false;
      state[key] = value;
      return true;
  }
}

// ---------------------------------------------------------------------------------------------
// The document's compression: LZ77 over UTF-8 bytes, tokens as variable-length integers.
//
// A token starts with a varint `n`: n even → a run of n/2 literal bytes follows; n odd → a copy
// of length (n >> 1) + MIN_MATCH from `distance` bytes back (the next varint, ≥ 1).

const MIN_MATCH = 4;
const MAX_MATCH = 4096;
const WINDOW = 32_768;
const HASH_BITS = 15;

/**
 * The document `text` as a link's `doc` value (`1.` + base64url).
 * @param {string} text
 * @returns {string}
 */
export function compressDocument(text) {
  return `1.${toBase64Url(lz77(new TextEncoder().encode(text)))}`;
}

/**
 * The document text of a `doc` value; throws (with a sentence) when it is not one.
 * @param {string} value
 * @returns {string}
 */
export function decompressDocument(value) {
  if (!value.startsWith('1.')) throw new Error('not a version-1 document');
  const bytes = unlz77(fromBase64Url(value.slice(2)), MAX_DOC_CHARS * 4);
  return new TextDecoder('utf-8', { fatal: true }).decode(bytes);
}

/**
 * @param {Uint8Array} input
 * @returns {Uint8Array}
 */
function lz77(input) {
  /** @type {number[]} */
  const out = [];
  const head = new Int32Array(1 << HASH_BITS).fill(-1);
  const hashAt = (/** @type {number} */ i) =>
    Math.imul((input[i] << 24) | (input[i + 1] << 16) | (input[i + 2] << 8) | input[i + 3], 0x9e3779b1) >>> (32 - HASH_BITS);
  let literalStart = 0;
  let i = 0;
  const flush = (/** @type {number} */ end) => {
    if (end > literalStart) {
      writeVarint(out, (end - literalStart) * 2);
      for (let k = literalStart; k < end; k += 1) out.push(input[k]);
    }
  };
  while (i + MIN_MATCH <= input.length) {
    const h = hashAt(i);
    const candidate = head[h];
    head[h] = i;
    if (candidate >= 0 && i - candidate <= WINDOW) {
      let length = 0;
      const limit = Math.min(MAX_MATCH, input.length - i);
      while (length < limit && input[candidate + length] === input[i + length]) length += 1;
      if (length >= MIN_MATCH) {
        flush(i);
        writeVarint(out, ((length - MIN_MATCH) << 1) | 1);
        writeVarint(out, i - candidate);
        for (let k = i + 1; k < i + length && k + MIN_MATCH <= input.length; k += 1) head[hashAt(k)] = k;
        i += length;
        literalStart = i;
        continue;
      }
    }
    i += 1;
  }
  flush(input.length);
  return Uint8Array.from(out);
}

/**
 * @param {Uint8Array} input
 * @param {number} maxBytes the largest output accepted (a crafted link cannot blow up memory)
 * @returns {Uint8Array}
 */
function unlz77(input, maxBytes) {
  /** @type {number[]} */
  const out = [];
  const at = { i: 0 };
  while (at.i < input.length) {
    const token = readVarint(input, at);
    if (token % 2 === 0) {
      const count = token / 2;
      if (count === 0 || at.i + count > input.length) throw new Error('a literal run past the end');
      for (let k = 0; k < count; k += 1) out.push(input[at.i + k]);
      at.i += count;
    } else {
      const length = (token >>> 1) + MIN_MATCH;
      const distance = readVarint(input, at);
      if (distance < 1 || distance > out.length) throw new Error('a copy from before the start');
      const from = out.length - distance;
      for (let k = 0; k < length; k += 1) out.push(out[from + k]);
    }
    if (out.length > maxBytes) throw new Error('the document is too large');
  }
  return Uint8Array.from(out);
}

/** @param {number[]} out @param {number} value */
function writeVarint(out, value) {
  let v = value;
  while (v >= 0x80) {
    out.push((v & 0x7f) | 0x80);
    v = Math.floor(v / 128);
  }
  out.push(v);
}

/** @param {Uint8Array} input @param {{ i: number }} at */
function readVarint(input, at) {
  let value = 0;
  let scale = 1;
  for (let k = 0; k < 5; k += 1) {
    if (at.i >= input.length) throw new Error('a number cut off');
    const byte = input[at.i];
    at.i += 1;
    value += (byte & 0x7f) * scale;
    if ((byte & 0x80) === 0) return value;
    scale *= 128;
  }
  throw new Error('a number too long');
}

const BASE64URL = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_';

/** @param {Uint8Array} bytes */
function toBase64Url(bytes) {
  let text = '';
  for (let i = 0; i < bytes.length; i += 3) {
    const n = (bytes[i] << 16) | ((bytes[i + 1] ?? 0) << 8) | (bytes[i + 2] ?? 0);
    const chars = Math.min(4, Math.ceil(((bytes.length - i) * 8) / 6));
    for (let k = 0; k < chars; k += 1) text += BASE64URL[(n >> (18 - 6 * k)) & 63];
  }
  return text;
}

/** @param {string} text */
function fromBase64Url(text) {
  if (text.length % 4 === 1) throw new Error('a cut-off base64url text');
  /** @type {number[]} */
  const out = [];
  for (let i = 0; i < text.length; i += 4) {
    const chunk = text.slice(i, i + 4);
    let n = 0;
    for (let k = 0; k < 4; k += 1) {
      const c = k < chunk.length ? BASE64URL.indexOf(chunk[k]) : 0;
      if (c < 0) throw new Error(`not base64url: ${chunk[k]}`);
      n = (n << 6) | c;
    }
    const bytes = chunk.length - 1;
    for (let k = 0; k < bytes; k += 1) out.push((n >> (16 - 8 * k)) & 255);
  }
  return Uint8Array.from(out);
}
