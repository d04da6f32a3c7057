//! The task's procedure written out with the numbers of the last XYZ jog (*Rechenweg*): a student
//! checks a hand calculation line by line. Steps: S from the Vorwärtsrechnung → p_new → α and α'
//! (with the ATAN2 arguments) → Δ literal and applied, with the case → Rz(Δ) → the six new
//! elements → [RS' | p_new] → the Rückwärtsrechnung (kind, solutions, the one chosen and why) →
//! the joint targets → the synchronous move (each joint's own time, the leading joint, the
//! duration). The numbers are the core's, recomputed with the same functions the jog used.

use crate::correction::{CHANGED_ELEMENTS, CorrectionPolicy, choose_nearest, choose_on_branch};
use crate::kinematics::{JOINT_COUNT, Joints, frame_rows};
use crate::motion::{JointMove, min_time_secs};
use crate::refusal::{Lang, case_sentence, number_notation};
use crate::teachbox::Snapshot;
use serde::Serialize;

/// One step of the computation: a title and its lines (monospace on the page).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(all(test, not(target_arch = "wasm32")), derive(ts_rs::TS))]
pub struct ComputationStep {
    pub title: String,
    pub lines: Vec<String>,
}

/// The whole computation, as steps and as Markdown (for "copy").
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(all(test, not(target_arch = "wasm32")), derive(ts_rs::TS))]
pub struct ComputationReport {
    pub steps: Vec<ComputationStep>,
    pub markdown: String,
}

fn n(x: f64) -> String {
    let x = if x.abs() < 5e-5 { 0.0 } else { x }; // no "−0.0000" for rounding noise
    format!("{x:.4}")
}

/// A setting, not a result (a joint's speed or acceleration limit, the override): as it was set,
/// "60.0", "100" or "37.5", without the four decimals that a hand calculation checks.
fn setting(x: f64) -> String {
    // (A limit of 60°/s comes back from radians as 59.99999999999999: a tenth decides.)
    let text = format!("{x:.1}");
    match text.strip_suffix(".0") {
        Some(whole) if whole != "-0" => whole.to_string(),
        Some(_) => "0".to_string(),
        None => text,
    }
}

/// The German text names the new position as the task does, p_neu (p_y,neu, p⁰_neu), where the
/// English one writes p_new.
fn german_symbols(text: String, de: bool) -> String {
    if de && text.contains("new") {
        text.replace("_new", "_neu").replace(",new", ",neu")
    } else {
        text
    }
}

/// A factor of a product: negative ones in parentheses ("0.9986·(−0.1692)", never "− −0.1").
fn f(x: f64) -> String {
    let text = n(x);
    if text.starts_with('-') {
        format!("({text})")
    } else {
        text
    }
}

/// The case's name in the page's language.
fn case_name(case: crate::correction::CorrectionCase, de: bool) -> &'static str {
    use crate::correction::CorrectionCase::*;
    match (case, de) {
        (Normal, true) => "Normalfall",
        (Normal, false) => "normal",
        (Antiparallel, _) => "antiparallel",
        (ToolVertical, true) => "Werkzeug senkrecht",
        (ToolVertical, false) => "tool vertical",
        (OnAxis, true) => "Ziel auf der Drehachse",
        (OnAxis, false) => "target on the waist axis",
    }
}

fn deg(rad: f64) -> String {
    format!("{}°", n(rad.to_degrees()))
}

fn joints_text(j: &Joints) -> String {
    let d = j.deg();
    format!(
        "({}, {}, {}, {}, {})°",
        n(d[0]),
        n(d[1]),
        n(d[2]),
        n(d[3]),
        n(d[4])
    )
}

fn frame_lines(name: &str, rows: &[[f64; 4]; 3]) -> Vec<String> {
    let width = 10;
    rows.iter()
        .enumerate()
        .map(|(r, row)| {
            let cells: Vec<String> = row.iter().map(|x| format!("{:>width$}", n(*x))).collect();
            let lead = if r == 1 {
                format!("{name} = ")
            } else {
                " ".repeat(name.chars().count() + 3)
            };
            format!("{lead}[ {} ]", cells.join("  "))
        })
        .collect()
}

/// The computation of the snapshot's last XYZ jog (or refused jog), `None` before any.
pub fn computation(snapshot: &Snapshot) -> Option<ComputationReport> {
    let c = snapshot.correction.as_ref()?;
    let start = c.start_joints?;
    let de = snapshot.lang == Lang::De;
    let t = |d: &str, e: &str| if de { d.to_string() } else { e.to_string() };
    let mut steps = Vec::new();

    // 1. S
    let s_rows = frame_rows(&c.frame_from);
    let mut lines = vec![format!("θ = {}", joints_text(&start))];
    lines.push(t("Spalten n, o, a, p:", "columns n, o, a, p:"));
    lines.extend(frame_lines("S", &s_rows));
    steps.push(ComputationStep {
        title: t(
            "1. S aus der Vorwärtsrechnung",
            "1. S from the forward kinematics",
        ),
        lines,
    });

    // 2. p_new
    let p = c.frame_from.translation;
    let q = c.frame_target.translation;
    let step = q - p;
    steps.push(ComputationStep {
        title: t("2. Neue TCP-Position", "2. The new TCP position"),
        lines: vec![
            format!("p     = ({}, {}, {}) mm", n(p.x), n(p.y), n(p.z)),
            format!("Δp    = ({}, {}, {}) mm", n(step.x), n(step.y), n(step.z)),
            format!("p_new = ({}, {}, {}) mm", n(q.x), n(q.y), n(q.z)),
        ],
    });

    // 3. α, α'
    let a = c.a0_uncorrected;
    let alpha = match c.alpha_rad {
        Some(al) => format!(
            "α  = ATAN2(p_y,new, p_x,new) = ATAN2({}, {}) = {}",
            n(q.y),
            n(q.x),
            deg(al)
        ),
        None => t(
            &format!(
                "α  = ATAN2({}, {}): undefiniert (p⁰_new = 0, TCP auf der Drehachse)",
                n(q.y),
                n(q.x)
            ),
            &format!(
                "α  = ATAN2({}, {}): undefined (p⁰_new = 0, TCP on the waist axis)",
                n(q.y),
                n(q.x)
            ),
        ),
    };
    let alpha_prime = match c.alpha_prime_rad {
        Some(alp) => format!(
            "α' = ATAN2(a_y, a_x) = ATAN2({}, {}) = {}",
            n(a.y),
            n(a.x),
            deg(alp)
        ),
        None => t(
            &format!(
                "α' = ATAN2({}, {}): undefiniert (a⁰ = 0, Werkzeug senkrecht)",
                n(a.y),
                n(a.x)
            ),
            &format!(
                "α' = ATAN2({}, {}): undefined (a⁰ = 0, tool vertical)",
                n(a.y),
                n(a.x)
            ),
        ),
    };
    steps.push(ComputationStep {
        title: t("3. Die Winkel α und α'", "3. The angles α and α'"),
        lines: vec![alpha, alpha_prime],
    });

    // 4. Δ
    let literal = match (c.delta_literal_rad, c.alpha_rad, c.alpha_prime_rad) {
        (Some(d), Some(al), Some(alp)) => {
            let raw = al - alp;
            let wrapped = if (raw - d).abs() > 1e-9 {
                t(
                    &format!(" → in (−180°, 180°]: {}", deg(d)),
                    &format!(" → into (−180°, 180°]: {}", deg(d)),
                )
            } else {
                String::new()
            };
            format!(
                "Δ_wörtlich = α − α' = {} − {}° = {}{wrapped}",
                deg(al),
                f(alp.to_degrees()),
                deg(raw)
            )
        }
        (Some(d), _, _) => t(
            &format!("Δ_wörtlich = α − α' mit ATAN2(0, 0) = 0: {}", deg(d)),
            &format!("Δ_wörtlich = α − α' with ATAN2(0, 0) = 0: {}", deg(d)),
        ),
        (None, _, _) => t(
            "Δ_wörtlich = α − α': nicht definiert",
            "Δ_literal = α − α': not defined",
        ),
    };
    let literal = if de {
        literal
    } else {
        literal.replace("Δ_wörtlich", "Δ_literal")
    };
    let policy = match (c.policy, de) {
        (CorrectionPolicy::Corrected, true) => "korrigiert",
        (CorrectionPolicy::Corrected, false) => "corrected",
        (CorrectionPolicy::Literal, true) => "wörtlich",
        (CorrectionPolicy::Literal, false) => "literal",
    };
    steps.push(ComputationStep {
        title: t("4. Δ und der Fall", "4. Δ and the case"),
        lines: vec![
            literal,
            format!(
                "{} = {}   ({}: {}, {})",
                // A refused jog applied nothing: its Δ is the one it would have applied.
                if snapshot.correction_refusal.is_some() {
                    t("Δ (wäre angewandt worden)", "Δ (would have been applied)")
                } else {
                    t("Δ angewandt", "Δ applied")
                },
                deg(c.delta_rad),
                t("Fall", "case"),
                case_name(c.case, de),
                policy
            ),
            case_sentence(c, snapshot.lang),
        ],
    });

    // 5. Rz(Δ)
    let (sd, cd) = c.delta_rad.sin_cos();
    steps.push(ComputationStep {
        title: "5. Rz(Δ)".to_string(),
        lines: vec![
            format!("cos Δ = {}, sin Δ = {}", n(cd), n(sd)),
            format!("        [ {:>8}  {:>8}  {:>8} ]", n(cd), n(-sd), n(0.0)),
            format!("Rz(Δ) = [ {:>8}  {:>8}  {:>8} ]", n(sd), n(cd), n(0.0)),
            format!("        [ {:>8}  {:>8}  {:>8} ]", n(0.0), n(0.0), n(1.0)),
        ],
    });

    // 6. The six elements.
    let before = frame_rows(&c.frame_uncorrected);
    let after = frame_rows(&c.frame_target);
    let names = ['n', 'o', 'a'];
    let mut lines = Vec::new();
    for (r, col) in CHANGED_ELEMENTS.iter().copied() {
        let v = names[col];
        let (x, y) = (before[0][col], before[1][col]);
        let line = if r == 0 {
            format!(
                "{v}x' = cos Δ·{v}x − sin Δ·{v}y = {}·{} − {}·{} = {}",
                f(cd),
                f(x),
                f(sd),
                f(y),
                n(after[0][col])
            )
        } else {
            format!(
                "{v}y' = sin Δ·{v}x + cos Δ·{v}y = {}·{} + {}·{} = {}",
                f(sd),
                f(x),
                f(cd),
                f(y),
                n(after[1][col])
            )
        };
        lines.push(line);
    }
    lines.push(t(
        "Die z-Zeile (nz, oz, az, pz) bleibt, Rz(Δ) lässt sie unverändert.",
        "The z row (nz, oz, az, pz) stays: Rz(Δ) leaves it alone.",
    ));
    steps.push(ComputationStep {
        title: t("6. Die sechs neuen Elemente", "6. The six new elements"),
        lines,
    });

    // 7. S'
    let mut lines = frame_lines("S'", &after);
    lines.push(format!(
        "{} S(2,3)·S(1,4) − S(1,3)·S(2,4) = {} mm ({}: {} mm)",
        t("Probe a⁰ ∥ p⁰:", "check a⁰ ∥ p⁰:"),
        n(c.residual_target_mm()),
        t("ohne Korrektur", "without the correction"),
        n(c.residual_uncorrected_mm())
    ));
    steps.push(ComputationStep {
        title: "7. S' = [Rz(Δ)·RS | p_new]".to_string(),
        lines,
    });

    // 8. IK
    let robot = &snapshot.robot;
    let ik = robot
        .inverse_computed(&c.frame_target, Some(&start))
        .map_err(|reason| crate::refusal::Refusal::InvalidFrame { reason });
    let mut lines = Vec::new();
    let chosen = match &ik {
        Err(refusal) => {
            lines.push(t(
                "keine Rückwärtsrechnung möglich (Grund: 9.)",
                "no inverse kinematics possible (why: 9.)",
            ));
            Err(refusal.clone())
        }
        Ok(ik) => {
            use crate::kinematics::{Elbow, IkKind, WaistBranch};
            let kind = match (ik.kind, de) {
                (IkKind::None, true) => "keine Lösung",
                (IkKind::None, false) => "no solution",
                (IkKind::One, true) => "eine Lösung",
                (IkKind::One, false) => "one solution",
                (IkKind::Two, true) => "zwei Lösungen",
                (IkKind::Two, false) => "two solutions",
                (IkKind::Reduction, true) => "Reduktionslösung",
                (IkKind::Reduction, false) => "reduction",
            };
            lines.push(format!(
                "{}: {kind} ({})",
                t("Lösungstyp", "solution kind"),
                ik.kind.task().name()
            ));
            for (k, s) in ik.solutions.iter().enumerate() {
                let limit = match &s.violation {
                    None => t("im Bereich", "within limits"),
                    Some(v) => crate::refusal::limit_sentence(v, snapshot.lang),
                };
                let branch = match (s.branch, de) {
                    (WaistBranch::Front, true) => "vorderer Ast",
                    (WaistBranch::Front, false) => "front branch",
                    (WaistBranch::Back, true) => "hinterer Ast",
                    (WaistBranch::Back, false) => "back branch",
                };
                let elbow = match (s.elbow, de) {
                    (Elbow::Down, true) => "Ellbogen unten",
                    (Elbow::Down, false) => "elbow down",
                    (Elbow::Up, true) => "Ellbogen oben",
                    (Elbow::Up, false) => "elbow up",
                };
                lines.push(format!(
                    "#{} θ = {}  [{branch}, {elbow}] {}",
                    k + 1,
                    joints_text(&s.joints),
                    limit
                ));
            }
            let chosen = match c.policy {
                CorrectionPolicy::Corrected => {
                    choose_on_branch(robot, ik, &start, start.get(0) + c.delta_rad)
                }
                CorrectionPolicy::Literal => choose_nearest(robot, ik, &start),
            };
            let why = match c.policy {
                CorrectionPolicy::Corrected => t(
                    "gewählt: auf dem Ast des Starts (θ1 am nächsten an θ1 + Δ), im Bereich, Ellbogen unten, θ5 am nächsten an der jetzigen Drehung",
                    "chosen: on the start's waist branch (θ1 nearest θ1 + Δ), within limits, elbow down, θ5 nearest the present roll",
                ),
                CorrectionPolicy::Literal => t(
                    "gewählt (wörtlich): die Lösung im Bereich, die dem Start am nächsten liegt, auf beiden Ästen",
                    "chosen (literal): the in-range solution nearest the start, on either waist branch",
                ),
            };
            match &chosen {
                Ok(j) => lines.push(format!("{why}: θ = {}", joints_text(j))),
                // Why none can be chosen is step 9's one line (not said twice in a row).
                Err(_) => lines.push(t(
                    "gewählt: keine — keine Lösung erfüllt diese Regel (Grund: 9.)",
                    "chosen: none — no solution meets this rule (why: 9.)",
                )),
            }
            chosen
        }
    };
    steps.push(ComputationStep {
        title: t("8. Rückwärtsrechnung", "8. Inverse kinematics"),
        lines,
    });

    // 9, 10: the targets and the move (or the refusal).
    match (chosen.as_ref(), &snapshot.correction_refusal) {
        (_, Some(refusal)) | (Err(refusal), None) => {
            steps.push(ComputationStep {
                title: t("9. Abgelehnt", "9. Refused"),
                lines: vec![refusal.reason(snapshot.lang)],
            });
        }
        (Ok(&target), None) => {
            let (a, b) = (start.deg(), target.deg());
            let lines = (0..JOINT_COUNT)
                .map(|i| {
                    format!(
                        "θ{} : {} → {}   (Δθ{} = {}°)",
                        i + 1,
                        n(a[i]),
                        n(b[i]),
                        i + 1,
                        n(b[i] - a[i])
                    )
                })
                .collect();
            steps.push(ComputationStep {
                title: t("9. Die Gelenkziele", "9. The joint targets"),
                lines,
            });
            let limits = snapshot.motion_limits;
            let plan = JointMove::plan(&start, &target, &limits);
            let mut lines: Vec<String> = (0..JOINT_COUNT)
                .map(|i| {
                    let d = (target.get(i) - start.get(i)).abs();
                    let own =
                        min_time_secs(d, limits.max_speed_rad_s[i], limits.max_accel_rad_s2[i]);
                    let star = if plan.leading_joint() == Some(i + 1) {
                        " ★"
                    } else {
                        ""
                    };
                    format!(
                        "J{}: |Δθ| = {}°, v_max = {}°/s, a_max = {}°/s² → {} s{star}",
                        i + 1,
                        n(d.to_degrees()),
                        setting(limits.max_speed_rad_s[i].to_degrees()),
                        setting(limits.max_accel_rad_s2[i].to_degrees()),
                        n(own)
                    )
                })
                .collect();
            lines.push(match plan.leading_joint() {
                Some(j) => t(
                    &format!("★ führende Achse J{j}; alle Gelenke starten und enden zusammen: Dauer T = {} s (Override {} %)", n(plan.duration_secs()), setting(snapshot.override_percent)),
                    &format!("★ leading joint J{j}; all joints start and stop together: duration T = {} s (override {} %)", n(plan.duration_secs()), setting(snapshot.override_percent)),
                ),
                None => t("keine Bewegung", "no motion"),
            });
            steps.push(ComputationStep {
                title: t(
                    "10. Synchrone Bewegung (gelenkinterpoliert)",
                    "10. Synchronous move (joint-interpolated)",
                ),
                lines,
            });
        }
    }

    for step in &mut steps {
        step.title = german_symbols(number_notation(&step.title, snapshot.lang), de);
        for line in &mut step.lines {
            *line = german_symbols(number_notation(line, snapshot.lang), de);
        }
    }
    let mut markdown = String::from(if de {
        "## Rechenweg des XYZ-Schritts\n"
    } else {
        "## Worked computation of the XYZ jog\n"
    });
    for step in &steps {
        markdown.push_str(&format!(
            "\n**{}**\n\n```\n{}\n```\n",
            step.title,
            step.lines.join("\n")
        ));
    }
    Some(ComputationReport { steps, markdown })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::correction::Axis;
    use crate::teachbox::{Command, JogKey, Teachbox};
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn the_worked_example_reads_like_the_task() {
        let mut tb = Teachbox::default();
        tb.handle(Command::MoveToDeg([0.0, 60.0, -60.0, -60.0, 15.0]))
            .unwrap();
        for _ in 0..600 {
            tb.step(0.05);
        }
        assert!(computation(&tb.snapshot()).is_none());
        tb.handle(Command::SetStep(20.0)).unwrap();
        tb.handle(Command::Jog {
            key: JogKey::Axis(Axis::Y),
            sign: 1.0,
        })
        .unwrap();
        let report = computation(&tb.snapshot()).unwrap();
        assert_eq!(report.steps.len(), 10);
        let text = report.markdown;
        for needle in [
            "ATAN2(20.0000, 377.5000) = 3.0327°",
            "Δ applied = 3.0327°",
            "leading joint J1",
            "p_new = (377.5000, 20.0000, 254.3301) mm",
        ] {
            assert!(text.contains(needle), "{needle} not in\n{text}");
        }
        // The six elements: nx' = cos Δ·nx − sin Δ·ny with the numbers of S.
        let six = &report.steps[5].lines;
        assert!(
            six[0].starts_with("nx' = cos Δ·nx − sin Δ·ny = 0.9986·"),
            "{six:?}"
        );
        assert_eq!(six.len(), 7);
        // Settings as set, results to four decimals.
        assert!(text.contains("(override 100 %)"), "{text}");
        assert!(!text.contains("v_max = 60.0"), "{text}");
        assert!(!text.contains(".0°/s"), "{text}");
        // German: the task's p_neu, its decimal commas, no English symbol left.
        tb.handle(Command::SetLanguage(crate::refusal::Lang::De))
            .unwrap();
        let german = computation(&tb.snapshot()).unwrap().markdown;
        for needle in [
            "p_neu = (377,5000; 20,0000; 254,3301) mm",
            "ATAN2(p_y,neu, p_x,neu) = ATAN2(20,0000; 377,5000) = 3,0327°",
            "S' = [Rz(Δ)·RS | p_neu]",
            "(Override 100 %)",
        ] {
            assert!(german.contains(needle), "{needle} not in\n{german}");
        }
        assert!(!german.contains("new"), "{german}");
    }

    #[test]
    fn a_setting_is_written_as_it_was_set() {
        assert_eq!(setting(60.0), "60");
        assert_eq!(setting(37.5), "37.5");
        assert_eq!(setting(33.333), "33.3");
        assert_eq!(setting(-0.0), "0");
        assert_eq!(setting(59.999_999_999_999_99), "60");
        assert_eq!(setting(240.000_000_000_000_03), "240");
        assert_eq!(setting(-12.04), "-12");
        let huge = setting(1e300);
        assert!(huge.len() == 301 && huge.starts_with('1'), "{huge}");
        assert_eq!(setting(f64::NAN), "NaN");
    }
}
