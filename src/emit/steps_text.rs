//! The step log as plain text for a terminal.

use crate::derive::Derivation;
use crate::print::text;
use crate::steps::Stage;

/// Every step: its number, rule id, sentence, condition and equations.
pub fn steps_text(d: &Derivation) -> String {
    super::in_reading_order(d, || {
        let mut out = format!("{} ({})\n", d.model.title, d.model.file);
        let mut stage = None;
        for (i, s) in d.steps.steps().iter().enumerate() {
            if stage != Some(s.stage) {
                stage = Some(s.stage);
                out.push_str(match s.stage {
                    Stage::Model => "\n== Equation of motion ==\n",
                    Stage::General => "\n== General solution ==\n",
                    Stage::Numeric => "\n== With the numbers ==\n",
                });
            }
            out.push_str(&format!("\n{:>2}. [{}] {}", i + 1, s.rule.id(), s.text));
            // The module's equation numbers are for undamped systems only.
            if let Some(c) = s.cites.filter(|_| d.damping.is_none()) {
                out.push_str(&format!(" {c}"));
            }
            out.push('\n');
            if let Some(c) = &s.condition {
                out.push_str(&format!("    (case {c})\n"));
            }
            for e in &s.equations {
                out.push_str(&format!("      {} = {}\n", text(&e.lhs), text(&e.rhs)));
            }
        }
        out
    })
}
