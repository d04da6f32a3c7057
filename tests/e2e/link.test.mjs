// Deep links (web/link.js), without a browser: the fragment's parts read and write back, every
// malformed part is named with why, and the document's compression round-trips any text
// (random documents, every UTF-8 width, the largest document of 629 positions) and refuses a
// crafted value without blowing up.
//
// Run: node tests/e2e/link.test.mjs

import { check, runTests } from './smoke.mjs';
import { compressDocument, decompressDocument, formatFragment, parseFragment, MAX_FRAGMENT_CHARS } from '../../web/link.js';

/** A small deterministic generator (xorshift32), so a failure names its seed. */
function rng(seed) {
  let x = seed >>> 0 || 1;
  return () => {
    x ^= x << 13; x >>>= 0;
    x ^= x >>> 17;
    x ^= x << 5; x >>>= 0;
    return x / 2 ** 32;
  };
}

/** A document like the page's: numbered positions with names and joints, and program lines. */
function document(random, positions, lines) {
  return JSON.stringify({
    format: 'rm501-teachbox-document',
    version: 1,
    tool_mm: 215,
    positions: Array.from({ length: positions }, (_, k) => ({
      number: k + 1,
      name: random() < 0.5 ? null : `P${k} Greifer ✓ ${'ü'.repeat(Math.floor(random() * 3))}`,
      joints_deg: Array.from({ length: 5 }, () => Math.round((random() * 300 - 150) * 1e6) / 1e6),
    })),
    program: Array.from({ length: lines }, (_, k) => `${(k + 1) * 10} MO ${1 + Math.floor(random() * positions || 1)}`),
  });
}

await runTests([
  ['every_part_reads_and_writes_back', async () => {
    const state = { joints: [10, 60.5, -60, -60.25, 0], mode: 'xyz', step: 2.5, lang: 'en', view: 'top', situation: 'antiparallel', correction: 'literal', backend: 'webgl2', doc: compressDocument('{"a":1}') };
    const fragment = formatFragment(state);
    check(fragment.startsWith('#joints=10,60.5,-60,-60.25,0&mode=xyz&step=2.5&lang=en&view=top'), `written: ${fragment}`);
    const read = parseFragment(fragment);
    check(read.ignored.length === 0, `nothing ignored: ${JSON.stringify(read.ignored)}`);
    check(JSON.stringify(read.state) === JSON.stringify(state), `read back: ${JSON.stringify(read.state)}`);
    check(formatFragment({}) === '' && parseFragment('').ignored.length === 0 && parseFragment('#').ignored.length === 0, 'an empty link is nothing');
  }],

  ['malformed_parts_are_named_and_the_rest_is_used', async () => {
    const cases = [
      ['joints=1,2,3', 'joints', 'link_malformed'],
      ['joints=1,2,3,4,x', 'joints', 'link_malformed'],
      ['joints=1,2,3,4,1e400', 'joints', 'link_malformed'],
      ['joints=NaN,0,0,0,0', 'joints', 'link_malformed'],
      ['joints=0x10,0,0,0,0', 'joints', 'link_malformed'],
      ['mode=fly', 'mode', 'link_malformed'],
      ['step=', 'step', 'link_malformed'],
      ['step=Infinity', 'step', 'link_malformed'],
      ['lang=fr', 'lang', 'link_malformed'],
      ['view=under', 'view', 'link_malformed'],
      ['situation=<b>x</b>', 'situation', 'link_malformed'],
      ['correction=maybe', 'correction', 'link_malformed'],
      ['backend=metal', 'backend', 'link_malformed'],
      ['doc=2.abc', 'doc', 'link_malformed'],
      ['doc=1.a b', 'doc', 'link_malformed'],
      ['colour=red', 'colour', 'link_unknown'],
      ['mode=%E0%A4%A', 'mode', 'link_malformed'],
      ['mode=xyz&mode=joint', 'mode', 'link_duplicate'],
    ];
    for (const [text, part, reason] of cases) {
      const good = part === 'view' ? 'lang=de' : 'view=top';
      const read = parseFragment(`#${text}&${good}`);
      check(read.state.lang === 'de' || read.state.view === 'top', `${text}: the good part is used`);
      check(read.ignored.length === 1 && read.ignored[0].part === part && read.ignored[0].reason === reason,
        `${text}: ${JSON.stringify(read.ignored)}`);
    }
    const huge = parseFragment(`#doc=1.${'A'.repeat(MAX_FRAGMENT_CHARS)}`);
    check(huge.ignored.length === 1 && huge.ignored[0].reason === 'link_too_long' && Object.keys(huge.state).length === 0, 'a too long link is refused whole');
    const named = parseFragment(`#${'x'.repeat(500)}=1`);
    check(named.ignored[0].part.length <= 61, 'a long name is shortened in the message');
  }],

  ['the_document_round_trips_and_compresses', async () => {
    let worst = 0;
    for (let seed = 1; seed <= 200; seed += 1) {
      const random = rng(seed);
      const text = document(random, Math.floor(random() * 40), Math.floor(random() * 30));
      const packed = compressDocument(text);
      check(/^1\.[A-Za-z0-9_-]*$/.test(packed), `seed ${seed}: URL-safe`);
      check(decompressDocument(packed) === text, `seed ${seed}: round trip`);
      worst = Math.max(worst, packed.length / Math.max(1, text.length));
    }
    // Texts of every UTF-8 width, runs, and the edge lengths around the minimum match.
    for (const text of ['', 'a', 'abc', 'abcd', 'aaaaaaaaaaaaaaaaaaaa', 'ä€𝄞'.repeat(50), '\u0000\u007f\u0080\u07ff\u0800\uffff']) {
      check(decompressDocument(compressDocument(text)) === text, `round trip of ${JSON.stringify(text.slice(0, 20))}`);
    }
    const big = document(rng(7), 629, 1000);
    const packed = compressDocument(big);
    check(decompressDocument(packed) === big, 'the largest document round-trips');
    const ratio = big.length / packed.length;
    console.log(`measure: 629 positions + 1000 lines: ${big.length} chars → ${packed.length} in the link (${ratio.toFixed(2)}×)`);
    // Taught angles are full-precision numbers (their digits hardly compress without an entropy
    // coder); the names, keys and program lines do.
    check(ratio > 1.2, `the document is compressed: ${ratio.toFixed(2)}×`);
    const typical = document(rng(11), 20, 30);
    const typicalPacked = compressDocument(typical);
    console.log(`measure: 20 positions + 30 lines: ${typical.length} chars → ${typicalPacked.length} in the link`);
    check(packed.length < MAX_FRAGMENT_CHARS, 'the largest document fits in a link');
  }],

  ['a_crafted_document_value_is_refused_not_obeyed', async () => {
    for (const bad of ['1.', '1.A', '1.____', '1.AAAA', '1.' + 'B'.repeat(9), '1.gYCAgIAB']) {
      let threw = false;
      try {
        const text = decompressDocument(bad);
        // A value that happens to decode is text, never more than the limit.
        check(typeof text === 'string', 'decoded to text');
      } catch (error) {
        threw = typeof error.message === 'string' && error.message.length > 0;
        check(threw, `a sentence for ${bad}`);
      }
    }
    // A copy token that would expand far beyond the limit: refused before memory is spent.
    const bomb = Uint8Array.from([2, 0x61, ...[0xff, 0xff, 0x03, 1].flatMap((b) => [b]), ...Array(2000).fill([0xff, 0xff, 0x03, 1]).flat()]);
    let text = '1.';
    const alphabet = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_';
    for (let i = 0; i < bomb.length; i += 3) {
      const n = (bomb[i] << 16) | ((bomb[i + 1] ?? 0) << 8) | (bomb[i + 2] ?? 0);
      const chars = Math.min(4, Math.ceil(((bomb.length - i) * 8) / 6));
      for (let k = 0; k < chars; k += 1) text += alphabet[(n >> (18 - 6 * k)) & 63];
    }
    let refused = '';
    try {
      decompressDocument(text);
    } catch (error) {
      refused = error.message;
    }
    check(refused.includes('too large'), `an expanding value is refused: ${refused}`);
  }],
]);
