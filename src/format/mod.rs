//! Formatting for every emitter: numbers (`number`), units (`unit`) and names (`names`, the
//! one Greek-letter table).
//!
//! Each submodule reads its input once into parts and prints the parts per target, so that
//! the worked example, the web page, the plots, the steps and the code agree on what a
//! number, a unit or a name looks like:
//! - `number`: a decimal with six significant digits (`0.299272`, `1.5e-9`) for plain text,
//!   LaTeX (`1.5 \times 10^{-9}`) and HTML (`1.5 × 10<sup>−9</sup>`), and the exact decimals
//!   that read back as the rational they show.
//! - `unit`: a unit string as written in a file (`N*m/s^2`), read into tokens and printed as
//!   LaTeX text, LaTeX math, HTML or Unicode text; the unit of a rate.
//! - `names`: Greek letters spelled out (`omega`), as Unicode (`ω`), LaTeX (`\omega`) and
//!   ASCII identifiers, and the split of a name into base and subscripts.

pub mod escape;
pub mod names;
pub mod number;
pub mod unit;
