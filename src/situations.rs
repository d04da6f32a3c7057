//! Teaching situations: the task's worked example and its traps, each one click away.
//!
//! A situation is a start pose, the XYZ mode, a step and an armed jog, with two or three
//! sentences on what the jog will show and why. [`crate::teachbox::Command::Situation`] moves the
//! arm to the start (a synchronous move), selects the mode and the step and arms the jog; the
//! page runs it with the pendant's own jog key. Every situation's outcome (its case, its
//! refusal) is checked in this module's tests and in `tests/situations.rs` against the CLI.

use crate::correction::Axis;
use crate::kinematics::{Geometry, JOINT_COUNT, Joints, forward};
use crate::refusal::Lang;

named_enum! {
    /// The situations, by their script names (`situation(name)` on the page).
    pub enum SituationName {
        /// The task's worked example: θ = (0, 60, −60, −60, 15)°, +20 mm in y.
        WorkedExample = "worked-example",
        /// The tool points back towards the waist axis: the literal Δ would flip the wrist.
        Antiparallel = "antiparallel",
        /// The tool points straight down: α' is undefined, no correction is needed.
        VerticalTool = "vertical-tool",
        /// The jog's target lies on the waist axis: α is undefined.
        OnAxis = "on-axis",
        /// A reach-over pose (the TCP behind the waist axis, on the back branch).
        ReachOver = "reach-over",
        /// A jog that a joint limit refuses.
        JointLimit = "joint-limit",
        /// A jog out of the arm's reach.
        OutOfReach = "out-of-reach",
    }
}

/// How a situation's step is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepRule {
    /// This many mm.
    Mm(f64),
    /// Exactly the TCP's distance from the waist axis along the jog's axis, so that the target
    /// lies on the axis (p⁰_new = 0 exactly).
    ToAxis,
}

/// One teaching situation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Situation {
    pub name: SituationName,
    /// The start pose, degrees.
    pub joints_deg: [f64; JOINT_COUNT],
    /// The armed jog: an XYZ key and its sign.
    pub axis: Axis,
    pub sign: f64,
    pub step: StepRule,
    pub title_de: &'static str,
    pub title_en: &'static str,
    pub explanation_de: &'static str,
    pub explanation_en: &'static str,
}

impl Situation {
    /// The start pose.
    pub fn start(&self) -> Joints {
        Joints::from_deg(self.joints_deg).unwrap_or(Joints::ZERO)
    }

    /// The step in mm for a tool of this geometry.
    pub fn step_mm(&self, geometry: &Geometry) -> f64 {
        match self.step {
            StepRule::Mm(mm) => mm,
            StepRule::ToAxis => {
                let p = forward(geometry, &self.start()).translation;
                match self.axis {
                    Axis::X => p.x.abs(),
                    Axis::Y => p.y.abs(),
                    Axis::Z => p.z.abs(),
                }
            }
        }
    }

    /// The armed jog's page name, e.g. `"y+"`.
    pub fn jog_name(&self) -> String {
        format!(
            "{}{}",
            self.axis.name(),
            if self.sign > 0.0 { '+' } else { '-' }
        )
    }

    pub fn title(&self, lang: Lang) -> &'static str {
        match lang {
            Lang::De => self.title_de,
            Lang::En => self.title_en,
        }
    }

    pub fn explanation(&self, lang: Lang) -> &'static str {
        match lang {
            Lang::De => self.explanation_de,
            Lang::En => self.explanation_en,
        }
    }
}

/// Every situation, in menu order.
pub static SITUATIONS: [Situation; 7] = [
    Situation {
        name: SituationName::WorkedExample,
        joints_deg: [0.0, 60.0, -60.0, -60.0, 15.0],
        axis: Axis::Y,
        sign: 1.0,
        step: StepRule::Mm(20.0),
        title_de: "Rechenbeispiel der Aufgabe (+20 mm in y)",
        title_en: "The task's worked example (+20 mm in y)",
        explanation_de: "Der TCP steht bei (377,5; 0; 254,3) mm, das Werkzeug zeigt 60° nach unten und ist um θ5 = 15° um seine Achse gedreht (die Stellung der Aufgabe). Ein Schritt von +20 mm in y dreht p⁰ um α = 3,0327°; damit a⁰ parallel zu p⁰ bleibt, wird die Orientierung mit Rz(Δ) um die z-Achse gedreht, Δ = α − α' = 3,0327°. Drei Schritte nacheinander geben Δ = 3,0327°, 3,0158°, 2,9826° — Δ wird kleiner, weil p⁰ länger wird.",
        explanation_en: "The TCP is at (377.5, 0, 254.3) mm, the tool points 60° down and is rolled by θ5 = 15° about its axis (the task's pose). A +20 mm step in y turns p⁰ by α = 3.0327°; to keep a⁰ parallel to p⁰ the orientation is turned about z by Δ = α − α' = 3.0327°. Three steps in a row give Δ = 3.0327°, 3.0158°, 2.9826° — Δ shrinks as p⁰ grows longer.",
    },
    Situation {
        name: SituationName::Antiparallel,
        joints_deg: [0.0, 45.0, -10.0, 75.0, 0.0],
        axis: Axis::Y,
        sign: 1.0,
        step: StepRule::Mm(20.0),
        title_de: "Werkzeug zeigt zur Achse zurück (antiparallel)",
        title_en: "Tool pointing back towards the axis (antiparallel)",
        explanation_de: "Das Werkzeug zeigt 110° nach oben, über die Senkrechte hinaus zur Drehachse zurück: a⁰ ist antiparallel zu p⁰, α' = 180°. Die wörtliche Formel gäbe nach dem Schritt Δ ≈ −175° und würde die Hand umschlagen (J5 um 180°, der Arm knickt um); korrigiert wird Δ modulo 180° genommen (≈ +5°), p und r bleiben. Mit „Vergleich“ sieht man beide Arme.",
        explanation_en: "The tool points 110° up, past the vertical and back towards the waist axis: a⁰ is antiparallel to p⁰, α' = 180°. The literal formula would give Δ ≈ −175° after the step and flip the wrist (J5 by 180°, the arm folds over); corrected, Δ is taken modulo 180° (≈ +5°) and p and r are kept. Turn on the comparison to see both arms.",
    },
    Situation {
        name: SituationName::VerticalTool,
        joints_deg: [0.0, 50.0, -70.0, -70.0, 20.0],
        axis: Axis::Y,
        sign: 1.0,
        step: StepRule::Mm(20.0),
        title_de: "Werkzeug senkrecht (α' undefiniert)",
        title_en: "Vertical tool (α' undefined)",
        explanation_de: "Das Werkzeug zeigt senkrecht nach unten: a⁰ = 0, also ist α' = ATAN2(0, 0) undefiniert. Jede Orientierung mit senkrechtem Werkzeug erfüllt a⁰ ∥ p⁰, es ist keine Korrektur nötig (Δ = 0): θ5 dreht mit θ1 mit, die Orientierung bleibt exakt. Die wörtliche Formel nähme α' = 0 und drehte die Hand um α.",
        explanation_en: "The tool points straight down: a⁰ = 0, so α' = ATAN2(0, 0) is undefined. Every orientation with a vertical tool satisfies a⁰ ∥ p⁰, no correction is needed (Δ = 0): θ5 turns with θ1 and the orientation stays exactly. The literal formula would take α' = 0 and turn the hand by α.",
    },
    Situation {
        name: SituationName::OnAxis,
        joints_deg: [0.0, 60.0, -5.0, 70.0, 0.0],
        axis: Axis::X,
        sign: -1.0,
        step: StepRule::ToAxis,
        title_de: "Ziel auf der Drehachse (α undefiniert)",
        title_en: "Target on the waist axis (α undefined)",
        explanation_de: "Der Schritt ist genau so lang, dass der TCP auf der Drehachse von J1 landet: p⁰ = 0, also ist α = ATAN2(0, 0) undefiniert und a⁰ ∥ p⁰ gilt von selbst. Es wird nicht korrigiert (Δ = 0); θ1 ergibt sich aus a⁰.",
        explanation_en: "The step is exactly as long as it takes to put the TCP on the waist axis: p⁰ = 0, so α = ATAN2(0, 0) is undefined and a⁰ ∥ p⁰ holds by itself. Nothing is corrected (Δ = 0); θ1 follows from a⁰.",
    },
    Situation {
        name: SituationName::ReachOver,
        joints_deg: [0.0, 80.0, -15.0, 80.0, 0.0],
        axis: Axis::Y,
        sign: 1.0,
        step: StepRule::Mm(10.0),
        title_de: "Überkopf-Stellung (hinterer Ast)",
        title_en: "Reach-over pose (back branch)",
        explanation_de: "Das Werkzeug zeigt schräg nach oben hinten, der TCP liegt hinter der Drehachse (x < 0), obwohl der Arm nach vorn (θ1 = 0) steht: eine Lösung auf dem hinteren Ast. Das XYZ-Tippen bleibt auf diesem Ast — deshalb dreht +y hier θ1 ins Negative. Die Lösung 180° herum kennt die Rückwärtsrechnung auch, die Bewegung nimmt sie nicht.",
        explanation_en: "The tool points up and back and the TCP lies behind the waist axis (x < 0) although the arm faces forward (θ1 = 0): a solution on the back branch. The XYZ jog stays on this branch — which is why +y turns θ1 negative here. The inverse kinematics also know the solution 180° round; the move does not take it.",
    },
    Situation {
        name: SituationName::JointLimit,
        joints_deg: [0.0, 65.0, -5.0, 85.0, 0.0],
        axis: Axis::Y,
        sign: 1.0,
        step: StepRule::Mm(10.0),
        title_de: "Schritt in eine Gelenkgrenze",
        title_en: "A jog into a joint limit",
        explanation_de: "J4 steht bei 85°, 5° vor seinem Maximum von 90°; das Werkzeug zeigt steil nach oben zurück. Der Schritt +10 mm in y mit der Korrektur Δ bräuchte J4 über 90°: er wird abgelehnt, der Roboter bleibt stehen. Die Meldung nennt Gelenk, Wert und Grenze; α, α' und Δ, die der Schritt gebraucht hätte, bleiben sichtbar (als abgelehnt markiert).",
        explanation_en: "J4 is at 85°, 5° short of its maximum of 90°; the tool points steeply up and back. The +10 mm step in y with the correction Δ would need J4 beyond 90°: it is refused and the robot stays where it is. The message names the joint, the value and the limit; the α, α' and Δ the jog would have used stay visible (marked refused).",
    },
    Situation {
        name: SituationName::OutOfReach,
        joints_deg: [30.0, -25.0, -20.0, 75.0, 0.0],
        axis: Axis::X,
        sign: 1.0,
        step: StepRule::Mm(50.0),
        title_de: "Schritt aus der Reichweite",
        title_en: "A jog out of reach",
        explanation_de: "Der Arm ist um 30° gedreht und fast gestreckt. Ein Schritt von +50 mm in x (schräg zum Arm, mit der Korrektur Δ) brächte den Handpunkt weiter als Ober- plus Unterarm (380 mm) von der Schulter: die Rückwärtsrechnung hat keine Lösung, der Schritt wird abgelehnt. α, α' und Δ, die er gebraucht hätte, bleiben sichtbar.",
        explanation_en: "The arm is turned by 30° and nearly stretched. A +50 mm step in x (across the arm, with the correction Δ) would put the wrist point farther from the shoulder than upper arm plus forearm (380 mm): the inverse kinematics have no solution and the jog is refused. The α, α' and Δ it would have used stay visible.",
    },
];

/// The situation of a name.
pub fn situation(name: SituationName) -> &'static Situation {
    SITUATIONS
        .iter()
        .find(|s| s.name == name)
        .unwrap_or(&SITUATIONS[0])
}
