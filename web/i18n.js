// @ts-check
// Texts of the page in German and English. Static elements carry `data-i18n="key"` (text) or
// `data-i18n-attr="attr:key;attr:key"` (attributes); long blocks are written twice in index.html
// as `<div lang="de">` / `<div lang="en">` and switched by CSS on `body[data-lang]`.
// Messages from the core (refusals) come translated from the wasm handle (`setLanguage`).

/** @typedef {import('./types/teachbox').Lang} Lang */

/**
 * The languages the page has texts for (the core's `config().languages` are checked against
 * these once the handle is loaded).
 * @type {readonly Lang[]}
 */
export const LANGS = ['de', 'en'];

/**
 * @param {unknown} value
 * @returns {value is Lang}
 */
export function isLang(value) {
  return LANGS.some((lang) => lang === value);
}

const TEXT = {
  de: {
    subtitle: 'xyz-Modus mit Orientierungsanpassung · gelenkinterpolierte Bewegung',
    loading: 'Lade 3D-Ansicht …',
    view_perspective: 'Perspektive',
    view_top: 'Draufsicht',
    view_top_title: 'Draufsicht: p⁰ und a⁰ liest man hier am besten',
    view_front: 'Vorne',
    view_side: 'Seite',
    view_hint: 'Ziehen: drehen · Rechts/Shift-Ziehen oder zwei Finger: verschieben · Rad/Pinch: zoomen',
    legend: 'Farben',
    pendant: 'Teachbox',
    mode: 'Modus',
    mode_joint: 'Gelenke',
    mode_xyz: 'XYZ (BKS)',
    step: 'Schrittweite',
    jog_hint: 'Klick: ein Schritt · gedrückt halten: Dauerfahrt',
    override: 'Geschwindigkeit',
    estop: 'NOT-HALT',
    home: 'Grundstellung',
    move_to: 'Gelenkwinkel anfahren',
    take_current: 'aktuelle übernehmen',
    go: 'Anfahren',
    positions: 'Gespeicherte Positionen',
    pos_name: 'Name',
    store: 'Speichern',
    store_at_rest: 'Speichern nur im Stillstand',
    tool: 'Werkzeuglänge d5',
    set: 'Setzen',
    readouts: 'Anzeige',
    joints: 'Gelenkwinkel',
    tcp: 'TCP p (BKS)',
    pose: 'Stellung S (Vorwärtsrechnung, jetzt)',
    residual_now: 'Degenerationsbedingung S(2,3)·S(1,4) − S(1,3)·S(2,4)',
    correction: 'Orientierungsanpassung (letzter XYZ-Schritt)',
    correction_none: 'Noch kein XYZ-Schritt. Wechsle in den XYZ-Modus und fahre z. B. +Y.',
    correction_stale: 'gehört zum letzten XYZ-Schritt, nicht zur aktuellen Bewegung',
    s_before: 'S vorher',
    s_uncorrected: '[RS | p_neu] unkorrigiert',
    s_target: "S' = [Rz(Δ)·RS | p_neu]",
    changed_hint: 'gelb: die sechs von Δ abhängigen Elemente',
    alpha: 'α = ATAN2(p_y,neu, p_x,neu)',
    alpha_prime: "α' = ATAN2(a_y, a_x)",
    delta_literal: "Δ = α − α' (wörtlich)",
    delta_applied: 'Δ angewandt',
    case: 'Fall',
    residual_before: 'Bedingung unkorrigiert (≠ 0: unerreichbar)',
    residual_after: "Bedingung nach Korrektur (S')",
    ik: 'Rückwärtsrechnung',
    ik_none: 'Noch keine Rückwärtsrechnung.',
    in_limits: 'im Bereich',
    out_of_limits: 'außerhalb',
    motion: 'Bewegung',
    leading: 'Führendes Gelenk',
    duration: 'Dauer T',
    elapsed: 'Zeit t',
    progress: 'Bahnparameter s',
    no_move: 'Noch keine Bewegung.',
    moving: 'fährt',
    braking: 'bremst',
    holding: 'Dauerfahrt',
    waiting: 'nächster Befehl wartet',
    at_rest: 'steht',
    plot: 'Gelenkwinkel über der Zeit',
    plot_normalised: 'normiert (θᵢ − θᵢ,Start)/Δθᵢ = s(t)',
    plot_change: 'Änderung θᵢ − θᵢ,Start',
    plot_angle: 'Winkel θᵢ',
    plot_empty: 'Noch keine Bewegung – jede Bewegung erscheint hier.',
    plot_unmoved: 'unbewegt',
    why: 'Warum?',
    shortcuts: 'Tastatur',
    clear: 'Meldung schließen',
    ready: 'Bereit – keine Meldung.',
    robot_stays: 'Der Roboter bleibt stehen.',
    no_gpu_title: 'Keine 3D-Grafik verfügbar',
    no_gpu_text:
      'Dieser Browser bietet weder WebGPU noch WebGL2 (oder beide ließen sich nicht starten). Bitte einen aktuellen Chromium/Chrome/Edge/Firefox verwenden und die Hardwarebeschleunigung einschalten.',
    backend: 'Grafik',
    origin_jog: 'Schritt',
    origin_hold: 'Dauerfahrt',
    origin_home: 'Grundstellung',
    origin_move_to: 'Gelenkwinkel anfahren',
    origin_go_to: 'Position',
    step_unit_mm: 'mm',
    step_unit_deg: '°',
    joint_names: ['Drehen (Taille)', 'Schulter', 'Ellbogen', 'Hand Nicken', 'Hand Rollen'],
    ik_kinds: {
      none: 'keine Lösung',
      one: 'eine Lösung',
      two: 'zwei Lösungen',
      reduction: 'Reduktionslösung',
    },
    ik_reduction_note:
      'REDUKTIONSLUESUNG ist die Schreibweise der Aufgabe für REDUKTIONSLÖSUNG: TCP auf der Drehachse, Werkzeug senkrecht – θ1 ist frei (der aktuelle bleibt), nur θ1 − θ5 (Werkzeug nach unten) bzw. θ1 + θ5 (nach oben) liegt fest.',
    ik_settled: 'auf der Grenze – Rundung',
    ik_settled_title:
      'Lag nur um Rundung (höchstens 1°) außerhalb des Bereichs und wurde auf die Grenze gesetzt; die Vorwärtsrechnung trifft die Stellung weiter innerhalb ihrer Genauigkeit.',
    ik_branch: { front: 'vorn', back: 'hinten' },
    ik_elbow: { down: 'Ellbogen unten', up: 'Ellbogen oben' },
    chosen: 'gewählt',
    ik_frame: 'Stellung geprüft auf',
    ik_frame_title:
      'Eine gegebene Stellung (z. B. aus Ada, FLOAT) gilt auf 7 gültige Stellen (relativ 10⁻⁶), eine hier berechnete auf 10⁻¹²; gelöst wird die nächste gültige 5-Achs-Stellung. Das hier ist ihr Abstand zur gegebenen.',
    ik_orthonormality: 'Orthonormalität',
    ik_angle: '5-Achs-Winkel a⁰∠p⁰',
    ik_tcp_moved: 'TCP verschoben um',
    ik_reach_gap: 'Reichweitenlücke',
    // Movemaster pose keys, gripper, Movemaster coordinates
    mode_tool: 'TOOL',
    jog_p: 'Nicken p (°)',
    jog_r: 'Rollen r (°)',
    jog_t: 'entlang a (mm)',
    jog_p_plus: 'P+: Werkzeug hebt sich (p = θ2+θ3+θ4 größer), TCP bleibt',
    jog_p_minus: 'P−: Werkzeug senkt sich (p kleiner), TCP bleibt',
    jog_r_plus: 'R+: Hand rollt (r = θ5 größer), TCP bleibt',
    jog_r_minus: 'R−: Hand rollt (r kleiner), TCP bleibt',
    jog_t_plus: 'T+: TCP vorwärts entlang der Werkzeugachse a',
    jog_t_minus: 'T−: TCP rückwärts entlang der Werkzeugachse a',
    gripper: 'Greifer',
    gripper_open: 'Öffnen',
    gripper_close: 'Schließen',
    gripper_open_title: 'Greifer öffnen (wie GO)',
    gripper_close_title: 'Greifer schließen (wie GC)',
    gripper_states: { open: 'offen', closed: 'geschlossen', opening: 'öffnet …', closing: 'schließt …' },
    movemaster_now: 'Movemaster-Koordinaten x, y, z, p, r (jetzt)',
    movemaster_definition: 'p = θ2+θ3+θ4 (Neigung des Werkzeugs, negativ = nach unten), r = θ5.',
    movemaster_cases: {
      none: 'Ein XYZ-Schritt ändert x, y, z und behält p und r (Normalfall).',
      normal: 'Normalfall: ein XYZ-Schritt ändert x, y, z und behält p und r.',
      antiparallel: 'Werkzeug zeigt zur Achse zurück: auch hier ändert ein XYZ-Schritt x, y, z und behält p und r.',
      tool_vertical: 'Werkzeug senkrecht: die Orientierung bleibt, r dreht sich mit θ1 (θ5 gleicht die Drehung der Taille aus).',
      on_axis: 'TCP auf der Drehachse: θ1 ist unbestimmt – x, y, z, p, r legen θ1 nicht fest, der aktuelle bleibt.',
    },
    // Teach-in card: files, undo, positions
    teach: 'Teach-in: Positionen und Programm',
    files: 'Dateien',
    open_file: 'Öffnen …',
    open_file_title: 'Dokument öffnen (.json, Movemaster-Listing .txt/.mvm): ersetzt Positionen, Programm und Werkzeuglänge',
    save_file: 'Speichern',
    save_file_title: 'Dokument als rm501-document.json herunterladen',
    export_listing: 'Listing exportieren',
    export_listing_title: 'Movemaster-Listing (TL, PD, Programmzeilen) als rm501-program.txt herunterladen',
    undo: 'Rückgängig',
    undo_title: 'Letzte Programm- oder Positionsänderung zurücknehmen (Strg+Z); nicht übernommene Bearbeitungen werden verworfen',
    redo: 'Wiederholen',
    redo_title: 'Zurückgenommene Änderung wiederholen (Strg+Shift+Z)',
    drop_hint: 'Eine Datei (.json, .txt, .mvm) auf die Seite ziehen öffnet sie ebenfalls.',
    drop_here: 'Datei hier ablegen zum Öffnen',
    file_opened: 'Geöffnet: {name}',
    file_not_opened: '{name} nicht geöffnet: {error}',
    file_unreadable: '{name} ließ sich nicht lesen: {error}',
    file_saved: 'Heruntergeladen: {name}',
    listing_refused: 'Kein Listing: {error}',
    storage_failed: 'Speichern im Browser (localStorage) fehlgeschlagen – die Daten bleiben nur bis zum Neuladen: {error}',
    storage_restore_failed: 'Gespeichertes Dokument nicht geladen (aufbewahrt unter „{key}“): {error}',
    storage_migrated: '{n} Positionen der älteren Seite übernommen.',
    storage_migrated_some: '{n} Positionen übernommen, {m} abgelehnt (aufbewahrt unter „{key}“).',
    store_as_number: 'als Nr.',
    store_as_number_title: 'Speichern als Positionsnummer 1…629 (leer: kleinste freie Nummer)',
    pos_number_free: 'frei',
    col_number: 'Nr.',
    col_name: 'Name',
    col_actions: 'Aktionen',
    positions_hint: 'x, y, z in mm (BKS), p = θ2+θ3+θ4 und r = θ5 in Grad. ⚠ = Überkopf-Stellung, als PD nicht ausdrückbar (nicht im Listing).',
    positions_count: '{n} von {max}',
    reach_over: 'Überkopf',
    reach_over_title:
      'Überkopf (hinterer Taillenzweig: der TCP liegt hinter der Drehachse): als PD n,x,y,z,p,r nicht ausdrückbar, daher nicht im Listing exportierbar (JSON speichert sie).',
    goto_position: 'Position {p} anfahren',
    rename_position: 'Position {p} umbenennen',
    delete_position: 'Position {p} löschen',
    rename_input: 'Neuer Name für Position {p} (leer: ohne Namen)',
    home_row: 'Grundstellung (fest, ohne Nummer)',
    // Program panel
    program: 'Programm',
    program_run: 'Programmablauf',
    run: 'Start',
    run_title: 'Programm von der ersten Zeile an ausführen',
    step_line: 'Schritt',
    step_title: 'Eine Zeile ausführen, dann anhalten',
    pause: 'Pause',
    pause_title: 'Nach der laufenden Zeile anhalten',
    resume: 'Weiter',
    resume_title: 'Nach einer Pause weiterlaufen',
    stop_program: 'Beenden',
    stop_program_title: 'Programm beenden (die laufende Bewegung fährt zu Ende; sofort: NOT-HALT)',
    run_blocked_draft: 'Erst die Fehler beheben oder die Bearbeitung verwerfen',
    program_is_running: 'Ein Programm läuft: erst anhalten (Pause) oder beenden',
    program_edit: 'Programm bearbeiten',
    line_insert: '+ Zeile',
    line_insert_title: 'Neue Zeile nach der gewählten einfügen (Nummer + 10)',
    line_up: 'Gewählte Zeile nach oben (nummeriert neu, GT-Ziele werden angepasst)',
    line_down: 'Gewählte Zeile nach unten (nummeriert neu, GT-Ziele werden angepasst)',
    line_delete: 'Zeile löschen',
    line_delete_title: 'Gewählte Zeile löschen',
    teach_mo: 'Teachen: HE + MO',
    teach_mo_title: 'Aktuelle Stellung unter der kleinsten freien Nummer n speichern und „MO n“ einfügen',
    discard: 'Verwerfen',
    draft_errors: 'Nicht übernommen – das Programm hat Fehler; es gilt weiter das letzte fehlerfreie.',
    draft_refused: 'Nicht übernommen: {error}',
    program_empty: 'Noch kein Programm: „+ Zeile“ oder „Teachen“, oder eine Datei öffnen.',
    wh_output: 'WH-Ausgabe',
    program_help: 'Befehle und Bearbeiten',
    line_label: 'Zeile {n}, Befehl',
    line_placeholder: 'Befehl, z. B. MO 1',
    program_states: {
      idle: 'bereit',
      running: 'läuft',
      paused: 'angehalten',
      stopped: 'beendet',
      finished: 'fertig',
      failed: 'Fehler',
    },
    loop_remaining: '↻ noch {n}',
    loop_remaining_title: 'RC-Schleife: noch {n} Durchläufe nach dem laufenden',
    timer_left: 'TI: noch {s} s',
    executed: '{n} Zeilen ausgeführt',
    current_line: 'Zeile {n}',
    error_at: 'Fehler in Zeile {n}',
    origin_program: 'Programm, Zeile',
    origin_position: 'Nr.',
    cases: {
      normal: [
        'Normalfall',
        "Δ = α − α' dreht a⁰ wieder parallel zu p⁰: θ1 dreht um Δ, Neigung φ und Rollwinkel θ5 bleiben.",
      ],
      antiparallel: [
        'Werkzeug zeigt zur Achse zurück (a⁰ antiparallel zu p⁰)',
        'Das wörtliche Δ läge nahe ±180° und würde die Hand umschlagen; angewandt wird Δ modulo 180°, in (−90°, +90°].',
      ],
      tool_vertical: [
        'Werkzeug senkrecht (|a⁰| ≤ 1e-9)',
        "α' ist undefiniert (ATAN2_ERROR); keine Korrektur nötig, Δ = 0, θ5 gleicht die Drehung von θ1 aus. Achtung: bei |a⁰| = 1e-9 ist das eine echte Unstetigkeit – knapp daneben bleibt θ5 stattdessen fest.",
      ],
      on_axis: [
        'Ziel auf der Basisachse (|p⁰| ≤ 1e-9 mm)',
        'α ist undefiniert und die Bedingung gilt trivial; Δ = 0, θ1 folgt aus a⁰. Auch das ist eine echte Unstetigkeit der Regel.',
      ],
    },
  },
  en: {
    subtitle: 'XYZ mode with orientation correction · joint-interpolated motion',
    loading: 'Loading the 3D view …',
    view_perspective: 'Perspective',
    view_top: 'Top',
    view_top_title: 'Top view: p⁰ and a⁰ read best here',
    view_front: 'Front',
    view_side: 'Side',
    view_hint: 'Drag: orbit · right/shift-drag or two fingers: pan · wheel/pinch: zoom',
    legend: 'Colours',
    pendant: 'Teach pendant',
    mode: 'Mode',
    mode_joint: 'Joints',
    mode_xyz: 'XYZ (BKS)',
    step: 'Step',
    jog_hint: 'Click: one step · press and hold: continuous jog',
    override: 'Speed override',
    estop: 'E-STOP',
    home: 'Home',
    move_to: 'Move to joint angles',
    take_current: 'take current',
    go: 'Go',
    positions: 'Stored positions',
    pos_name: 'Name',
    store: 'Store',
    store_at_rest: 'Store only at rest',
    tool: 'Tool length d5',
    set: 'Set',
    readouts: 'Readouts',
    joints: 'Joint angles',
    tcp: 'TCP p (BKS)',
    pose: 'Pose S (Vorwärtsrechnung / forward kinematics, now)',
    residual_now: 'Degeneracy condition S(2,3)·S(1,4) − S(1,3)·S(2,4)',
    correction: 'Orientation correction (last XYZ jog)',
    correction_none: 'No XYZ jog yet. Switch to XYZ mode and jog e.g. +Y.',
    correction_stale: 'belongs to the last XYZ jog, not to the current move',
    s_before: 'S before',
    s_uncorrected: '[RS | p_new] uncorrected',
    s_target: "S' = [Rz(Δ)·RS | p_new]",
    changed_hint: 'yellow: the six elements that depend on Δ',
    alpha: 'α = ATAN2(p_y,new, p_x,new)',
    alpha_prime: "α' = ATAN2(a_y, a_x)",
    delta_literal: "Δ = α − α' (literal)",
    delta_applied: 'Δ applied',
    case: 'Case',
    residual_before: 'Condition uncorrected (≠ 0: unreachable)',
    residual_after: "Condition after correction (S')",
    ik: 'Inverse kinematics (Rückwärtsrechnung)',
    ik_none: 'No inverse kinematics yet.',
    in_limits: 'within limits',
    out_of_limits: 'out of limits',
    motion: 'Move',
    leading: 'Leading joint',
    duration: 'Duration T',
    elapsed: 'Time t',
    progress: 'Path parameter s',
    no_move: 'No move yet.',
    moving: 'moving',
    braking: 'braking',
    holding: 'hold-to-jog',
    waiting: 'next command waits',
    at_rest: 'at rest',
    plot: 'Joint angles over time',
    plot_normalised: 'normalised (θᵢ − θᵢ,start)/Δθᵢ = s(t)',
    plot_change: 'change θᵢ − θᵢ,start',
    plot_angle: 'angle θᵢ',
    plot_empty: 'No move yet – every move is plotted here.',
    plot_unmoved: 'not moved',
    why: 'Why?',
    shortcuts: 'Keyboard',
    clear: 'Dismiss message',
    ready: 'Ready – no message.',
    robot_stays: 'The robot stays where it is.',
    no_gpu_title: 'No 3D graphics available',
    no_gpu_text:
      'This browser offers neither WebGPU nor WebGL2 (or neither could be started). Please use a current Chromium/Chrome/Edge/Firefox with hardware acceleration enabled.',
    backend: 'Graphics',
    origin_jog: 'Jog',
    origin_hold: 'Hold-to-jog',
    origin_home: 'Home',
    origin_move_to: 'Move to joint angles',
    origin_go_to: 'Position',
    step_unit_mm: 'mm',
    step_unit_deg: '°',
    joint_names: ['waist', 'shoulder', 'elbow', 'wrist pitch', 'wrist roll'],
    ik_kinds: {
      none: 'no solution',
      one: 'one solution',
      two: 'two solutions',
      reduction: 'reduction solution',
    },
    ik_reduction_note:
      "REDUKTIONSLUESUNG is the task's spelling of REDUKTIONSLÖSUNG (reduction solution): TCP on the waist axis, tool vertical – θ1 is free (the current one is kept), only θ1 − θ5 (tool down) or θ1 + θ5 (tool up) is fixed.",
    ik_settled: 'on the bound – rounding',
    ik_settled_title:
      'Was outside its range by rounding only (at most 1°) and was moved onto the bound; its forward kinematics still meets the frame within its precision.',
    ik_branch: { front: 'front', back: 'back' },
    ik_elbow: { down: 'elbow down', up: 'elbow up' },
    chosen: 'chosen',
    ik_frame: 'Frame checked to',
    ik_frame_title:
      'A frame given from outside (e.g. from Ada, FLOAT) counts to 7 significant digits (1e-6 relative), one computed here to 1e-12; the nearest valid 5-axis frame is solved. These are its distances from the frame given.',
    ik_orthonormality: 'orthonormality',
    ik_angle: '5-axis angle a⁰∠p⁰',
    ik_tcp_moved: 'TCP moved by',
    ik_reach_gap: 'reach gap',
    // Movemaster pose keys, gripper, Movemaster coordinates
    mode_tool: 'TOOL',
    jog_p: 'pitch p (°)',
    jog_r: 'roll r (°)',
    jog_t: 'along a (mm)',
    jog_p_plus: 'P+: the tool lifts (p = θ2+θ3+θ4 up), the TCP stays',
    jog_p_minus: 'P−: the tool dips (p down), the TCP stays',
    jog_r_plus: 'R+: the wrist rolls (r = θ5 up), the TCP stays',
    jog_r_minus: 'R−: the wrist rolls (r down), the TCP stays',
    jog_t_plus: 'T+: the TCP forward along the tool axis a',
    jog_t_minus: 'T−: the TCP back along the tool axis a',
    gripper: 'Gripper',
    gripper_open: 'Open',
    gripper_close: 'Close',
    gripper_open_title: 'Open the gripper (as GO)',
    gripper_close_title: 'Close the gripper (as GC)',
    gripper_states: { open: 'open', closed: 'closed', opening: 'opening …', closing: 'closing …' },
    movemaster_now: 'Movemaster coordinates x, y, z, p, r (now)',
    movemaster_definition: 'p = θ2+θ3+θ4 (the tool\'s elevation, negative = down), r = θ5.',
    movemaster_cases: {
      none: 'An XYZ jog changes x, y, z and keeps p and r (the normal case).',
      normal: 'Normal case: an XYZ jog changes x, y, z and keeps p and r.',
      antiparallel: 'The tool points back towards the axis: here too an XYZ jog changes x, y, z and keeps p and r.',
      tool_vertical: 'Tool vertical: the orientation is kept, r turns with θ1 (θ5 absorbs the waist turn).',
      on_axis: 'TCP on the waist axis: θ1 is undetermined – x, y, z, p, r do not fix it, the present one is kept.',
    },
    // Teach-in card: files, undo, positions
    teach: 'Teach-in: positions and program',
    files: 'Files',
    open_file: 'Open …',
    open_file_title: 'Open a document (.json, Movemaster listing .txt/.mvm): replaces the positions, the program and the tool length',
    save_file: 'Save',
    save_file_title: 'Download the document as rm501-document.json',
    export_listing: 'Export listing',
    export_listing_title: 'Download the Movemaster listing (TL, PD, program lines) as rm501-program.txt',
    undo: 'Undo',
    undo_title: 'Take back the last program or position change (Ctrl+Z); edits not taken are discarded',
    redo: 'Redo',
    redo_title: 'Redo the change taken back (Ctrl+Shift+Z)',
    drop_hint: 'Dropping a file (.json, .txt, .mvm) onto the page opens it too.',
    drop_here: 'Drop the file here to open it',
    file_opened: 'Opened: {name}',
    file_not_opened: '{name} not opened: {error}',
    file_unreadable: '{name} could not be read: {error}',
    file_saved: 'Downloaded: {name}',
    listing_refused: 'No listing: {error}',
    storage_failed: 'Saving in the browser (localStorage) failed – the data lasts only until a reload: {error}',
    storage_restore_failed: 'The saved document was not loaded (kept as “{key}”): {error}',
    storage_migrated: '{n} positions of the older page taken over.',
    storage_migrated_some: '{n} positions taken over, {m} refused (kept as “{key}”).',
    store_as_number: 'as no.',
    store_as_number_title: 'Store as position number 1…629 (empty: the lowest free number)',
    pos_number_free: 'free',
    col_number: 'No.',
    col_name: 'Name',
    col_actions: 'Actions',
    positions_hint: 'x, y, z in mm (BKS), p = θ2+θ3+θ4 and r = θ5 in degrees. ⚠ = reach-over pose, PD cannot express it (not in a listing).',
    positions_count: '{n} of {max}',
    reach_over: 'reach-over',
    reach_over_title:
      'Reach-over (back waist branch: the TCP lies behind the waist axis): PD n,x,y,z,p,r cannot express it, so it cannot be exported in a listing (the JSON file keeps it).',
    goto_position: 'Go to position {p}',
    rename_position: 'Rename position {p}',
    delete_position: 'Delete position {p}',
    rename_input: 'New name for position {p} (empty: no name)',
    home_row: 'home position (built in, no number)',
    // Program panel
    program: 'Program',
    program_run: 'Program run',
    run: 'Run',
    run_title: 'Run the program from its first line',
    step_line: 'Step',
    step_title: 'Execute one line, then pause',
    pause: 'Pause',
    pause_title: 'Pause after the present line',
    resume: 'Resume',
    resume_title: 'Go on after a pause',
    stop_program: 'Stop',
    stop_program_title: 'End the run (the running move finishes; at once: E-STOP)',
    run_blocked_draft: 'Fix the errors or discard the edits first',
    program_is_running: 'A program is running: pause or stop it first',
    program_edit: 'Edit the program',
    line_insert: '+ Line',
    line_insert_title: 'Insert a new line after the selected one (number + 10)',
    line_up: 'Move the selected line up (renumbers, GT targets follow)',
    line_down: 'Move the selected line down (renumbers, GT targets follow)',
    line_delete: 'Delete line',
    line_delete_title: 'Delete the selected line',
    teach_mo: 'Teach: HE + MO',
    teach_mo_title: 'Store the present pose as the lowest free number n and insert “MO n”',
    discard: 'Discard',
    draft_errors: 'Not taken – the program has errors; the last correct one still applies.',
    draft_refused: 'Not taken: {error}',
    program_empty: 'No program yet: “+ Line” or “Teach”, or open a file.',
    wh_output: 'WH output',
    program_help: 'Commands and editing',
    line_label: 'Line {n}, command',
    line_placeholder: 'command, e.g. MO 1',
    program_states: {
      idle: 'ready',
      running: 'running',
      paused: 'paused',
      stopped: 'stopped',
      finished: 'finished',
      failed: 'failed',
    },
    loop_remaining: '↻ {n} more',
    loop_remaining_title: 'RC loop: {n} more passes after the present one',
    timer_left: 'TI: {s} s left',
    executed: '{n} lines executed',
    current_line: 'Line {n}',
    error_at: 'Error at line {n}',
    origin_program: 'Program, line',
    origin_position: 'no.',
    cases: {
      normal: [
        'Normal case',
        "Δ = α − α' turns a⁰ back parallel to p⁰: θ1 turns by Δ, pitch φ and roll θ5 stay.",
      ],
      antiparallel: [
        'Tool points back towards the axis (a⁰ antiparallel to p⁰)',
        'The literal Δ would be close to ±180° and flip the wrist; Δ is applied modulo 180°, into (−90°, +90°].',
      ],
      tool_vertical: [
        'Tool vertical (|a⁰| ≤ 1e-9)',
        "α' is undefined (ATAN2_ERROR); no correction is needed, Δ = 0, θ5 absorbs the waist turn. Note: this is a real discontinuity at |a⁰| = 1e-9 – a hair away from vertical θ5 stays fixed instead.",
      ],
      on_axis: [
        'Target on the base axis (|p⁰| ≤ 1e-9 mm)',
        'α is undefined and the condition holds trivially; Δ = 0, θ1 comes from a⁰. This too is a real discontinuity of the rule.',
      ],
    },
  },
};

/** @typedef {typeof TEXT.en} Texts */
/** @typedef {keyof Texts} TextKey */

/**
 * Both languages have every text with the same shape (a key missing in one fails the type check).
 * @type {Record<Lang, Texts>}
 */
const TEXTS = TEXT;

/**
 * The text for `key` in `lang`: a string, or the key's table (joint names, IK kinds, cases …).
 * @template {TextKey} K
 * @param {Lang} lang
 * @param {K} key
 * @returns {Texts[K]}
 */
export function t(lang, key) {
  return (TEXTS[lang] ?? TEXTS.en)[key];
}

/**
 * A text with `{name}` placeholders filled in from `values`.
 * @param {string} text
 * @param {Record<string, string | number>} values
 * @returns {string}
 */
export function fill(text, values) {
  return text.replace(/\{(\w+)\}/g, (whole, name) => (Object.hasOwn(values, name) ? String(values[name]) : whole));
}

/**
 * The text for a key named in the HTML (`data-i18n`): the string in `lang`, else in English,
 * else the key itself.
 * @param {Lang} lang
 * @param {string} key
 * @returns {string}
 */
function textOf(lang, key) {
  for (const texts of [TEXTS[lang], TEXTS.en]) {
    const value = texts && Object.hasOwn(texts, key) ? texts[/** @type {TextKey} */ (key)] : undefined;
    if (typeof value === 'string') return value;
  }
  return key;
}

/**
 * Applies `lang` to every `data-i18n` / `data-i18n-attr` element under `root`.
 * @param {Document} root
 * @param {Lang} lang
 */
export function applyLanguage(root, lang) {
  root.documentElement?.setAttribute('lang', lang);
  root.body.dataset.lang = lang;
  for (const element of root.querySelectorAll('[data-i18n]')) {
    if (element instanceof HTMLElement) element.textContent = textOf(lang, element.dataset.i18n ?? '');
  }
  for (const element of root.querySelectorAll('[data-i18n-attr]')) {
    if (!(element instanceof HTMLElement)) continue;
    for (const pair of (element.dataset.i18nAttr ?? '').split(';')) {
      const [attr, key] = pair.split(':');
      if (attr && key) element.setAttribute(attr.trim(), textOf(lang, key.trim()));
    }
  }
}
