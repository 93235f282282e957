//! A fast reader for the small part of TOML that derivation files use, giving exactly the
//! [`RawFile`] that `toml::from_str` gives (values, byte spans and the order of `parameters`),
//! or `None` for anything outside that part, which the caller then hands to `toml` unchanged:
//! every error message, and every unusual but valid file, still comes from the `toml` crate.
//!
//! The subset, line by line (a line ends with LF or CRLF, or at the end of the input):
//!
//! - blank lines, and comments `# ...` on their own line or after a key-value or a header;
//! - `key = value`, with spaces or tabs around the `=` and at the start of the line, where the
//!   key is bare (`A-Z a-z 0-9 _ -`, not dotted, not quoted);
//! - a header `[coordinate]`, `[parameters]`, `[initial]`, `[balance]` or `[energy]` (spaces or
//!   tabs allowed inside the brackets), each at most once; the keys before the first header are
//!   the top-level ones;
//! - values: single-line basic strings `"..."` with the escapes `\b \t \n \f \r \" \\` only,
//!   single-line literal strings `'...'`, decimal integers and floats (sign, `_` between digits,
//!   fraction, exponent; an integer must fit an `i64`, a float must be finite), inline tables
//!   `{ k = v, ... }` of such scalars on one line without a trailing comma, and arrays `[ ... ]`
//!   of such inline tables, which may span lines and hold comments and a trailing comma;
//! - only the keys and value types the `deny_unknown_fields` structs of [`raw`](super::raw)
//!   accept, each at most once.
//!
//! Everything else gives `None`: multi-line strings, other escapes, dotted or quoted keys,
//! arrays of tables, sub-tables, dates, booleans, `inf`/`nan`, hex/octal/binary integers,
//! control characters, a lone CR, a byte-order mark, duplicate keys or tables, a value of the
//! wrong type, an unknown key, an integer outside `i64`, a float that overflows.
//!
//! Spans are the ones `toml` gives: a string's token including its quotes, a number's token as
//! written, an inline table from `{` to `}`, a `[table]` from `[` to `]` of its header, a key its
//! bare text. `parameters` comes out sorted by key (byte order): `toml` (without its
//! `preserve_order` feature) collects a table in a `BTreeMap` before serde sees it. Debug builds
//! check every `Some` against `toml` (see `assert_same_as_toml`).

use super::raw::{RawBalance, RawCoordinate, RawEnergy, RawFile, RawInitial, RawParameter};
use super::raw::{RawTerm, Text};
use indexmap::IndexMap;
use toml::Spanned;

/// Reads `source` if it is inside the subset described in the module documentation.
pub(super) fn read(source: &str) -> Option<RawFile> {
    let mut p = Scanner {
        text: source,
        bytes: source.as_bytes(),
        pos: 0,
    };
    let mut file = RawFile {
        name: None,
        title: None,
        duration: None,
        approximation: None,
        coordinate: None,
        parameters: None,
        initial: None,
        // `[prescribed]` is outside the subset: a file with it goes to `toml`.
        prescribed: None,
        balance: None,
        energy: None,
        // `[exercise]` is outside the subset too.
        exercise: None,
    };
    let mut section = Section::Root;
    loop {
        p.skip_ws();
        match p.peek() {
            None => break,
            Some(b'\n' | b'\r' | b'#') => {}
            Some(b'[') => section = p.header(&mut file)?,
            Some(_) => {
                let (key, value) = p.keyval()?;
                store(&mut file, section, key, value)?;
            }
        }
        p.end_of_line()?;
    }
    if let Some(parameters) = &mut file.parameters {
        parameters.sort_keys();
    }
    Some(file)
}

/// Panics unless `raw` (from [`read`]) is exactly what `toml` reads from `source`, spans
/// included.
#[cfg(debug_assertions)]
pub(super) fn assert_same_as_toml(source: &str, raw: &RawFile) {
    let by_toml = toml::from_str::<RawFile>(source);
    match by_toml {
        Ok(by_toml) => assert!(
            same(raw, &by_toml),
            "quick_toml::read differs from toml on\n{source}\nquick: {raw:#?}\ntoml: {by_toml:#?}"
        ),
        Err(e) => panic!("quick_toml::read accepted what toml rejects ({e}):\n{source}"),
    }
}

/// Whether two files are the same, spans included. `Spanned`'s `PartialEq` ignores the spans,
/// so this compares the `Debug` texts, which show them (and floats exactly, `-0.0` included).
#[cfg(any(test, debug_assertions))]
fn same(a: &RawFile, b: &RawFile) -> bool {
    format!("{a:?}") == format!("{b:?}")
}

/// The table the next key-value belongs to.
#[derive(Clone, Copy)]
enum Section {
    Root,
    Coordinate,
    Parameters,
    Initial,
    Balance,
    Energy,
}

/// A scalar value.
enum Scalar {
    Str(String),
    Int(i64),
    Float(f64),
}

/// An inline table of scalars, in file order.
type Table<'a> = Vec<(&'a str, Spanned<Scalar>)>;

/// A value as written after `=`.
enum Value<'a> {
    Scalar(Spanned<Scalar>),
    Table(Spanned<Table<'a>>),
    Array(Vec<Spanned<Table<'a>>>),
}

struct Scanner<'a> {
    text: &'a str,
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Scanner<'a> {
    fn peek(&self) -> Option<u8> {
        self.bytes.get(self.pos).copied()
    }

    /// Consumes `byte` if it comes next.
    fn eat(&mut self, byte: u8) -> bool {
        let found = self.peek() == Some(byte);
        if found {
            self.pos += 1;
        }
        found
    }

    fn skip_ws(&mut self) {
        while matches!(self.peek(), Some(b' ' | b'\t')) {
            self.pos += 1;
        }
    }

    /// Optional spaces, an optional comment, then a newline (consumed) or the end of the input.
    fn end_of_line(&mut self) -> Option<()> {
        self.skip_ws();
        if self.eat(b'#') {
            // Printable characters and tabs only (the comment rule of TOML).
            while matches!(self.peek(), Some(b'\t' | 0x20..=0x7e | 0x80..)) {
                self.pos += 1;
            }
        }
        match self.peek() {
            None => Some(()),
            Some(b'\n') => {
                self.pos += 1;
                Some(())
            }
            Some(b'\r') if self.bytes.get(self.pos + 1) == Some(&b'\n') => {
                self.pos += 2;
                Some(())
            }
            _ => None,
        }
    }

    /// Spaces, tabs, comments and newlines, as allowed between the elements of an array.
    fn skip_ws_comments_newlines(&mut self) -> Option<()> {
        loop {
            self.skip_ws();
            match self.peek() {
                Some(b'#' | b'\n' | b'\r') => self.end_of_line()?,
                _ => return Some(()),
            }
        }
    }

    /// A bare key (not followed by a dot), with its span.
    fn key(&mut self) -> Option<Spanned<&'a str>> {
        let start = self.pos;
        while matches!(
            self.peek(),
            Some(b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'_' | b'-')
        ) {
            self.pos += 1;
        }
        if self.pos == start {
            return None;
        }
        let span = start..self.pos;
        let key = self.text.get(span.clone())?;
        self.skip_ws();
        if self.peek() == Some(b'.') {
            return None;
        }
        Some(Spanned::new(span, key))
    }

    /// `[name]`, which must be a known table not seen before; the section it opens.
    fn header(&mut self, file: &mut RawFile) -> Option<Section> {
        let start = self.pos;
        self.pos += 1; // `[`
        self.skip_ws();
        let key = self.key()?;
        if !self.eat(b']') {
            return None;
        }
        let span = start..self.pos;
        let section = match *key.get_ref() {
            "coordinate" => {
                let c = RawCoordinate {
                    symbol: None,
                    unit: None,
                    motion: None,
                };
                set(&mut file.coordinate, Spanned::new(span, c))?;
                Section::Coordinate
            }
            "parameters" => {
                set(&mut file.parameters, IndexMap::new())?;
                Section::Parameters
            }
            "initial" => {
                let i = RawInitial {
                    position: None,
                    velocity: None,
                };
                set(&mut file.initial, Spanned::new(span, i))?;
                Section::Initial
            }
            "balance" => {
                let b = RawBalance {
                    inertia: None,
                    terms: None,
                };
                set(&mut file.balance, Spanned::new(span, b))?;
                Section::Balance
            }
            "energy" => {
                let e = RawEnergy {
                    kinetic: None,
                    potential: None,
                    dissipation: None,
                    forces: None,
                };
                set(&mut file.energy, Spanned::new(span, e))?;
                Section::Energy
            }
            _ => return None,
        };
        Some(section)
    }

    /// `key = value`.
    fn keyval(&mut self) -> Option<(Spanned<&'a str>, Value<'a>)> {
        let key = self.key()?;
        if !self.eat(b'=') {
            return None;
        }
        self.skip_ws();
        let value = match self.peek()? {
            b'{' => Value::Table(self.inline_table()?),
            b'[' => Value::Array(self.array()?),
            _ => Value::Scalar(self.scalar()?),
        };
        Some((key, value))
    }

    /// `[ {...}, {...}, ]`: an array of inline tables.
    fn array(&mut self) -> Option<Vec<Spanned<Table<'a>>>> {
        self.pos += 1; // `[`
        let mut items = Vec::new();
        loop {
            self.skip_ws_comments_newlines()?;
            if self.eat(b']') {
                return Some(items);
            }
            if self.peek() != Some(b'{') {
                return None;
            }
            items.push(self.inline_table()?);
            self.skip_ws_comments_newlines()?;
            if !self.eat(b',') {
                self.skip_ws_comments_newlines()?;
                return self.eat(b']').then_some(items);
            }
        }
    }

    /// `{ key = scalar, ... }` on one line, without a trailing comma.
    fn inline_table(&mut self) -> Option<Spanned<Table<'a>>> {
        let start = self.pos;
        self.pos += 1; // `{`
        let mut entries = Table::new();
        self.skip_ws();
        if !self.eat(b'}') {
            loop {
                let key = self.key()?;
                if !self.eat(b'=') {
                    return None;
                }
                self.skip_ws();
                let value = self.scalar()?;
                entries.push((key.into_inner(), value));
                self.skip_ws();
                if self.eat(b'}') {
                    break;
                }
                if !self.eat(b',') {
                    return None;
                }
                self.skip_ws();
            }
        }
        Some(Spanned::new(start..self.pos, entries))
    }

    /// A single-line string or a decimal number.
    fn scalar(&mut self) -> Option<Spanned<Scalar>> {
        let start = self.pos;
        let value = match self.peek()? {
            b'"' => Scalar::Str(self.basic_string()?),
            b'\'' => Scalar::Str(self.literal_string()?),
            b'0'..=b'9' | b'+' | b'-' => {
                while matches!(
                    self.peek(),
                    Some(b'0'..=b'9' | b'A'..=b'Z' | b'a'..=b'z' | b'_' | b'+' | b'-' | b'.')
                ) {
                    self.pos += 1;
                }
                number(self.text.get(start..self.pos)?)?
            }
            _ => return None,
        };
        Some(Spanned::new(start..self.pos, value))
    }

    /// `"..."` with the simple escapes only.
    fn basic_string(&mut self) -> Option<String> {
        self.pos += 1; // `"`
        if self.peek() == Some(b'"') && self.bytes.get(self.pos + 1) == Some(&b'"') {
            return None; // `"""`: multi-line
        }
        let mut out = String::new();
        let mut run = self.pos; // start of the text not yet copied to `out`
        loop {
            match self.peek()? {
                b'"' => {
                    out.push_str(self.text.get(run..self.pos)?);
                    self.pos += 1;
                    return Some(out);
                }
                b'\\' => {
                    out.push_str(self.text.get(run..self.pos)?);
                    out.push(match self.bytes.get(self.pos + 1)? {
                        b'b' => '\u{8}',
                        b't' => '\t',
                        b'n' => '\n',
                        b'f' => '\u{c}',
                        b'r' => '\r',
                        b'"' => '"',
                        b'\\' => '\\',
                        _ => return None,
                    });
                    self.pos += 2;
                    run = self.pos;
                }
                b'\t' | 0x20..=0x7e | 0x80.. => self.pos += 1,
                _ => return None,
            }
        }
    }

    /// `'...'`.
    fn literal_string(&mut self) -> Option<String> {
        self.pos += 1; // `'`
        if self.peek() == Some(b'\'') && self.bytes.get(self.pos + 1) == Some(&b'\'') {
            return None; // `'''`: multi-line
        }
        let start = self.pos;
        loop {
            match self.peek()? {
                b'\'' => {
                    let s = self.text.get(start..self.pos)?.to_string();
                    self.pos += 1;
                    return Some(s);
                }
                b'\t' | 0x20..=0x7e | 0x80.. => self.pos += 1,
                _ => return None,
            }
        }
    }
}

/// A decimal integer or float as TOML writes them, valued as `toml` does: the text without its
/// underscores, read by `i64::from_str` or `f64::from_str`.
fn number(token: &str) -> Option<Scalar> {
    let b = token.as_bytes();
    /// `DIGIT *( DIGIT / "_" DIGIT )` from `i`; where it ends.
    fn digits(b: &[u8], mut i: usize) -> Option<usize> {
        if !b.get(i)?.is_ascii_digit() {
            return None;
        }
        i += 1;
        loop {
            match b.get(i) {
                Some(c) if c.is_ascii_digit() => i += 1,
                Some(b'_') if b.get(i + 1).is_some_and(u8::is_ascii_digit) => i += 2,
                _ => return Some(i),
            }
        }
    }
    let mut i = usize::from(matches!(b.first(), Some(b'+' | b'-')));
    let int_start = i;
    i = digits(b, i)?;
    if b[int_start] == b'0' && i > int_start + 1 {
        return None; // leading zero
    }
    let mut float = false;
    if b.get(i) == Some(&b'.') {
        float = true;
        i = digits(b, i + 1)?;
    }
    if matches!(b.get(i), Some(b'e' | b'E')) {
        float = true;
        i += 1;
        if matches!(b.get(i), Some(b'+' | b'-')) {
            i += 1;
        }
        i = digits(b, i)?;
    }
    if i != b.len() {
        return None;
    }
    let owned: String;
    let clean = if token.contains('_') {
        owned = token.chars().filter(|&c| c != '_').collect();
        &owned
    } else {
        token
    };
    if float {
        let v: f64 = clean.parse().ok()?;
        v.is_finite().then_some(Scalar::Float(v))
    } else {
        clean.parse().ok().map(Scalar::Int)
    }
}

/// Sets `slot` unless it is already set (a duplicate key).
fn set<T>(slot: &mut Option<T>, value: T) -> Option<()> {
    slot.is_none().then(|| *slot = Some(value))
}

/// Puts `key = value` of `section` into `file`, if the key is known, new, and of the right type.
fn store(file: &mut RawFile, section: Section, key: Spanned<&str>, value: Value) -> Option<()> {
    let k = *key.get_ref();
    match section {
        Section::Root => match k {
            "name" => set(&mut file.name, string(value)?),
            "title" => set(&mut file.title, string(value)?),
            "approximation" => set(&mut file.approximation, string(value)?),
            "duration" => set(&mut file.duration, float(value)?),
            _ => None,
        },
        Section::Coordinate => {
            let c = file.coordinate.as_mut()?.get_mut();
            match k {
                "symbol" => set(&mut c.symbol, string(value)?),
                "unit" => set(&mut c.unit, string(value)?),
                "motion" => set(&mut c.motion, string(value)?),
                _ => None,
            }
        }
        Section::Parameters => {
            let parameters = file.parameters.as_mut()?;
            let Value::Table(table) = value else {
                return None;
            };
            let parameter = parameter(table)?;
            let key = Spanned::new(key.span(), k.to_string());
            parameters.insert(key, parameter).is_none().then_some(())
        }
        Section::Initial => {
            let i = file.initial.as_mut()?.get_mut();
            match k {
                "position" => set(&mut i.position, text(value)?),
                "velocity" => set(&mut i.velocity, text(value)?),
                _ => None,
            }
        }
        Section::Balance => {
            let b = file.balance.as_mut()?.get_mut();
            match k {
                "inertia" => set(&mut b.inertia, string(value)?),
                "terms" => set(&mut b.terms, terms(value)?),
                _ => None,
            }
        }
        Section::Energy => {
            let e = file.energy.as_mut()?.get_mut();
            match k {
                "kinetic" => set(&mut e.kinetic, string(value)?),
                "potential" => set(&mut e.potential, string(value)?),
                "dissipation" => set(&mut e.dissipation, string(value)?),
                "forces" => set(&mut e.forces, terms(value)?),
                _ => None,
            }
        }
    }
}

fn scalar_string(s: Spanned<Scalar>) -> Option<Spanned<String>> {
    let span = s.span();
    match s.into_inner() {
        Scalar::Str(v) => Some(Spanned::new(span, v)),
        _ => None,
    }
}

/// A string, as serde reads a `String`.
fn string(value: Value) -> Option<Spanned<String>> {
    match value {
        Value::Scalar(s) => scalar_string(s),
        _ => None,
    }
}

/// A number, as serde reads an `f64` (an integer converted with `as`).
fn float(value: Value) -> Option<Spanned<f64>> {
    let Value::Scalar(s) = value else {
        return None;
    };
    let span = s.span();
    match s.into_inner() {
        Scalar::Int(i) => Some(Spanned::new(span, i as f64)),
        Scalar::Float(v) => Some(Spanned::new(span, v)),
        Scalar::Str(_) => None,
    }
}

/// A string or a number, as `Text`'s `Deserialize` reads it.
fn scalar_text(s: Spanned<Scalar>) -> Spanned<Text> {
    let span = s.span();
    let text = match s.into_inner() {
        Scalar::Str(v) => Text::Expr(v),
        Scalar::Int(i) => Text::Number(i.to_string()),
        // `number` only gives finite floats.
        Scalar::Float(v) => Text::Number(format!("{v}")),
    };
    Spanned::new(span, text)
}

fn text(value: Value) -> Option<Spanned<Text>> {
    match value {
        Value::Scalar(s) => Some(scalar_text(s)),
        _ => None,
    }
}

/// `{ value = ..., unit = ..., about = ... }`.
fn parameter(table: Spanned<Table>) -> Option<Spanned<RawParameter>> {
    let span = table.span();
    let mut p = RawParameter {
        value: None,
        unit: None,
        about: None,
        // `vary` (an array or a table inside the inline table) is outside the subset.
        vary: None,
    };
    for (key, value) in table.into_inner() {
        match key {
            "value" => set(&mut p.value, scalar_text(value))?,
            "unit" => set(&mut p.unit, scalar_string(value)?)?,
            "about" => set(&mut p.about, scalar_string(value)?.into_inner())?,
            _ => return None,
        }
    }
    Some(Spanned::new(span, p))
}

/// `[ { label = ..., expr = ... }, ... ]`.
fn terms(value: Value) -> Option<Vec<Spanned<RawTerm>>> {
    let Value::Array(items) = value else {
        return None;
    };
    items
        .into_iter()
        .map(|table| {
            let span = table.span();
            let mut t = RawTerm {
                label: None,
                expr: None,
            };
            for (key, value) in table.into_inner() {
                match key {
                    "label" => set(&mut t.label, scalar_string(value)?)?,
                    "expr" => set(&mut t.expr, scalar_string(value)?)?,
                    _ => return None,
                }
            }
            Some(Spanned::new(span, t))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::{Path, PathBuf};

    /// Whether `read` agrees with `toml` on `source`: `Ok(true)` if it took the fast path and
    /// gave exactly `toml`'s result, `Ok(false)` if it left the file to `toml`, `Err` otherwise.
    fn agree(source: &str) -> Result<bool, String> {
        let Some(quick) = read(source) else {
            return Ok(false);
        };
        match toml::from_str::<RawFile>(source) {
            Ok(by_toml) if same(&quick, &by_toml) => Ok(true),
            Ok(by_toml) => Err(format!(
                "differs from toml on\n{source:?}\nquick: {quick:#?}\ntoml: {by_toml:#?}"
            )),
            Err(e) => Err(format!("accepts what toml rejects ({e}):\n{source:?}")),
        }
    }

    fn toml_files(dir: &Path, out: &mut Vec<PathBuf>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() {
                toml_files(&path, out);
            } else if path.extension().is_some_and(|e| e == "toml") {
                out.push(path);
            }
        }
    }

    fn files_under(dir: &str) -> Vec<(PathBuf, String)> {
        let mut paths = Vec::new();
        toml_files(&Path::new(env!("CARGO_MANIFEST_DIR")).join(dir), &mut paths);
        paths.sort();
        paths
            .into_iter()
            .map(|p| {
                let text = std::fs::read_to_string(&p).unwrap();
                (p, text)
            })
            .collect()
    }

    #[test]
    fn bundled_derivations_take_the_fast_path() {
        let files = files_under("derivations");
        assert!(files.len() >= 10, "found only {} derivations", files.len());
        for (path, text) in &files {
            // `[prescribed]` is outside the subset: such a file is read by `toml`, and agrees.
            let fast = !text.contains("\n[prescribed]");
            assert_eq!(agree(text), Ok(fast), "{}", path.display());
        }
    }

    #[test]
    fn every_test_file_agrees_with_toml() {
        let mut files = files_under("tests");
        files.extend(files_under("fuzz/corpus"));
        assert!(files.len() >= 30, "found only {} test files", files.len());
        let mut fast = 0;
        for (path, text) in &files {
            fast += usize::from(agree(text).unwrap_or_else(|e| panic!("{}: {e}", path.display())));
        }
        // Most of the error files are valid TOML with a mistake the checker finds.
        assert!(
            fast * 2 > files.len(),
            "only {fast} of {} fast",
            files.len()
        );
    }

    #[test]
    fn the_comparison_sees_spans_and_order() {
        let a = read("name = \"x\"").unwrap();
        let b = read(" name = \"x\"").unwrap();
        assert_eq!(
            a.name.as_ref().unwrap().get_ref(),
            b.name.as_ref().unwrap().get_ref()
        );
        assert!(!same(&a, &b));
        assert!(same(&a, &read("name = \"x\"").unwrap()));
        // The same entries in another order.
        let p = "[parameters]\na = { value = 1 }\nb = { value = 2 }\n";
        let mut c = read(p).unwrap();
        let d = read(p).unwrap();
        assert!(same(&c, &d));
        c.parameters.as_mut().unwrap().swap_indices(0, 1);
        assert!(!same(&c, &d));
        // A number's span is its token, a string's includes the quotes.
        let e = read("duration = 2.0 # s\ntitle = 'T'").unwrap();
        assert_eq!(e.duration.unwrap().span(), 11..14);
        assert_eq!(e.title.unwrap().span(), 27..30);
    }

    /// Snippets inside the subset: each must take the fast path and agree with `toml`.
    #[test]
    fn the_subset_agrees_with_toml() {
        let fast = [
            "",
            "\n\n# only a comment\n",
            "name = \"a\"",
            "name=\"a\"#c",
            "\tname\t=\t\"a\"\t#\tc\t\n",
            "name = \"a\"\r\ntitle = \"b\"\r\n",
            "name = 'lit \\ \" eral'",
            "name = \"esc \\\" \\\\ \\n \\t \\r \\b \\f end\"",
            "name = \"\"",
            "name = ''",
            "title = \"non-ASCII: ≈ θ ω² — é\" # ≈ too",
            "duration = 10",
            "duration = 0",
            "duration = -0",
            "duration = +7",
            "duration = 1_000",
            "duration = 2.0",
            "duration = -0.0",
            "duration = +0.5",
            "duration = 1e3",
            "duration = 1E-3",
            "duration = 1.5e+2",
            "duration = 6.626e-34",
            "duration = 1_2.3_4e5_6",
            "duration = 0.1",
            "duration = 9007199254740993",
            "duration = 9223372036854775807",
            "duration = -9223372036854775808",
            "duration = 1.7976931348623157e308",
            "duration = 1e-400",
            "[initial]\nposition = 3\nvelocity = -2.50",
            "[initial]\nposition = 1e-3\nvelocity = 0.1",
            "[initial]\nposition = 1_000\nvelocity = \"x'\"",
            "[initial]\nposition = 123456789012345678\nvelocity = 1e22",
            "[initial]\nposition = 0.30000000000000004\nvelocity = 5e-324",
            "[coordinate]",
            "[ coordinate ]\n[\tinitial\t]",
            "[coordinate]\nsymbol = \"x\"\nunit = \"m\"\nmotion = \"translation\"",
            "[parameters]",
            "[parameters]\nk = {}\nm = { }",
            "[parameters]\nzeta = { value = 1 }\nZ = { value = 2 }\n_a = { value = 3 }\n-b = { value = 4 }\n0 = { value = 5 }\nab = { value = 6 }\na = { value = 7 }",
            "[parameters]\nk={value=\"1\",unit=\"N\",about=\"x\"}",
            "[parameters]\nk = { about = 'x', unit = 'N', value = 2.5 }",
            "[balance]\nterms = []",
            "[balance]\nterms = [ ]",
            "[balance]\nterms = [\n]",
            "[balance]\nterms = [{}]",
            "[balance]\ninertia = \"m\"\nterms = [\n  # a comment\n  { label = \"a\", expr = \"b\" }, # another\n\n  { expr = \"c\" }\n  ,\n]",
            "[balance]\nterms = [{label=\"a\"},{label=\"b\"},]",
            "[balance]\r\nterms = [\r\n  { label = \"a\" },\r\n]\r\n",
            "[energy]\nkinetic = \"1/2*m*x'^2\"\npotential = \"p\"\ndissipation = \"d\"\nforces = [ { label = \"f\", expr = \"F\" } ]",
            "name = \"a\"\n[energy]\n[balance]\n[initial]\n[parameters]\n[coordinate]\n",
        ];
        for source in fast {
            assert_eq!(agree(source), Ok(true), "{source:?}");
        }
    }

    /// Snippets outside the subset (valid or not): `read` must leave them to `toml`.
    #[test]
    fn outside_the_subset_is_left_to_toml() {
        let slow = [
            "\u{feff}name = \"a\"",
            "name = \"a\"\rtitle = \"b\"",
            "name = \"a\" # bell \u{7}",
            "name = \"tab\ttab\" # ok but \u{7f}",
            "name = \"a\u{1}\"",
            "name = \"\"\"a\"\"\"",
            "name = '''a'''",
            "name = \"\\u00e9\"",
            "name = \"\\e\"",
            "name = \"\\x41\"",
            "name = \"\\q\"",
            "name = \"a",
            "name = \"a\" \"b\"",
            "name = \"a\"title = \"b\"",
            "name = ",
            "name",
            "= \"a\"",
            "\"name\" = \"a\"",
            "'name' = \"a\"",
            "name.x = \"a\"",
            "name = \"a\"\nname = \"b\"",
            "name = 1",
            "name = true",
            "name = [\"a\"]",
            "nam = \"a\"",
            "duration = \"10\"",
            "duration = true",
            "duration = inf",
            "duration = +inf",
            "duration = nan",
            "duration = 0x10",
            "duration = 0o10",
            "duration = 0b10",
            "duration = 010",
            "duration = 00",
            "duration = 0_1",
            "duration = 1__0",
            "duration = _1",
            "duration = 1_",
            "duration = 1._5",
            "duration = 1.",
            "duration = .5",
            "duration = 1e",
            "duration = 1e+",
            "duration = 1e_5",
            "duration = 1.5.5",
            "duration = ++1",
            "duration = +-1",
            "duration = -",
            "duration = 1e400",
            "duration = -1e400",
            "duration = 9223372036854775808",
            "duration = 1979-05-27",
            "duration = 07:32:00",
            "duration = 1979-05-27 07:32:00",
            "duration = 1 2",
            "duration = 10s",
            "[initial]\nposition = 18446744073709551615",
            "[initial]\nposition = nan",
            "[coordinate]\n[coordinate]",
            "[parameters]\n[parameters]",
            "[[balance]]",
            "[balance.terms]",
            "[balance] x",
            "[balance",
            "[]",
            "[other]",
            "[coordinate]\nname = \"a\"",
            "[coordinate]\nsymbol = 'x'\nsymbol = 'y'",
            "[parameters]\nk = { value = 1 }\nk = { value = 2 }",
            "[parameters]\nk = \"1\"",
            "[parameters]\nk = { value = 1, value = 2 }",
            "[parameters]\nk = { value = 1, }",
            "[parameters]\nk = { value = 1,\n unit = \"m\" }",
            "[parameters]\nk = { value = 1 # c\n}",
            "[parameters]\nk = { value = [1] }",
            "[parameters]\nk = { value = { a = 1 } }",
            "[parameters]\nk = { other = 1 }",
            "[parameters]\nk = { unit = 1 }",
            "[parameters]\nk.value = 1",
            "[parameters]\nk = { value.x = 1 }",
            "[parameters]\nk = { value = 1",
            "[balance]\nterms = [ { label = \"a\" }",
            "[balance]\nterms = [ , ]",
            "[balance]\nterms = [ { label = \"a\" },, ]",
            "[balance]\nterms = [ { label = \"a\" } { label = \"b\" } ]",
            "[balance]\nterms = [ \"a\" ]",
            "[balance]\nterms = [ [ ] ]",
            "[balance]\nterms = [ { label = 1 } ]",
            "[balance]\nterms = [ { other = \"a\" } ]",
            "[balance]\nterms = { label = \"a\" }",
            "[balance]\nterms = [ { label = \"a\" } ] x",
            "[balance]\nterms = [ # \u{0}\n ]",
            "[balance]\ninertia = \"m\"\ninertia = \"m\"",
            "[energy]\nforces = \"f\"",
            "coordinate = { symbol = \"x\" }",
            "parameters = {}",
        ];
        for source in slow {
            assert_eq!(agree(source), Ok(false), "{source:?}");
        }
    }

    /// A small deterministic generator (64-bit LCG, top bits).
    struct Lcg(u64);
    impl Lcg {
        fn below(&mut self, n: usize) -> usize {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((self.0 >> 33) as usize) % n.max(1)
        }
    }

    /// Variants of `text`: line edits, whitespace and comment changes, CRLF, and single-byte
    /// deletions, duplications and insertions.
    fn variants(text: &str, seed: u64) -> Vec<Vec<u8>> {
        let mut out: Vec<Vec<u8>> = Vec::new();
        let lines: Vec<&str> = text.split_inclusive('\n').collect();
        let join = |ls: &[&str]| ls.concat().into_bytes();
        out.push(text.replace('\n', "\r\n").into_bytes());
        out.push(text.replace(" = ", "=").into_bytes());
        out.push(text.replace(" = ", "\t=\t").into_bytes());
        out.push(text.replace("  ", "\t").into_bytes());
        out.push(text.replace(", ", ",").into_bytes());
        out.push(text.replace("{ ", "{").replace(" }", "}").into_bytes());
        out.push(text.replace(" #", "#").into_bytes());
        out.push(text.replace('\n', " \n").into_bytes());
        out.push(text.replace(",\n]", "\n]").into_bytes());
        out.push(text.trim_end().as_bytes().to_vec());
        for i in 0..lines.len() {
            let mut ls = lines.clone();
            ls.remove(i);
            out.push(join(&ls));
            let mut ls = lines.clone();
            ls.insert(i, lines[i]);
            out.push(join(&ls));
            if i + 1 < lines.len() {
                let mut ls = lines.clone();
                ls.swap(i, i + 1);
                out.push(join(&ls));
            }
            for extra in ["# inserted comment\n", "\n", "  \t\n", "\r\n", "[energy]\n"] {
                let mut ls = lines.clone();
                ls.insert(i, extra);
                out.push(join(&ls));
            }
            let mut ls = lines.clone();
            let indented = format!("\t{}", lines[i]);
            ls[i] = &indented;
            out.push(join(&ls));
        }
        let bytes = text.as_bytes();
        const INSERT: &[u8] = b" \t\n\r#=,.{}[]\"'\\_+-0159eEx";
        let mut rng = Lcg(seed);
        for pos in 0..=bytes.len() {
            if pos < bytes.len() {
                let mut v = bytes.to_vec();
                v.remove(pos);
                out.push(v);
                if pos % 2 == 0 {
                    let mut v = bytes.to_vec();
                    v.insert(pos, bytes[pos]);
                    out.push(v);
                }
            }
            for _ in 0..2 {
                let mut v = bytes.to_vec();
                v.insert(pos, INSERT[rng.below(INSERT.len())]);
                out.push(v);
            }
        }
        // A few non-ASCII and control insertions (some split a character: not UTF-8, skipped).
        for _ in 0..200 {
            let pos = rng.below(bytes.len() + 1);
            let extra: &[u8] = match rng.below(4) {
                0 => "é".as_bytes(),
                1 => b"\x00",
                2 => b"\x7f",
                _ => "\u{feff}".as_bytes(),
            };
            let mut v = bytes.to_vec();
            v.splice(pos..pos, extra.iter().copied());
            out.push(v);
        }
        out
    }

    #[test]
    fn mutations_agree_with_toml() {
        let mut total = 0;
        let mut fast = 0;
        for (n, (path, text)) in files_under("derivations").iter().enumerate() {
            for v in variants(text, n as u64) {
                let Ok(v) = String::from_utf8(v) else {
                    continue;
                };
                total += 1;
                match agree(&v) {
                    Ok(took) => fast += usize::from(took),
                    Err(e) => panic!("variant of {}: {e}", path.display()),
                }
            }
        }
        // Enough variants stay in the subset for the comparison to mean something.
        assert!(total > 10_000 && fast * 4 > total, "{fast} fast of {total}");
    }

    #[test]
    fn truncations_never_panic_and_agree() {
        for (path, text) in files_under("derivations") {
            for end in (0..=text.len()).filter(|&i| text.is_char_boundary(i)) {
                let prefix = &text[..end];
                if let Err(e) = agree(prefix) {
                    panic!("prefix of {}: {e}", path.display());
                }
            }
        }
    }
}
