// @ts-check
// The document survives a reload, a second tab, a full or blocked localStorage and corrupt data
// (docs/STORAGE.md has the keys, the format and the rules).
//
// The whole document (tool length, positions, program) is kept in localStorage as `documentJson()`
// under DOCUMENT_KEY, written by one `setItem` (atomic: another tab sees the old text or the new
// one, never a part) and restored with `loadDocument`. Positions saved by the older page
// (POSITIONS_KEY: `[{name, joints_deg}]`, no numbers) are taken over once, through
// `definePosition`, when DOCUMENT_KEY does not exist yet; that key is left in place and not read
// again.
//
// Before each write the stored text is read: when another tab changed it since this tab last read
// or wrote it, the three are merged (the last common text, this tab's document, the stored one):
// positions by number, the program and the tool length as a whole. What only one side changed is
// taken from that side; when both changed the same thing differently, this tab (the later writer)
// wins and the stored text it replaces is kept aside, whole, under a numbered conflict key named in
// a message in both tabs. The `storage` event makes the other tab load the merged document at its
// next frame, never while a move or a program runs there (deferred until it is idle).
//
// Nothing is overwritten that was not read in full and kept aside first: a stored text the core
// refuses, or that is no document at all, is copied to the first free numbered key (never over an
// earlier copy) before anything replaces it; when even that copy fails, the page does not write
// (read-only) and says so. Every message goes to the status line, the note of the teach-in card and
// `window.rm501Storage` (for tests and scripts); a full or blocked storage also offers a download.

/** @typedef {import('./types/handle').TeachboxHandle} TeachboxHandle */
/** @typedef {import('./types/teachbox').PageState} PageState */
/** @typedef {import('./types/teachbox').Lang} Lang */
/** @typedef {import('./i18n.js').TextKey} TextKey */
/** @typedef {import('./i18n.js').Texts} Texts */
/** @typedef {{ [K in TextKey]: Texts[K] extends string ? K : never }[TextKey]} StringKey */

import { fill, isLang, t } from './i18n.js';

export const DOCUMENT_KEY = 'rm501.document.v1';
/** Stored documents the core refused (or that were no document), each kept as it was: `…unrestored`, `…unrestored.2`, … */
export const DOCUMENT_UNRESTORED_KEY = `${DOCUMENT_KEY}.unrestored`;
/** Stored documents a merge of two tabs replaced in part, each kept whole: `…conflict`, `…conflict.2`, … */
export const DOCUMENT_CONFLICT_KEY = `${DOCUMENT_KEY}.conflict`;
/**
 * The stored document's revision, written just before it: `{hash, seen}`, its content's hash and
 * the hashes of the versions it includes (newest first). A tab merges against the newest version
 * both sides include, so a write that had not seen another tab's (localStorage reaches other tabs
 * a moment later) is not taken for a deletion or an undoing of what it had not seen.
 */
export const DOCUMENT_REV_KEY = `${DOCUMENT_KEY}.rev`;
export const POSITIONS_KEY = 'rm501.positions.v1';
/** Saved positions of the older page the core refused, kept, never dropped: `…unrestored`, `…unrestored.2`, … */
export const POSITIONS_UNRESTORED_KEY = `${POSITIONS_KEY}.unrestored`;

const DOCUMENT_FORMAT = 'rm501-teachbox-document';
const CONFLICT_FORMAT = 'rm501-teachbox-conflict';
/** More numbered copies than this under one key and keeping aside gives up (a page gone wrong). */
const MAX_COPIES = 10_000;
/** How many versions a revision names as included, and how many versions a tab keeps to merge against. */
const LINEAGE_MAX = 64;
const HISTORY_MAX = 48;
/** A stored text whose revision does not match waits this long for it (on its way), then merges without a base. */
const REV_WAIT_MS = 1500;

/**
 * A stored position as `documentJson()` writes it.
 * @typedef {{ number: number, name: string | null, joints_deg: number[] }} StoredPosition
 */
/**
 * A stored document as `documentJson()` writes it (the core's format, version 1).
 * @typedef {{ format: string, version: number, tool_mm: number, positions: StoredPosition[], program: string[] }} StoredDocument
 */
/** @typedef {{ hash: string, seen: string[] }} Revision */
/**
 * What a merge of two tabs' documents decided.
 * @typedef {{ doc: StoredDocument, replaced: number[], renamed: { number: number, from: string, to: string }[],
 *   program: boolean, tool: boolean }} Merge
 */
/**
 * A conflict copy (DOCUMENT_CONFLICT_KEY…): the stored text a merge replaced in part, and which parts.
 * @typedef {{ format: string, version: number, at: string, positions: number[],
 *   renamed: { number: number, from: string, to: string }[], program: boolean, tool: boolean, document: string }} ConflictRecord
 */
/**
 * `ok`: saved; `full`: the quota is used up (tried again at the next change); `blocked`: the browser
 * lets the page store nothing (a private window, a policy); `read-only`: a stored text that could not
 * be restored nor kept aside is not written over.
 * @typedef {'ok' | 'full' | 'blocked' | 'read-only'} StorageMode
 */
/** @typedef {'ok' | 'warn' | 'error'} NoteKind */
/** @typedef {{ code: StringKey, text: string, kind: NoteKind }} StorageMessage */
/**
 * What the page gives the store: its note in the teach-in card, its download, and whether the
 * program editor holds a draft the core has not taken (a merged program waits for it).
 * @typedef {{ note: (text: string, kind: NoteKind) => void, download: (name: string, text: string, type: string) => void,
 *   draftPending?: () => boolean }} StorePage
 */

/** The page's language now (set on `<body data-lang>` by `applyLanguage`). */
function pageLang() {
  const lang = document.body?.dataset.lang;
  return isLang(lang) ? lang : 'de';
}

/**
 * A text of i18n.js in the page's language with `{name}` placeholders filled in.
 * @param {StringKey} key
 * @param {Record<string, string | number>} [values]
 */
function text(key, values = {}) {
  return fill(t(pageLang(), key), values);
}

/**
 * A caught value as text.
 * @param {unknown} error
 */
function errorText(error) {
  if (typeof error === 'object' && error !== null && 'message' in error) return String(error.message);
  return String(error);
}

/**
 * At most `max` characters of `value` (a refusal may quote what it refused, which can be huge).
 * @param {string} value
 * @param {number} [max]
 */
function excerpt(value, max = 300) {
  return value.length <= max ? value : `${value.slice(0, max)} …`;
}

/**
 * Whether a storage error is the quota (all browsers' names and codes for it).
 * @param {unknown} error
 */
function isQuota(error) {
  if (!(error instanceof DOMException)) return false;
  return error.name === 'QuotaExceededError' || error.name === 'NS_ERROR_DOM_QUOTA_REACHED' || error.code === 22 || error.code === 1014;
}

/** localStorage, or the error the browser throws when the page may not use it. */
function area() {
  return window.localStorage;
}

/**
 * Keeps `value` under the first free key of `base`, `base.2`, `base.3`, … (an earlier copy is never
 * written over; the same text already kept is not kept twice) and checks that it reads back whole.
 * @param {string} base
 * @param {string} value
 * @returns {string} the key it is kept under
 * @throws the storage's error (quota, blocked), or an Error when it does not read back
 */
function keepAside(base, value) {
  const storage = area();
  for (let n = 1; n <= MAX_COPIES; n += 1) {
    const key = n === 1 ? base : `${base}.${n}`;
    const there = storage.getItem(key);
    if (there === value) return key;
    if (there !== null) continue;
    storage.setItem(key, value);
    if (storage.getItem(key) !== value) throw new Error(`localStorage["${key}"] does not read back what was written`);
    return key;
  }
  throw new Error(`more than ${MAX_COPIES} copies under localStorage["${base}"]`);
}

// ---------------------------------------------------------------------------------------------
// Documents as data: read, compare, merge.

/**
 * The stored text as a document of the core's format, or `null` when it is none (not JSON, another
 * shape). The core checks the rest (ranges, names, program) when it is loaded.
 * @param {string} raw
 * @returns {StoredDocument | null}
 */
export function parseDocument(raw) {
  /** @type {unknown} */
  let value;
  try {
    value = JSON.parse(raw);
  } catch {
    return null;
  }
  if (typeof value !== 'object' || value === null || Array.isArray(value)) return null;
  const doc = /** @type {Record<string, unknown>} */ (value);
  if (doc.format !== DOCUMENT_FORMAT || typeof doc.version !== 'number' || typeof doc.tool_mm !== 'number') return null;
  if (!Array.isArray(doc.positions) || !Array.isArray(doc.program)) return null;
  if (!doc.program.every((line) => typeof line === 'string')) return null;
  const positionsOk = doc.positions.every((p) => {
    if (typeof p !== 'object' || p === null) return false;
    const { number, name, joints_deg: joints } = /** @type {Record<string, unknown>} */ (p);
    return Number.isInteger(number) && (name === null || typeof name === 'string')
      && Array.isArray(joints) && joints.every((j) => typeof j === 'number');
  });
  return positionsOk ? /** @type {StoredDocument} */ (value) : null;
}

/**
 * Positions by number, each as a comparable text (name and angles).
 * @param {StoredDocument | null} doc
 * @returns {Map<number, { key: string, position: StoredPosition }>}
 */
function positionMap(doc) {
  const map = new Map();
  for (const p of doc?.positions ?? []) map.set(p.number, { key: JSON.stringify([p.name ?? null, p.joints_deg]), position: p });
  return map;
}

/**
 * @param {StoredDocument | null} doc
 * @returns {string}
 */
function programKey(doc) {
  return JSON.stringify(doc?.program ?? []);
}

/**
 * Whether two documents say the same (numbers as numbers: "60.0" and 60 are equal).
 * @param {StoredDocument | null} a
 * @param {StoredDocument | null} b
 */
export function sameDocument(a, b) {
  if (a === null || b === null) return a === b;
  if (a.tool_mm !== b.tool_mm || programKey(a) !== programKey(b)) return false;
  const pa = positionMap(a);
  const pb = positionMap(b);
  if (pa.size !== pb.size) return false;
  for (const [number, { key }] of pa) if (pb.get(number)?.key !== key) return false;
  return true;
}

/**
 * A hash of what a document says (tool, program, positions by number): a version's name in revisions.
 * @param {StoredDocument} doc
 */
export function contentHash(doc) {
  const positions = [...doc.positions].sort((a, b) => a.number - b.number).map((p) => [p.number, p.name ?? null, p.joints_deg]);
  const content = JSON.stringify([doc.tool_mm, doc.program, positions]);
  // cyrb53: 53 bits, plenty for telling a tab's few dozen versions apart
  let h1 = 0xdeadbeef;
  let h2 = 0x41c6ce57;
  for (let i = 0; i < content.length; i += 1) {
    const c = content.charCodeAt(i);
    h1 = Math.imul(h1 ^ c, 2654435761);
    h2 = Math.imul(h2 ^ c, 1597334677);
  }
  h1 = Math.imul(h1 ^ (h1 >>> 16), 2246822507) ^ Math.imul(h2 ^ (h2 >>> 13), 3266489909);
  h2 = Math.imul(h2 ^ (h2 >>> 16), 2246822507) ^ Math.imul(h1 ^ (h1 >>> 13), 3266489909);
  return (4294967296 * (2097151 & h2) + (h1 >>> 0)).toString(36);
}

/**
 * @param {string | null} raw
 * @returns {Revision | null}
 */
function parseRevision(raw) {
  if (raw === null) return null;
  try {
    const value = JSON.parse(raw);
    if (typeof value?.hash !== 'string' || !Array.isArray(value.seen)) return null;
    return { hash: value.hash, seen: value.seen.filter((/** @type {unknown} */ h) => typeof h === 'string') };
  } catch {
    return null;
  }
}

/**
 * The hashes of `lists` in order, each once, at most LINEAGE_MAX.
 * @param {...readonly string[]} lists
 */
function lineage(...lists) {
  return [...new Set(lists.flat())].slice(0, LINEAGE_MAX);
}

/**
 * A name not used in `taken`, made from `name`: "pick (2)", "pick (3)", … within `maxChars`.
 * @param {string} name
 * @param {Set<string>} taken
 * @param {number} maxChars
 */
function freeName(name, taken, maxChars) {
  for (let n = 2; ; n += 1) {
    const suffix = ` (${n})`;
    const stem = [...name].slice(0, Math.max(1, maxChars - suffix.length)).join('');
    const candidate = `${stem}${suffix}`;
    if (!taken.has(candidate)) return candidate;
  }
}

/**
 * The three-way merge of two tabs' documents. `base` is the last text both had in common (`null`:
 * none). Positions by number, the program and the tool length as a whole: what one side changed
 * (defined, redefined, renamed, deleted) is taken from it; the same change on both sides is one
 * change; different changes of the same thing keep `mine` (the later writer) and are listed in
 * `replaced` / `program` / `tool`. A definition beats a deletion (nothing defined is lost). A name
 * that ends up on two numbers stays with `mine`'s position; the other one's gets "name (2)"
 * (`renamed`).
 * @param {StoredDocument | null} base
 * @param {StoredDocument} mine
 * @param {StoredDocument} theirs
 * @param {number} [nameMaxChars]
 * @returns {Merge}
 */
export function mergeDocuments(base, mine, theirs, nameMaxChars = 32) {
  const b = positionMap(base);
  const m = positionMap(mine);
  const th = positionMap(theirs);
  /** @type {number[]} */
  const replaced = [];
  /** @type {{ position: StoredPosition, fromTheirs: boolean }[]} */
  const chosen = [];
  const numbers = [...new Set([...m.keys(), ...th.keys()])].sort((x, y) => x - y);
  for (const number of numbers) {
    const bk = b.get(number)?.key;
    const mine1 = m.get(number);
    const theirs1 = th.get(number);
    if (mine1?.key === theirs1?.key) {
      if (mine1) chosen.push({ position: mine1.position, fromTheirs: false });
    } else if (mine1?.key === bk) {
      if (theirs1) chosen.push({ position: theirs1.position, fromTheirs: true });
    } else if (theirs1?.key === bk || !theirs1) {
      if (mine1) chosen.push({ position: mine1.position, fromTheirs: false });
    } else if (!mine1) {
      chosen.push({ position: theirs1.position, fromTheirs: true });
    } else {
      chosen.push({ position: mine1.position, fromTheirs: false });
      replaced.push(number);
    }
  }
  // Names are unique in a document: a clash is between one of mine and one of theirs.
  const taken = new Set(chosen.filter((c) => !c.fromTheirs && c.position.name !== null).map((c) => String(c.position.name)));
  /** @type {Merge['renamed']} */
  const renamed = [];
  const positions = chosen.map(({ position, fromTheirs }) => {
    if (!fromTheirs || position.name === null) return position;
    if (!taken.has(position.name)) {
      taken.add(position.name);
      return position;
    }
    const to = freeName(position.name, taken, nameMaxChars);
    taken.add(to);
    renamed.push({ number: position.number, from: position.name, to });
    return { ...position, name: to };
  });
  /**
   * @template T
   * @param {string} baseKey
   * @param {string} mineKey
   * @param {string} theirsKey
   * @param {T} mineValue
   * @param {T} theirsValue
   * @returns {[T, boolean]} the value and whether both changed it differently
   */
  const pick = (baseKey, mineKey, theirsKey, mineValue, theirsValue) => {
    if (mineKey === theirsKey || theirsKey === baseKey) return [mineValue, false];
    if (mineKey === baseKey) return [theirsValue, false];
    return [mineValue, true];
  };
  const [program, programClash] = pick(programKey(base), programKey(mine), programKey(theirs), mine.program, theirs.program);
  const [tool, toolClash] = pick(String(base?.tool_mm), String(mine.tool_mm), String(theirs.tool_mm), mine.tool_mm, theirs.tool_mm);
  return {
    doc: { format: mine.format, version: mine.version, tool_mm: tool, positions, program: [...program] },
    replaced,
    renamed,
    program: programClash,
    tool: toolClash,
  };
}

/**
 * The parts of a conflict in words: "Position 5, 7 · Programm".
 * @param {{ positions: number[], renamed: { number: number, from: string, to: string }[], program: boolean, tool: boolean }} clash
 */
function clashText(clash) {
  const parts = [];
  if (clash.positions.length > 0) parts.push(text(clash.positions.length === 1 ? 'storage_what_position' : 'storage_what_positions', { list: clash.positions.join(', ') }));
  for (const r of clash.renamed) parts.push(text('storage_what_renamed', { n: r.number, from: r.from, to: r.to }));
  if (clash.program) parts.push(text('storage_what_program'));
  if (clash.tool) parts.push(text('storage_what_tool'));
  return parts.join(' · ');
}

/**
 * @param {string} raw
 * @returns {ConflictRecord | null}
 */
function parseConflict(raw) {
  try {
    const value = JSON.parse(raw);
    if (value?.format !== CONFLICT_FORMAT || typeof value.document !== 'string') return null;
    return {
      format: CONFLICT_FORMAT,
      version: 1,
      at: String(value.at ?? ''),
      positions: Array.isArray(value.positions) ? value.positions.filter(Number.isInteger) : [],
      renamed: Array.isArray(value.renamed) ? value.renamed : [],
      program: value.program === true,
      tool: value.tool === true,
      document: value.document,
    };
  } catch {
    return null;
  }
}

// ---------------------------------------------------------------------------------------------
// Positions of the older page (POSITIONS_KEY), taken over once.

/**
 * A free name for a saved "home" that differs from the built-in one: "home (saved)", "home (saved 2)", …
 * @param {TeachboxHandle} handle
 * @param {string} homeName
 */
function migratedHomeName(handle, homeName) {
  const taken = new Set(handle.state().positions.map((p) => p.name));
  for (let n = 1; ; n += 1) {
    const name = n === 1 ? `${homeName} (saved)` : `${homeName} (saved ${n})`;
    if (!taken.has(name)) return name;
  }
}

/**
 * Restores the older page's saved positions (`[{name, joints_deg}]`) through `definePosition`.
 * @param {TeachboxHandle} handle
 * @param {string} homeName the built-in home position (`config.home_name`)
 * @param {unknown[]} saved the parsed list
 * @returns {{ restored: number, unrestored: unknown[] }}
 */
function restorePositions(handle, homeName, saved) {
  /** @type {unknown[]} */
  const unrestored = [];
  let restored = 0;
  for (const p of saved) {
    // Whatever was saved goes to the core as it is: the core checks the angles (five numbers).
    const entry = typeof p === 'object' && p !== null ? /** @type {{ name?: unknown, joints_deg?: unknown }} */ (p) : null;
    const name = typeof entry?.name === 'string' ? entry.name : null;
    const joints = /** @type {readonly number[]} */ (entry?.joints_deg);
    let refused = name !== null ? handle.definePosition(name, joints) : 'not a position';
    // Before "home" was reserved it could be stored over. The built-in one restores as a no-op; a
    // different saved "home" is kept under another name rather than lost.
    let renamedHome = false;
    if (refused !== null && name?.trim() === homeName) {
      const renamed = migratedHomeName(handle, homeName);
      refused = handle.definePosition(renamed, joints);
      renamedHome = refused === null;
      if (renamedHome) console.info(`rm501: the saved position "${homeName}" differs from the built-in one; restored as "${renamed}"`);
    }
    if (refused !== null) {
      unrestored.push(p);
      console.warn(`rm501: saved position ${JSON.stringify(p)?.slice(0, 200)} not restored: ${refused}`);
    } else if (name?.trim() !== homeName || renamedHome) {
      restored += 1;
    }
  }
  return { restored, unrestored };
}

// ---------------------------------------------------------------------------------------------

/**
 * Whether the handle may load a document now: no move, hold or wait, no program running or paused
 * (a merged document from another tab waits for this).
 * @param {PageState} state
 */
function idle(state) {
  const status = state.program?.status;
  return !state.moving && !state.waiting && !state.holding && status !== 'running' && status !== 'paused';
}

/**
 * What decides whether the document changed: tool length, program lines, positions (not their
 * poses). A frame that hands the same position and line lists as the last one (the page's frame
 * reader keeps them while unchanged) is not walked.
 */
class Signature {
  constructor() {
    /** @type {unknown} */
    this.positions = null;
    /** @type {unknown} */
    this.lines = null;
    this.tool = NaN;
    this.text = '';
  }

  /**
   * @param {PageState} state
   * @returns {string}
   */
  of(state) {
    if (state.positions === this.positions && state.program.lines === this.lines && state.tool_mm === this.tool) return this.text;
    let s = `${state.tool_mm}|${state.program.lines.map((l) => l.text).join('\n')}|`;
    for (const p of state.positions) s += `${p.number}:${p.name ?? ''}:${p.joints_deg.join(',')};`;
    this.positions = state.positions;
    this.lines = state.program.lines;
    this.tool = state.tool_mm;
    this.text = s;
    return s;
  }
}

export class DocumentStore {
  /**
   * @param {TeachboxHandle} handle
   * @param {string} homeName the built-in home position (`config.home_name`)
   * @param {StorePage} page
   */
  constructor(handle, homeName, page) {
    this.handle = handle;
    this.homeName = homeName;
    this.page = page;
    const config = handle.config();
    this.nameMaxChars = config.name_max_chars;
    this.defaultTool = config.tool_default_mm;
    /** @type {string | null} the signature of the state when it was last synced */
    this.signature = null;
    this.signer = new Signature();
    /** @type {string | null} the stored text as this tab last read or wrote it */
    this.stored = null;
    /** @type {Map<string, StoredDocument>} versions the handle's document descends from, by hash, oldest first (one line) */
    this.history = new Map();
    /** @type {string[]} the hashes of the versions the handle's document includes, newest first */
    this.seen = [];
    /** @type {{ text: string, since: number } | null} a stored text whose revision did not match, since when */
    this.mismatch = null;
    /** Another tab wrote (the `storage` event): merge at the next frame. */
    this.external = false;
    /** The stored text holds another tab's changes the handle has not loaded yet (it was busy). */
    this.pendingLoad = false;
    /** The pending load changes the program and waits for the editor's draft to be taken or dropped. */
    this.waitingForDraft = false;
    /** Another tab just said it kept this tab's text aside: the merge that follows says nothing more. */
    this.quietMerge = false;
    /** @type {StorageMode} */
    this.mode = 'ok';
    /** @type {string | null} read-only: the stored text that could not be restored nor kept aside */
    this.unkept = null;
    /** @type {string | null} the stored text last kept as a conflict copy (not kept twice) */
    this.lastConflict = null;
    /** @type {{ text: string, kind: NoteKind } | null} the message for the status line, shown after the next readout */
    this.statusNote = null;
    /** @type {StorageMessage[]} */
    this.messages = [];
    this.noteBox = this.makeNoteBox();
    const store = this;
    Object.assign(window, {
      /** For tests and scripts: the store's mode and what it said (docs/STORAGE.md). */
      rm501Storage: {
        get mode() { return store.mode; },
        get lastMessage() { return store.messages.at(-1)?.text ?? null; },
        get messages() { return store.messages.map((m) => ({ ...m })); },
        keys: { document: DOCUMENT_KEY, revision: DOCUMENT_REV_KEY, unrestored: DOCUMENT_UNRESTORED_KEY, conflict: DOCUMENT_CONFLICT_KEY, positions: POSITIONS_KEY, positionsUnrestored: POSITIONS_UNRESTORED_KEY },
      },
    });
    window.addEventListener('storage', (event) => this.onStorage(event));
  }

  /** The lasting note under the teach-in card's file note: a full, blocked or read-only storage, with a download. */
  makeNoteBox() {
    const box = document.createElement('div');
    box.id = 'storage-note';
    box.className = 'file-note';
    box.hidden = true;
    const words = document.createElement('span');
    const button = document.createElement('button');
    button.type = 'button';
    button.dataset.action = 'storage-download';
    button.dataset.i18n = 'storage_download';
    button.dataset.i18nAttr = 'title:storage_download_title';
    button.textContent = text('storage_download');
    button.title = text('storage_download_title');
    button.addEventListener('click', () => this.download());
    box.append(words, ' ', button);
    const anchor = document.querySelector('#file-note');
    if (anchor) anchor.after(box);
    else document.body.append(box);
    return { box, words };
  }

  /** Offers the document as a download (what is only in memory when the storage fails). */
  download() {
    if (this.handle.hasPanicked()) return;
    this.page.download('rm501-document.json', this.handle.documentJson(), 'application/json');
  }

  /**
   * Says something: the teach-in card's note, the status line (after the next readout), the list in
   * `window.rm501Storage`, and for warnings and errors the console too.
   * @param {StringKey} code
   * @param {Record<string, string | number>} values
   * @param {NoteKind} kind
   */
  say(code, values, kind) {
    /** @type {Record<string, string | number>} */
    const cut = {};
    for (const [name, value] of Object.entries(values)) cut[name] = typeof value === 'string' ? excerpt(value) : value;
    const message = text(code, cut);
    this.messages.push({ code, text: message, kind });
    if (this.messages.length > 100) this.messages.splice(0, this.messages.length - 100);
    if (kind !== 'ok') console.warn(`rm501: ${message}`);
    this.page.note(message, kind);
    this.statusNote = { text: message, kind };
  }

  /**
   * Shows (or hides) the lasting note of the storage's mode.
   * @param {string | null} message
   */
  showMode(message) {
    const { box, words } = this.noteBox;
    box.hidden = message === null;
    words.textContent = message ?? '';
    box.dataset.kind = this.mode === 'read-only' ? 'error' : 'warn';
  }

  /** Writes the pending message into the status line (the readouts wrote theirs this frame). */
  flushStatus() {
    const note = this.statusNote;
    if (!note) return;
    this.statusNote = null;
    const line = document.querySelector('#status-text');
    const status = document.querySelector('#status');
    if (!line || !status) return;
    line.textContent = note.text;
    status.classList.toggle('error', note.kind === 'error');
    status.classList.toggle('note', note.kind !== 'error');
  }

  /**
   * A write or read failed: full (quota) or blocked; said once per episode, tried again at the next change.
   * @param {unknown} error
   */
  failed(error) {
    const mode = isQuota(error) ? 'full' : 'blocked';
    if (this.mode !== mode) {
      this.mode = mode;
      const code = mode === 'full' ? 'storage_full' : 'storage_blocked';
      this.say(code, { error: errorText(error) }, mode === 'full' ? 'error' : 'warn');
      this.showMode(text(code, { error: excerpt(errorText(error)) }));
    } else if (mode === 'full') {
      // Still full: the card's note stays in view (the status line moved on).
      this.page.note(text('storage_full', { error: excerpt(errorText(error)) }), 'error');
    }
  }

  /** A write succeeded: a full or blocked storage works again. */
  recovered() {
    if (this.mode === 'full' || this.mode === 'blocked') {
      this.mode = 'ok';
      this.showMode(null);
      this.say('storage_saved_again', {}, 'ok');
    }
  }

  /**
   * Remembers a version the handle's document descends from (to merge against later).
   * @param {StoredDocument} doc
   * @returns {string} its hash
   */
  remember(doc) {
    const hash = contentHash(doc);
    this.history.delete(hash);
    this.history.set(hash, doc);
    for (const old of this.history.keys()) {
      if (this.history.size <= HISTORY_MAX) break;
      this.history.delete(old);
    }
    return hash;
  }

  /**
   * Writes the whole document in one `setItem`, its revision (`seen`: what it includes) just before.
   * A failure leaves the stored document as it was (and its revision, as far as the storage lets).
   * @param {string} value
   * @param {StoredDocument} doc
   * @param {string[]} seen
   * @returns {boolean} whether it was written
   */
  write(value, doc, seen) {
    /** @type {string | null} */
    let before = null;
    try {
      before = area().getItem(DOCUMENT_REV_KEY);
      area().setItem(DOCUMENT_REV_KEY, JSON.stringify({ hash: contentHash(doc), seen }));
    } catch (error) {
      this.failed(error);
      return false;
    }
    try {
      area().setItem(DOCUMENT_KEY, value);
    } catch (error) {
      try {
        if (before === null) area().removeItem(DOCUMENT_REV_KEY);
        else area().setItem(DOCUMENT_REV_KEY, before);
      } catch {
        // a revision that does not match is waited for, then merged without a base
      }
      this.failed(error);
      return false;
    }
    this.stored = value;
    this.recovered();
    return true;
  }

  /**
   * Writes the handle's own document (it includes what the handle has seen).
   * @param {string} mineText
   * @param {StoredDocument} mine
   * @param {readonly string[]} [also] versions it includes besides (a stored text it was merged with)
   */
  writeMine(mineText, mine, also = []) {
    const hash = contentHash(mine);
    const seen = lineage([hash], this.seen, also);
    if (!this.write(mineText, mine, seen)) return false;
    this.remember(mine);
    this.seen = seen;
    return true;
  }

  /**
   * Keeps a stored text that cannot be used aside; when that fails the page goes read-only.
   * @param {string} raw
   * @param {string} why
   * @returns {string | null} the key it is kept under
   */
  keepUnrestored(raw, why) {
    try {
      const key = keepAside(DOCUMENT_UNRESTORED_KEY, raw);
      if (this.unkept !== null) {
        this.unkept = null;
        this.mode = 'ok';
        this.showMode(null);
      }
      return key;
    } catch (error) {
      if (this.mode !== 'read-only') {
        this.mode = 'read-only';
        const values = { key: DOCUMENT_KEY, error: excerpt(why), reason: excerpt(errorText(error)) };
        this.say('storage_read_only', values, 'error');
        this.showMode(text('storage_read_only', values));
      }
      this.unkept = raw;
      return null;
    }
  }

  /** Restores the saved document, or takes over the older page's positions once. */
  restore() {
    /** @type {string | null} */
    let raw = null;
    /** @type {string | null} */
    let old = null;
    try {
      raw = area().getItem(DOCUMENT_KEY);
      if (raw === null) old = area().getItem(POSITIONS_KEY);
    } catch (error) {
      // Storage blocked (a private window, a policy): the page works, nothing survives a reload.
      this.failed(error);
      this.rememberHandle([]);
      return;
    }
    this.stored = raw;
    if (raw !== null) {
      const refused = this.handle.loadDocument(raw);
      this.handle.clearMessage();
      if (refused === null) {
        /** @type {Revision | null} */
        let rev = null;
        try {
          rev = parseRevision(area().getItem(DOCUMENT_REV_KEY));
        } catch {
          rev = null;
        }
        const loaded = this.rememberHandle([]);
        this.seen = rev && rev.hash === loaded ? lineage([loaded], rev.seen) : [loaded];
        return;
      }
      this.rememberHandle([]);
      const key = this.keepUnrestored(raw, refused);
      if (key !== null) this.say('storage_restore_failed', { key, error: refused }, 'error');
      return;
    }
    // The older page's positions are this tab's changes (made on the empty document).
    this.rememberHandle([]);
    if (old === null) return;
    /** @type {unknown} */
    let saved = null;
    try {
      saved = JSON.parse(old);
    } catch {
      saved = null;
    }
    if (!Array.isArray(saved)) {
      let aside = null;
      try {
        aside = keepAside(POSITIONS_UNRESTORED_KEY, old);
      } catch {
        // it stays under its own key, which is never written
      }
      this.say('storage_old_unreadable', { key: POSITIONS_KEY, aside: aside ?? POSITIONS_KEY }, 'warn');
      return;
    }
    const { restored, unrestored } = restorePositions(this.handle, this.homeName, saved);
    this.handle.clearMessage();
    if (unrestored.length > 0) {
      let aside = POSITIONS_KEY;
      try {
        aside = keepAside(POSITIONS_UNRESTORED_KEY, JSON.stringify(unrestored));
      } catch {
        // they stay under the old key, which is never written
      }
      this.say('storage_migrated_some', { n: restored, m: unrestored.length, key: aside }, 'warn');
    } else if (restored > 0) {
      this.say('storage_migrated', { n: restored }, 'ok');
    }
  }

  /**
   * Remembers the handle's document as it is now, a version it includes.
   * @param {readonly string[]} also
   * @returns {string} its hash
   */
  rememberHandle(also) {
    const doc = parseDocument(this.handle.documentJson());
    if (doc === null) return '';
    const hash = this.remember(doc);
    this.seen = lineage([hash], this.seen, also);
    return hash;
  }

  /** @param {StorageEvent} event */
  onStorage(event) {
    try {
      if (event.storageArea !== area()) return;
    } catch {
      return;
    }
    if (event.key === DOCUMENT_KEY || event.key === null) {
      this.external = true;
      return;
    }
    // Another tab kept this tab's last text aside in a merge: say which parts it replaced.
    if (event.key.startsWith(DOCUMENT_CONFLICT_KEY) && event.newValue !== null) {
      const record = parseConflict(event.newValue);
      if (record && this.stored !== null && record.document === this.stored) {
        this.say('storage_conflict_theirs', { what: clashText(record), key: event.key }, 'warn');
        this.quietMerge = true;
      }
    }
  }

  /**
   * Saves the document when it changed (or always, `force`), merging another tab's changes; loads
   * them into the handle when it is idle. Called after the readouts of every frame.
   * @param {PageState} state
   * @param {boolean} [force]
   */
  save(state, force = false) {
    const signature = this.signer.of(state);
    const loadable = this.pendingLoad && idle(state) && !(this.waitingForDraft && this.page.draftPending?.());
    // A full or blocked storage is tried again at each change (quietly: said once).
    if (force || this.external || signature !== this.signature || loadable) {
      this.signature = signature;
      this.sync(state);
    }
    this.flushStatus();
  }

  /** @param {PageState} state */
  sync(state) {
    this.external = false;
    /** @type {string | null} */
    let now;
    try {
      now = area().getItem(DOCUMENT_KEY);
    } catch (error) {
      this.failed(error);
      return;
    }
    const mineText = this.handle.documentJson();
    const mine = parseDocument(mineText);
    if (mine === null) return; // the core writes its own format: never
    if (this.unkept !== null) {
      // Read-only: write nothing until the text that could not be restored is kept aside.
      if (now !== this.unkept) {
        // Replaced meanwhile (by another tab that kept it): nothing left to protect here.
        this.unkept = null;
        this.mode = 'ok';
        this.showMode(null);
      } else {
        const key = this.keepUnrestored(now, '');
        if (key === null) return;
        this.say('storage_kept_now', { key }, 'ok');
      }
    }
    if (now === this.stored && !this.pendingLoad) {
      // Nobody else wrote: this tab's document goes in when it differs (an empty one is not
      // written where nothing is stored: nothing to keep, and a full storage says nothing yet).
      if (now === mineText) return;
      if (now !== null && sameDocument(parseDocument(now), mine)) return;
      if (now === null && mine.positions.length === 0 && mine.program.length === 0 && mine.tool_mm === this.defaultTool) return;
      this.writeMine(mineText, mine);
      return;
    }
    if (now === null) {
      // The key was removed (storage cleared): nothing is deleted by that, this tab writes its document.
      this.writeMine(mineText, mine);
      return;
    }
    const theirs = parseDocument(now);
    if (theirs === null) {
      // Something else wrote what is no document: keep it aside, then this tab's document goes in.
      const key = this.keepUnrestored(now, text('storage_not_a_document'));
      if (key === null) return;
      this.say('storage_foreign_kept', { key: DOCUMENT_KEY, aside: key }, 'warn');
      this.writeMine(mineText, mine);
      return;
    }
    // The base: the newest version both the stored text and this tab's document include.
    /** @type {Revision | null} */
    let rev = null;
    try {
      rev = parseRevision(area().getItem(DOCUMENT_REV_KEY));
    } catch {
      rev = null;
    }
    const theirHash = contentHash(theirs);
    /** @type {StoredDocument | null} */
    let base = null;
    /** @type {string[]} */
    let theirSeen = [theirHash];
    if (rev && rev.hash === theirHash) {
      this.mismatch = null;
      theirSeen = lineage([theirHash], rev.seen);
      // This tab's versions form one line (each includes the ones before): the newest of them that
      // the stored text includes is the last common one.
      const included = new Set(theirSeen);
      for (const [hash, doc] of [...this.history].reverse()) {
        if (included.has(hash)) {
          base = doc;
          break;
        }
      }
    } else {
      // Its revision is on its way (written just before it, by a third tab after it), or its
      // writer keeps none: wait a moment, then merge without a base (nothing is taken as deleted).
      if (this.mismatch?.text !== now) this.mismatch = { text: now, since: performance.now() };
      if (performance.now() - this.mismatch.since < REV_WAIT_MS) {
        this.external = true;
        return;
      }
    }
    const merge = mergeDocuments(base, mine, theirs, this.nameMaxChars);
    const clash = merge.replaced.length > 0 || merge.renamed.length > 0 || merge.program || merge.tool;
    /** @type {string | null} */
    let conflictKey = null;
    if (clash && this.lastConflict !== now) {
      /** @type {ConflictRecord} */
      const record = {
        format: CONFLICT_FORMAT, version: 1, at: new Date().toISOString(),
        positions: merge.replaced, renamed: merge.renamed, program: merge.program, tool: merge.tool, document: now,
      };
      try {
        conflictKey = keepAside(DOCUMENT_CONFLICT_KEY, JSON.stringify(record));
        this.lastConflict = now;
      } catch (error) {
        // Not kept aside: the stored text is not written over (tried again at the next change).
        this.failed(error);
        return;
      }
    }
    const sayClash = () => {
      if (conflictKey !== null) {
        this.say('storage_conflict_mine', { what: clashText({ ...merge, positions: merge.replaced }), key: conflictKey }, 'warn');
      }
    };
    if (sameDocument(merge.doc, mine)) {
      // Nothing of theirs to take over: this tab's document goes in (it includes theirs now).
      if (sameDocument(mine, theirs)) {
        this.stored = now;
        this.remember(mine);
        this.seen = lineage(this.seen, theirSeen);
      } else if (!this.writeMine(mineText, mine, theirSeen)) {
        return;
      }
      this.pendingLoad = false;
      sayClash();
      return;
    }
    const mineHash = this.remember(mine);
    const draft = programKey(merge.doc) !== programKey(mine) && Boolean(this.page.draftPending?.());
    if (!idle(state) || this.handle.hasPanicked() || draft) {
      // Busy (or the editor holds a draft the merged program would replace): the merged document
      // is stored now, the handle takes it once idle (pendingLoad); it descends from `mine`.
      this.seen = lineage([mineHash], this.seen);
      if (sameDocument(merge.doc, theirs)) {
        this.stored = now;
      } else {
        const mergedText = `${JSON.stringify(merge.doc, null, 2)}\n`;
        if (!this.write(mergedText, merge.doc, lineage([contentHash(merge.doc)], this.seen, theirSeen))) return;
      }
      this.pendingLoad = true;
      this.waitingForDraft = draft;
      sayClash();
      return;
    }
    const refused = this.handle.loadDocument(JSON.stringify(merge.doc));
    if (refused !== null) {
      // The core refuses what the other copy brought (written by something else): keep that copy
      // aside whole and write this tab's document.
      this.handle.clearMessage();
      const key = this.keepUnrestored(now, refused);
      if (key === null) return;
      this.say('storage_merge_refused', { key, error: refused }, 'error');
      this.writeMine(mineText, mine);
      this.pendingLoad = false;
      return;
    }
    this.signature = this.signer.of(this.handle.state());
    this.pendingLoad = false;
    this.waitingForDraft = false;
    const quiet = this.quietMerge;
    this.quietMerge = false;
    const merged = parseDocument(this.handle.documentJson()) ?? merge.doc;
    const mergedHash = this.remember(merged);
    this.seen = lineage([mergedHash, mineHash], this.seen, theirSeen);
    if (sameDocument(merged, theirs)) {
      this.stored = now;
    } else if (!this.write(this.handle.documentJson(), merged, this.seen)) {
      // Not written: the next change writes the handle's document (it includes theirs).
      this.stored = now;
      return;
    }
    if (conflictKey !== null) sayClash();
    else if (!quiet) this.say('storage_merged', {}, 'ok');
  }
}
