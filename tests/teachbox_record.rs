//! A behaviour record of the pendant's state machine ([`Teachbox`]): a few hundred deterministic
//! pseudo-random scripts of commands (every [`Command`] variant, good and bad values, holds with
//! the same and other keys, the emergency stop) interleaved with `step(dt)` calls, each script
//! reduced to a digest of what the page would see after every command and every step — the
//! `serde_json` text of `snapshot().ui_state()`, and for a command whether it was accepted (and the
//! refusal's English message if not). The digests are compared with
//! `tests/recorded/teachbox-scripts.json`, so a refactor of the motion state (like 0eb7ef9) is
//! checked against the recorded behaviour, holds included.
//!
//! - `RM501_RECORD=1` writes the record (after a change of behaviour that is meant).
//! - On a mismatch the test names the first differing script (its index and seed), the line where
//!   its text first differs (from `teachbox-scripts-lines.json`: a 16-bit digest per line), what
//!   that line is (the command, or the step after it) and the start of its text now, and writes
//!   that script as it runs now, line by line, to `target/…/tmp/teachbox-script-<index>.txt`.
//! - `RM501_RECORD_DUMP=<script index>` writes every line of that script (command, outcome, state
//!   text) to `target/…/tmp/teachbox-script-<index>.txt`; dumped at the recording commit (`git log
//!   tests/recorded`) and at the present one, the two files diff to the change.
//!
//! Native only: the record is exact (f64 printed by serde_json, shortest round trip), and libm's
//! results may differ in wasm. The digest is FNV-1a 64 over the bytes, implemented here (not
//! `DefaultHasher`, whose output may change between Rust versions).

#![cfg(not(target_arch = "wasm32"))]

use rm501_teachbox::correction::Axis;
use rm501_teachbox::document::Document;
use rm501_teachbox::kinematics::{JOINT_COUNT, Robot};
use rm501_teachbox::movemaster::Gripper;
use rm501_teachbox::refusal::Lang;
use rm501_teachbox::teachbox::{
    Command, HOME, JogKey, MAX_POSITIONS, MAX_STEP, MAX_TOOL_MM, Mode, MotionPhase, STEP_CHOICES,
    Snapshot, Teachbox,
};

/// Scripts in the record; script `i` is generated from seed `SEED_BASE + i`.
const SCRIPTS: u64 = 300;
const SEED_BASE: u64 = 0x7EAC_B0C5_0000_0000;
/// Commands per script (each followed by zero or more steps).
const COMMANDS: usize = 40;
/// Every this many scripts, one starts with the stored positions nearly full (`MAX_POSITIONS`).
const FULL_EVERY: u64 = 50;

const RECORD: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/recorded/teachbox-scripts.json"
);
const LINES: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/recorded/teachbox-scripts-lines.json"
);

/// FNV-1a, 64 bit.
#[derive(Clone, Copy)]
struct Fnv(u64);

impl Fnv {
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;

    fn new() -> Self {
        Self(Self::OFFSET)
    }

    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(Self::PRIME);
        }
    }

    fn of(bytes: &[u8]) -> u64 {
        let mut h = Self::new();
        h.write(bytes);
        h.0
    }
}

/// The 16-bit digest of one line (the 64-bit FNV-1a folded).
fn line_digest(line: &str) -> u16 {
    let h = Fnv::of(line.as_bytes());
    (h ^ (h >> 16) ^ (h >> 32) ^ (h >> 48)) as u16
}

/// splitmix64: a tiny deterministic generator, the same on every platform.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    fn pick<T: Clone>(&mut self, items: &[T]) -> T {
        items[self.below(items.len() as u64) as usize].clone()
    }
}

/// The command variants, for the coverage tally (the match is exhaustive: a new variant has to be
/// added here, and to [`command`]).
const VARIANTS: [&str; 34] = [
    "SetMode",
    "SetStep",
    "SetOverride",
    "SetLanguage",
    "SetToolLength",
    "Jog",
    "HoldStart",
    "HoldStop",
    "EmergencyStop",
    "Home",
    "MoveToDeg",
    "Store",
    "DefinePosition",
    "GoTo",
    "Delete",
    "ClearMessage",
    "StoreAt",
    "DefineAt",
    "Rename",
    "SetGripper",
    "SetProgram",
    "LoadDocument",
    "RunProgram",
    "StepLine",
    "PauseProgram",
    "ResumeProgram",
    "StopProgram",
    "Undo",
    "Redo",
    "SetCorrection",
    "SetComparison",
    "SetTableClearance",
    "Situation",
    "PlaceAtDeg",
];

fn variant(c: &Command) -> usize {
    match c {
        Command::SetMode(_) => 0,
        Command::SetStep(_) => 1,
        Command::SetOverride(_) => 2,
        Command::SetLanguage(_) => 3,
        Command::SetToolLength(_) => 4,
        Command::Jog { .. } => 5,
        Command::HoldStart { .. } => 6,
        Command::HoldStop => 7,
        Command::EmergencyStop => 8,
        Command::Home => 9,
        Command::MoveToDeg(_) => 10,
        Command::Store(_) => 11,
        Command::DefinePosition { .. } => 12,
        Command::GoTo(_) => 13,
        Command::Delete(_) => 14,
        Command::ClearMessage => 15,
        Command::StoreAt { .. } => 16,
        Command::DefineAt { .. } => 17,
        Command::Rename { .. } => 18,
        Command::SetGripper(_) => 19,
        Command::SetProgram(_) => 20,
        Command::LoadDocument(_) => 21,
        Command::RunProgram => 22,
        Command::StepLine => 23,
        Command::PauseProgram => 24,
        Command::ResumeProgram => 25,
        Command::StopProgram => 26,
        Command::Undo => 27,
        Command::Redo => 28,
        Command::SetCorrection(_) => 29,
        Command::SetComparison(_) => 30,
        Command::SetTableClearance(_) => 31,
        Command::Situation(_) => 32,
        Command::PlaceAtDeg(_) => 33,
    }
}

/// Variants that are never refused (the others must be seen both accepted and refused).
const NEVER_REFUSED: [usize; 7] = [0, 3, 7, 8, 15, 29, 30];

/// A jog key: mostly a valid one of either mode, rarely a joint number out of range.
fn key(r: &mut Rng) -> JogKey {
    match r.below(34) {
        0..=3 => JogKey::Axis(Axis::X),
        4..=7 => JogKey::Axis(Axis::Y),
        8..=11 => JogKey::Axis(Axis::Z),
        12..=32 => JogKey::Joint((r.below(JOINT_COUNT as u64)) as usize),
        _ => JogKey::Joint(JOINT_COUNT + r.below(3) as usize),
    }
}

/// A jog direction: mostly ±1, sometimes another sign's size, rarely zero or not finite.
fn sign(r: &mut Rng) -> f64 {
    match r.below(40) {
        0 => 0.0,
        1 => f64::NAN,
        2 => f64::NEG_INFINITY,
        3 => 0.25,
        4 => -3.0,
        n if n % 2 == 0 => 1.0,
        _ => -1.0,
    }
}

fn name(r: &mut Rng) -> String {
    match r.below(14) {
        0..=3 => "P1".into(),
        4..=6 => "P2".into(),
        7 => " P1 ".into(),
        8 => "home".into(),
        9 => "nope".into(),
        10 => String::new(),
        11 => "x".repeat(33),
        12 => "a\tb".into(),
        _ => format!("Q{}", r.below(4)),
    }
}

/// Joint angles in degrees: in range, on a bound, a little out of range, or not finite.
fn joints_deg(r: &mut Rng) -> [f64; JOINT_COUNT] {
    let l = Robot::default().limits;
    let mut deg: [f64; JOINT_COUNT] = std::array::from_fn(|i| {
        let [lo, hi] = l.range_deg(i);
        match r.below(12) {
            0 => lo,
            1 => hi,
            // Not quite straight at the elbow (θ3 = 0 is the singular set).
            2 if i == 2 => 0.0,
            _ => r.range(lo, hi),
        }
    });
    match r.below(8) {
        0 => {
            let i = r.below(JOINT_COUNT as u64) as usize;
            let [lo, hi] = l.range_deg(i);
            deg[i] = if r.below(2) == 0 {
                lo - r.range(0.001, 5.0)
            } else {
                hi + r.range(0.001, 5.0)
            };
        }
        1 if r.below(3) == 0 => deg[r.below(JOINT_COUNT as u64) as usize] = f64::NAN,
        2 if r.below(3) == 0 => deg = HOME.deg(),
        _ => {}
    }
    deg
}

/// The generator's memory: the last hold (to press the same key again).
#[derive(Default)]
struct Memory {
    last_hold: Option<(JogKey, f64)>,
    /// A program was set and run last: pause, resume or stop it next, often.
    ran: bool,
}

fn command(r: &mut Rng, m: &mut Memory) -> Command {
    // The same key again (or its opposite), often: holding on while it brakes, reversing.
    if let Some((key, s)) = m.last_hold
        && r.below(8) == 0
    {
        let sign = if r.below(4) == 0 { -s } else { s };
        m.last_hold = Some((key, sign));
        return Command::HoldStart { key, sign };
    }
    if m.ran && r.below(3) != 0 {
        m.ran = r.below(2) == 0;
        return r.pick(&[
            Command::PauseProgram,
            Command::ResumeProgram,
            Command::StopProgram,
            Command::StepLine,
            // Refused while the program runs.
            Command::Home,
            Command::SetGripper(Gripper::Closed),
        ]);
    }
    match r.below(84) {
        0..=9 => Command::Jog {
            key: key(r),
            sign: sign(r),
        },
        10..=18 => {
            let (key, sign) = (key(r), sign(r));
            m.last_hold = Some((key, sign));
            Command::HoldStart { key, sign }
        }
        19..=25 => Command::HoldStop,
        26 | 27 => Command::EmergencyStop,
        28 | 29 => Command::Home,
        30..=32 => Command::MoveToDeg(joints_deg(r)),
        33 => Command::PlaceAtDeg(joints_deg(r)),
        34 | 35 => Command::Store(name(r)),
        36 | 37 => Command::DefinePosition {
            name: name(r),
            joints_deg: joints_deg(r),
        },
        38..=40 => Command::GoTo(name(r)),
        41 => Command::Delete(name(r)),
        42 | 43 => Command::SetStep(r.pick(&[
            STEP_CHOICES[0],
            STEP_CHOICES[1],
            STEP_CHOICES[2],
            STEP_CHOICES[3],
            2.5,
            MAX_STEP,
            0.0,
            -1.0,
            MAX_STEP + 0.5,
            f64::NAN,
            f64::INFINITY,
        ])),
        44 | 45 => Command::SetOverride(r.pick(&[
            100.0,
            50.0,
            10.0,
            37.5,
            1.0,
            0.5,
            0.0,
            -20.0,
            200.0,
            f64::NAN,
        ])),
        46 | 47 => Command::SetToolLength(r.pick(&[
            215.0,
            150.0,
            80.0,
            MAX_TOOL_MM,
            0.0,
            -5.0,
            MAX_TOOL_MM + 500.0,
            f64::NAN,
        ])),
        48 | 49 => Command::SetMode(r.pick(&[Mode::Joint, Mode::Xyz])),
        50 => Command::SetLanguage(r.pick(&[Lang::En, Lang::De])),
        51 => Command::ClearMessage,
        // More jogs and holds: they are what the motion state is about.
        52..=55 => Command::Jog {
            key: key(r),
            sign: sign(r),
        },
        // Numbered positions, the gripper, programs and undo.
        60 => Command::StoreAt {
            number: position_number(r),
            name: optional_name(r),
        },
        61 => Command::DefineAt {
            number: position_number(r),
            name: optional_name(r),
            joints_deg: joints_deg(r),
        },
        62 => Command::Rename {
            number: position_number(r),
            name: optional_name(r),
        },
        63 => Command::SetGripper(r.pick(&[Gripper::Open, Gripper::Closed])),
        64 | 65 | 75..=77 => Command::SetProgram(program(r)),
        66 => Command::LoadDocument(Box::new(Document {
            tool_mm: r.pick(&[215.0, 180.0]),
            positions: Vec::new(),
            program: rm501_teachbox::program::Program::from_lines(&program(r)).unwrap_or_default(),
        })),
        67 | 68 => {
            m.ran = true;
            Command::RunProgram
        }
        69 => Command::StepLine,
        70 => Command::PauseProgram,
        71 => Command::ResumeProgram,
        72 => Command::StopProgram,
        73 => Command::Undo,
        74 => Command::Redo,
        // Teaching: the policy, the comparison arm, the table, the situations.
        78 => Command::SetCorrection(r.pick(&[
            rm501_teachbox::correction::CorrectionPolicy::Corrected,
            rm501_teachbox::correction::CorrectionPolicy::Literal,
        ])),
        79 => Command::SetComparison(r.below(2) == 0),
        80 => Command::SetTableClearance(r.pick(&[0.0, 0.0, 50.0, 250.0, -1.0, 600.0, f64::NAN])),
        81 | 82 => Command::Situation(r.pick(rm501_teachbox::situations::SituationName::ALL)),
        _ => {
            let (key, sign) = (key(r), sign(r));
            m.last_hold = Some((key, sign));
            Command::HoldStart { key, sign }
        }
    }
}

fn optional_name(r: &mut Rng) -> Option<String> {
    if r.below(2) == 0 { None } else { Some(name(r)) }
}

/// A position number: mostly 1…5, sometimes a bound or out of range.
fn position_number(r: &mut Rng) -> u16 {
    match r.below(10) {
        0 => 629,
        1 => 0,
        2 => 630,
        _ => 1 + r.below(5) as u16,
    }
}

/// Program lines: small programs that move, wait, loop, refer to positions, fail at a line, or
/// do not parse.
fn program(r: &mut Rng) -> Vec<String> {
    let programs: [&[&str]; 8] = [
        &["10 MO 1", "20 MJ 10,0,0,0,0", "30 ED"],
        &[
            "10 RC 2",
            "20 DW 0,10,0",
            "30 DW 0,-10,0",
            "40 NX",
            "50 WH",
            "60 ED",
        ],
        &[
            "10 SP 9",
            "20 MJ 0,0,0,0,30",
            "30 TI 3",
            "40 GC",
            "50 GO",
            "60 NT",
        ],
        &[
            "10 HE 3",
            "20 MJ 20,0,0,0,0",
            "30 MO 3",
            "40 PC 3",
            "50 MO 3",
        ],
        &["10 MP 377.5,0,254.3,-60,0", "20 DW 0,0,2000"],
        &["10 MJ 200,0,0,0,0"],
        &["10 GT 10"],
        &["10 MO 0", "20 XX", "15 NT"],
    ];
    r.pick(&programs).iter().map(|l| l.to_string()).collect()
}

/// A step's dt: 0, 1/60, 0.1 or 0.5 s.
fn dt(r: &mut Rng) -> f64 {
    match r.below(20) {
        0 | 1 => 0.0,
        2..=10 => 1.0 / 60.0,
        11..=16 => 0.1,
        _ => 0.5,
    }
}

/// How many steps follow a command: often none or a few, sometimes many (a hold that runs, a
/// move that ends).
fn steps(r: &mut Rng) -> u64 {
    match r.below(10) {
        0 | 1 => 0,
        2..=5 => 1 + r.below(3),
        6..=8 => 3 + r.below(8),
        _ => 12 + r.below(16),
    }
}

/// What one line of a script was (for the messages and the dump).
#[derive(Debug, Clone)]
enum Event {
    Command { index: usize, command: Command },
    Step { after: usize, dt: f64 },
}

/// One script run: its lines (the hashed text) and what each line was.
struct Run {
    lines: Vec<String>,
    events: Vec<Event>,
}

/// What the scripts exercised (checked so the record stays meaningful).
struct Tally {
    issued: [usize; VARIANTS.len()],
    accepted: [usize; VARIANTS.len()],
    refused: [usize; VARIANTS.len()],
    phases: [usize; 4],
    waiting: usize,
    commands: usize,
    steps: usize,
}

impl Default for Tally {
    fn default() -> Self {
        Self {
            issued: [0; VARIANTS.len()],
            accepted: [0; VARIANTS.len()],
            refused: [0; VARIANTS.len()],
            phases: [0; 4],
            waiting: 0,
            commands: 0,
            steps: 0,
        }
    }
}

fn phase_index(p: MotionPhase) -> usize {
    match p {
        MotionPhase::Idle => 0,
        MotionPhase::Moving => 1,
        MotionPhase::Holding => 2,
        MotionPhase::Braking => 3,
    }
}

fn state_text(tb: &Teachbox, tally: &mut Tally) -> String {
    let snapshot = tb.snapshot();
    tally.phases[phase_index(snapshot.motion_phase)] += 1;
    tally.waiting += usize::from(snapshot.waiting);
    serde_json::to_string(&snapshot.ui_state()).expect("the UI state serialises")
}

fn seed(script: u64) -> u64 {
    SEED_BASE + script
}

fn run(script: u64, tally: &mut Tally) -> Run {
    let mut r = Rng(seed(script));
    let mut tb = Teachbox::default();
    let mut memory = Memory::default();
    let mut lines = Vec::new();
    let mut events = Vec::new();
    if script % FULL_EVERY == FULL_EVERY - 1 {
        // The stored positions nearly full: storing two new names reaches the limit.
        for n in 0..MAX_POSITIONS - 2 {
            tb.handle(Command::DefinePosition {
                name: format!("S{n}"),
                joints_deg: HOME.deg(),
            })
            .expect("room for the positions");
        }
    }
    for index in 0..COMMANDS {
        let command = command(&mut r, &mut memory);
        let v = variant(&command);
        tally.issued[v] += 1;
        tally.commands += 1;
        let outcome = match tb.handle(command.clone()) {
            Ok(()) => {
                tally.accepted[v] += 1;
                "ok".to_string()
            }
            Err(refusal) => {
                tally.refused[v] += 1;
                format!("refused: {}", refusal.message(Lang::En))
            }
        };
        lines.push(format!("{outcome}\t{}", state_text(&tb, tally)));
        events.push(Event::Command { index, command });
        for _ in 0..steps(&mut r) {
            let dt = dt(&mut r);
            tb.step(dt);
            tally.steps += 1;
            lines.push(format!("step\t{}", state_text(&tb, tally)));
            events.push(Event::Step { after: index, dt });
        }
    }
    Run { lines, events }
}

/// The script's digest: FNV-1a 64 over its lines, each ended by a newline.
fn digest(lines: &[String]) -> String {
    let mut h = Fnv::new();
    for line in lines {
        h.write(line.as_bytes());
        h.write(b"\n");
    }
    format!("{:016x}", h.0)
}

/// The per-line digests of a script, 4 hex digits each.
fn line_digests(lines: &[String]) -> String {
    lines
        .iter()
        .map(|l| format!("{:04x}", line_digest(l)))
        .collect()
}

fn describe(event: &Event) -> String {
    match event {
        Event::Command { index, command } => format!("command {index}: {command:?}"),
        Event::Step { after, dt } => format!("a step of dt = {dt} s after command {after}"),
    }
}

fn dump(script: u64, run: &Run) -> std::path::PathBuf {
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("teachbox-script-{script}.txt"));
    let mut text = format!("script {script}, seed {:#018x}\n", seed(script));
    for (n, (line, event)) in run.lines.iter().zip(&run.events).enumerate() {
        text.push_str(&format!("[{n}] {}\n{line}\n", describe(event)));
    }
    std::fs::write(&path, text).expect("write the dump");
    path
}

fn read_strings(path: &str) -> Option<Vec<String>> {
    let text = std::fs::read_to_string(path).ok()?;
    Some(
        serde_json::from_str(&text)
            .unwrap_or_else(|e| panic!("{path} is not a JSON array of strings: {e}")),
    )
}

fn write_strings(path: &str, items: &[String]) {
    std::fs::create_dir_all(std::path::Path::new(path).parent().unwrap()).unwrap();
    let mut text = serde_json::to_string_pretty(items).unwrap();
    text.push('\n');
    std::fs::write(path, text).unwrap_or_else(|e| panic!("write {path}: {e}"));
}

/// The start of a long line (a state text is a few kB).
fn preview(line: &str) -> String {
    const CHARS: usize = 400;
    match line.char_indices().nth(CHARS) {
        Some((cut, _)) => format!("{}… ({} bytes)", &line[..cut], line.len()),
        None => line.to_string(),
    }
}

const REPRODUCE: &str = "RM501_RECORD_DUMP=<script> cargo test -p rm501-teachbox --test \
     teachbox_record -- --nocapture";

#[test]
fn teachbox_scripts_match_the_record() {
    let start = std::time::Instant::now();
    let mut tally = Tally::default();
    let dump_script: Option<u64> = std::env::var("RM501_RECORD_DUMP").ok().map(|v| {
        v.trim()
            .parse()
            .expect("RM501_RECORD_DUMP is a script index")
    });
    let mut digests = Vec::new();
    let mut lines = Vec::new();
    let mut line_count = 0;
    for script in 0..SCRIPTS {
        let run = run(script, &mut tally);
        if dump_script == Some(script) {
            println!(
                "script {script} written to {}",
                dump(script, &run).display()
            );
        }
        line_count += run.lines.len();
        digests.push(digest(&run.lines));
        lines.push(line_digests(&run.lines));
    }
    println!(
        "{SCRIPTS} scripts, {} commands, {} steps, {line_count} lines in {:.2?}",
        tally.commands,
        tally.steps,
        start.elapsed()
    );
    println!(
        "lines per phase (idle, moving, holding, braking): {:?}, a command waiting: {}, \
         refused: {}",
        tally.phases,
        tally.waiting,
        tally.refused.iter().sum::<usize>()
    );

    // The scripts exercise what they are for.
    for (v, name) in VARIANTS.iter().enumerate() {
        println!(
            "{name}: issued {}, accepted {}, refused {}",
            tally.issued[v], tally.accepted[v], tally.refused[v]
        );
    }
    for (v, name) in VARIANTS.iter().enumerate() {
        assert!(
            tally.issued[v] >= 20,
            "{name} issued {} times",
            tally.issued[v]
        );
        assert!(tally.accepted[v] > 0, "{name} never accepted");
        assert!(
            NEVER_REFUSED.contains(&v) || tally.refused[v] > 0,
            "{name} never refused"
        );
    }
    for (p, phase) in MotionPhase::ALL.iter().enumerate() {
        assert!(
            tally.phases[p] >= 100,
            "{phase} seen {} times",
            tally.phases[p]
        );
    }
    assert!(
        tally.waiting >= 100,
        "a command waited {} times",
        tally.waiting
    );

    if std::env::var("RM501_RECORD").is_ok_and(|v| v == "1") {
        write_strings(RECORD, &digests);
        write_strings(LINES, &lines);
        println!("recorded {RECORD} and {LINES}");
        return;
    }

    let recorded = read_strings(RECORD).unwrap_or_else(|| {
        panic!("no record at {RECORD}: write it with RM501_RECORD=1 (after checking the behaviour)")
    });
    if recorded == digests {
        return;
    }
    let differing: Vec<usize> = (0..digests.len())
        .filter(|&i| recorded.get(i) != Some(&digests[i]))
        .collect();
    let mut report = format!(
        "the pendant's behaviour differs from the record ({RECORD}): {} of {SCRIPTS} scripts \
         differ (the record has {} scripts)",
        differing.len(),
        recorded.len()
    );
    if let Some(&first) = differing.first() {
        let script = first as u64;
        report.push_str(&format!(
            "\nfirst differing script: {script}, seed {:#018x}",
            seed(script)
        ));
        // Replay it and find its first line whose digest differs from the recorded one.
        let run = run(script, &mut Tally::default());
        let replayed = line_digests(&run.lines);
        let stored = read_strings(LINES).and_then(|l| l.get(first).cloned());
        match stored {
            Some(stored) => {
                let first_line = replayed
                    .as_bytes()
                    .chunks(4)
                    .zip(stored.as_bytes().chunks(4))
                    .position(|(a, b)| a != b)
                    .or((replayed.len() != stored.len())
                        .then_some(replayed.len().min(stored.len()) / 4));
                match first_line {
                    Some(at) => {
                        report.push_str(&format!(
                            "\nits state text first differs at line {at} of {} (the record has \
                             {}): {}",
                            run.lines.len(),
                            stored.len() / 4,
                            run.events.get(at).map_or("past the end".into(), describe)
                        ));
                        if let Some(line) = run.lines.get(at) {
                            report.push_str(&format!("\nline {at} now: {}", preview(line)));
                        }
                    }
                    None => report.push_str(
                        "\nits per-line digests all match the record: only the script's digest \
                         differs (an edited record, or a change the 16-bit line digests miss)",
                    ),
                }
            }
            None => report.push_str(&format!("\n(no per-line record in {LINES})")),
        }
        report.push_str(&format!(
            "\nthe script as it runs now, line by line: {}",
            dump(script, &run).display()
        ));
        report.push_str(&format!(
            "\nreproduce: {}; dump the script at the recording commit (git log tests/recorded) \
             and here, and diff; if the change is meant, re-record with RM501_RECORD=1",
            REPRODUCE.replace("<script>", &script.to_string())
        ));
    }
    panic!("{report}");
}

/// Scripts of the invariant check (`RM501_FUZZ_SCRIPTS` for a longer run); their seeds are
/// not the record's.
const FUZZ_SCRIPTS: u64 = 200;
const FUZZ_SEED_BASE: u64 = 0xF022_5EED_0000_0000;

/// What a refused command must leave as it was: everything of the robot and the document (the
/// status line says why; a refused XYZ jog also shows its would-be correction).
fn unchanged_by_a_refusal(before: &Snapshot, after: &Snapshot) -> Result<(), String> {
    let checks: [(&str, bool); 14] = [
        ("joints", before.joints == after.joints),
        ("motion phase", before.motion_phase == after.motion_phase),
        ("motion", before.motion == after.motion),
        ("positions", before.positions == after.positions),
        ("program", before.program.program == after.program.program),
        (
            "program status",
            before.program.status == after.program.status,
        ),
        ("mode", before.mode == after.mode),
        ("step", before.step.to_bits() == after.step.to_bits()),
        (
            "override",
            before.override_percent.to_bits() == after.override_percent.to_bits(),
        ),
        ("robot", before.robot == after.robot),
        ("gripper", before.gripper == after.gripper),
        (
            "correction policy",
            before.correction_policy == after.correction_policy,
        ),
        (
            "table",
            before.table_clearance_mm.to_bits() == after.table_clearance_mm.to_bits(),
        ),
        (
            "undo",
            (before.undo_depth, before.redo_depth) == (after.undo_depth, after.redo_depth),
        ),
    ];
    match checks.iter().find(|(_, same)| !same) {
        Some((what, _)) => Err(format!("a refused command changed the {what}")),
        None => Ok(()),
    }
}

/// After every command and step: the joints within their limits (a settled bound is on it), the
/// pose finite, the gripper opening in [0, 1]; and when `deep` (after a command), every number of
/// the page's state finite.
fn invariants(tb: &Teachbox, deep: bool) -> Result<(), String> {
    let snapshot = tb.snapshot();
    let limits = &snapshot.robot.limits;
    for (i, q) in snapshot.joints.rad().into_iter().enumerate() {
        if !q.is_finite() || q < limits.min_rad[i] - 1e-9 || q > limits.max_rad[i] + 1e-9 {
            return Err(format!("J{} = {q} rad is outside its limits", i + 1));
        }
    }
    if !snapshot.base_from_tool.is_finite() {
        return Err("the pose is not finite".into());
    }
    if !(0.0..=1.0).contains(&snapshot.gripper_opening) {
        return Err(format!("gripper opening {}", snapshot.gripper_opening));
    }
    if !deep {
        return Ok(());
    }
    // Every number the page reads. serde_json would write a non-finite f64 as `null`, so look
    // at the typed state's Debug text instead, with its quoted strings (messages may say "NaN"
    // of an input) taken out: a non-finite number prints as `NaN`, `inf` or `-inf` there.
    let text = format!("{:?}", snapshot.ui_state());
    if has_non_finite(&text) {
        return Err(format!(
            "a non-finite number in the page's state: {text:.300}"
        ));
    }
    Ok(())
}

/// A Debug text shows a non-finite number (outside its quoted strings).
fn has_non_finite(debug_text: &str) -> bool {
    unquoted(debug_text)
        .split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .any(|token| token == "NaN" || token == "inf")
}

/// `text` without its quoted strings (Debug output: `"…"` with `\"` escapes).
fn unquoted(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let (mut quoted, mut escaped) = (false, false);
    for c in text.chars() {
        match (quoted, escaped, c) {
            (true, true, _) => escaped = false,
            (true, false, '\\') => escaped = true,
            (true, false, '"') => quoted = false,
            (true, false, _) => {}
            (false, _, '"') => quoted = true,
            (false, _, c) => out.push(c),
        }
    }
    out
}

/// Property of the state machine (issue 10 §4): arbitrary command scripts — every command kind,
/// good and hostile values (NaN, ±∞, out of range, unknown names, programs that fail), holds,
/// emergency stops, steps of 0 … 0.5 s — keep the invariants after every command and step, and a
/// refused command changes nothing of the robot or the document.
#[test]
fn arbitrary_command_scripts_keep_the_invariants() {
    let scripts: u64 = std::env::var("RM501_FUZZ_SCRIPTS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(FUZZ_SCRIPTS);
    let (mut commands, mut refused) = (0usize, 0usize);
    for script in 0..scripts {
        let seed = FUZZ_SEED_BASE + script;
        let mut r = Rng(seed);
        let mut tb = Teachbox::default();
        let mut memory = Memory::default();
        for index in 0..COMMANDS {
            let command = command(&mut r, &mut memory);
            let before = tb.snapshot();
            let outcome = tb.handle(command.clone());
            commands += 1;
            let place =
                || format!("script {script} (seed {seed:#x}), command {index}: {command:?}");
            if outcome.is_err() {
                refused += 1;
                if let Err(e) = unchanged_by_a_refusal(&before, &tb.snapshot()) {
                    panic!("{}: {e}", place());
                }
            }
            if let Err(e) = invariants(&tb, true) {
                panic!("{}: {e}", place());
            }
            for _ in 0..steps(&mut r) {
                let dt = dt(&mut r);
                tb.step(dt);
                if let Err(e) = invariants(&tb, false) {
                    panic!("{} then a step of {dt} s: {e}", place());
                }
            }
        }
    }
    println!("{scripts} scripts, {commands} commands, {refused} refused: every invariant held");
    assert!(
        refused > commands / 20,
        "only {refused} of {commands} commands were refused"
    );
}

/// The non-finite check sees NaN and ±∞ in numbers and not in quoted texts.
#[test]
fn the_non_finite_check_sees_numbers_not_texts() {
    let tokens = |text: String| has_non_finite(&text);
    assert!(tokens(format!("{:?}", (1.0, f64::NAN))));
    assert!(tokens(format!("{:?}", [0.5, f64::NEG_INFINITY])));
    assert!(tokens(format!("{:?}", Some(f64::INFINITY))));
    assert!(!tokens(format!(
        "{:?}",
        (1.0, "step NaN is not \"inf\" finite", -0.0)
    )));
}
