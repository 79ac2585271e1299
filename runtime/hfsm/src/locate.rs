//! Where things are in a project's JSON text: the line and column of each
//! value by its path (`machines[0].transitions[2].code`), and of a position
//! inside a string value (so a finding in a code fragment points at the
//! right character of the file).

use std::collections::HashMap;

/// Positions (1-based line, column) of every value in the JSON text, by path.
#[derive(Debug, Default)]
pub struct JsonMap {
    positions: HashMap<String, (usize, usize, usize)>,
    text: String,
}

struct Scanner<'a> {
    chars: Vec<char>,
    i: usize,
    /// Byte offset of `chars[i]` in the text.
    byte: usize,
    line: usize,
    col: usize,
    out: &'a mut HashMap<String, (usize, usize, usize)>,
}

impl Scanner<'_> {
    fn peek(&self) -> Option<char> {
        self.chars.get(self.i).copied()
    }
    fn bump(&mut self) -> Option<char> {
        let c = self.peek()?;
        self.i += 1;
        self.byte += c.len_utf8();
        if c == '\n' {
            self.line += 1;
            self.col = 1;
        } else {
            self.col += 1;
        }
        Some(c)
    }
    fn ws(&mut self) {
        while self.peek().is_some_and(char::is_whitespace) {
            self.bump();
        }
    }
    fn string(&mut self) -> String {
        let mut s = String::new();
        self.bump(); // opening quote
        while let Some(c) = self.bump() {
            match c {
                '"' => break,
                '\\' => {
                    if let Some(e) = self.bump() {
                        s.push(e);
                    }
                }
                c => s.push(c),
            }
        }
        s
    }
    fn value(&mut self, path: &str) {
        self.ws();
        self.out
            .insert(path.to_owned(), (self.line, self.col, self.byte));
        match self.peek() {
            Some('{') => {
                self.bump();
                loop {
                    self.ws();
                    match self.peek() {
                        Some('}') | None => {
                            self.bump();
                            break;
                        }
                        Some('"') => {
                            let key = self.string();
                            self.ws();
                            if self.peek() == Some(':') {
                                self.bump();
                            }
                            let p = if path.is_empty() {
                                key
                            } else {
                                format!("{path}.{key}")
                            };
                            self.value(&p);
                        }
                        // Separators and anything unexpected.
                        Some(_) => {
                            self.bump();
                        }
                    }
                }
            }
            Some('[') => {
                self.bump();
                let mut k = 0;
                loop {
                    self.ws();
                    match self.peek() {
                        Some(']') | None => {
                            self.bump();
                            break;
                        }
                        Some(',') => {
                            self.bump();
                        }
                        Some(_) => {
                            self.value(&format!("{path}[{k}]"));
                            k += 1;
                        }
                    }
                }
            }
            Some('"') => {
                self.string();
            }
            _ => {
                while self
                    .peek()
                    .is_some_and(|c| !matches!(c, ',' | '}' | ']') && !c.is_whitespace())
                {
                    self.bump();
                }
            }
        }
    }
}

impl JsonMap {
    pub fn new(text: &str) -> Self {
        let mut positions = HashMap::new();
        let mut s = Scanner {
            chars: text.chars().collect(),
            i: 0,
            byte: 0,
            line: 1,
            col: 1,
            out: &mut positions,
        };
        s.value("");
        JsonMap {
            positions,
            text: text.to_owned(),
        }
    }

    /// Line and column where the value at `path` starts.
    pub fn position(&self, path: &str) -> Option<(usize, usize)> {
        self.positions.get(path).map(|&(l, c, _)| (l, c))
    }

    /// Line and column in the file of line `line`, column `col` (1-based)
    /// of the decoded content of the string value at `path`.
    pub fn position_in_string(&self, path: &str, line: u32, col: u32) -> Option<(usize, usize)> {
        let mut found = None;
        let end = self.walk_string(path, |decoded, file, _| {
            if decoded == (line, col) {
                found = Some(file);
                return false;
            }
            true
        })?;
        Some(found.unwrap_or(end))
    }

    /// For each line of the decoded string value at `path`, the file
    /// position of its first character that is not blank (of its start
    /// when it is all blank): where a runtime error on that line points.
    pub fn line_starts_in_string(&self, path: &str) -> Vec<(usize, usize)> {
        let mut starts: Vec<(usize, usize)> = Vec::new();
        let mut line = 0_u32;
        let mut found = false;
        self.walk_string(path, |(dl, _), file, c| {
            if dl != line {
                line = dl;
                found = false;
                starts.push(file);
            }
            if !found && !c.is_whitespace() {
                found = true;
                if let Some(last) = starts.last_mut() {
                    *last = file;
                }
            }
            true
        });
        starts
    }

    /// Walk the string value at `path`, calling `visit` with each decoded
    /// (line, column), its file (line, column) and the decoded character
    /// (an escape other than `\t`, `\n`, `\r` counts as `x`) until it
    /// returns false;
    /// the file position where the walk stopped (the closing quote). `None`
    /// when there is no value at `path`; a value that is not a string
    /// stops at once.
    fn walk_string(
        &self,
        path: &str,
        mut visit: impl FnMut((u32, u32), (usize, usize), char) -> bool,
    ) -> Option<(usize, usize)> {
        let &(mut fl, mut fc, start) = self.positions.get(path)?;
        let mut chars = self.text.get(start..)?.chars().peekable();
        if chars.next() != Some('"') {
            return Some((fl, fc));
        }
        let (mut dl, mut dc) = (1_u32, 1_u32);
        fc += 1;
        while let Some(c) = chars.next() {
            if c == '"' {
                break;
            }
            let decoded = match (c, chars.peek()) {
                ('\\', Some('t')) => '\t',
                ('\\', Some('n')) => '\n',
                ('\\', Some('r')) => '\r',
                ('\\', _) => 'x',
                (c, _) => c,
            };
            if !visit((dl, dc), (fl, fc), decoded) {
                break;
            }
            match c {
                '\\' => {
                    let e = chars.next().unwrap_or(' ');
                    let width = if e == 'u' {
                        for _ in 0..4 {
                            chars.next();
                        }
                        6
                    } else {
                        2
                    };
                    fc += width;
                    if e == 'n' {
                        dl += 1;
                        dc = 1;
                    } else {
                        dc += 1;
                    }
                }
                '\n' => {
                    fl += 1;
                    fc = 1;
                    dc += 1;
                }
                _ => {
                    fc += 1;
                    dc += 1;
                }
            }
        }
        Some((fl, fc))
    }
}

/// Generated-file lines → project-file positions, for the code of every
/// state and transition: how a runtime error in the generated Lua is
/// reported where the user wrote the code. Built once per generated
/// version, off the control loop; looking a line up is a binary search.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct SourceMap {
    /// By `first`, not overlapping.
    fragments: Vec<Placed>,
}

#[derive(Debug, Clone, PartialEq, Eq)]
struct Placed {
    first: u32,
    last: u32,
    /// File (line, column) of each code line's first non-blank character.
    lines: Vec<(u32, u32)>,
}

impl SourceMap {
    /// The map of a project's generated Lua: `raw` is the project file's
    /// text, `fragments` what generation reported.
    pub fn new(raw: &str, fragments: &[crate::codegen::Fragment]) -> SourceMap {
        let json = JsonMap::new(raw);
        let narrow = |(l, c): (usize, usize)| {
            (
                u32::try_from(l).unwrap_or(u32::MAX),
                u32::try_from(c).unwrap_or(u32::MAX),
            )
        };
        let mut placed: Vec<Placed> = fragments
            .iter()
            .map(|f| {
                let mut lines: Vec<(u32, u32)> = json
                    .line_starts_in_string(&f.json_path)
                    .into_iter()
                    .map(narrow)
                    .collect();
                if lines.is_empty()
                    && let Some(p) = json.position(&f.json_path)
                {
                    lines.push(narrow(p));
                }
                Placed {
                    first: f.first,
                    last: f.last,
                    lines,
                }
            })
            .collect();
        placed.sort_by_key(|p| p.first);
        SourceMap { fragments: placed }
    }

    /// The project-file (line, column) of line `line` of the generated
    /// Lua, when that line is a state's or transition's code.
    pub fn place(&self, line: u32) -> Option<(u32, u32)> {
        let i = self.fragments.partition_point(|p| p.first <= line);
        let p = self.fragments.get(i.checked_sub(1)?)?;
        if line > p.last {
            return None;
        }
        let k = (line - p.first) as usize;
        p.lines.get(k).or(p.lines.last()).copied()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_values_and_positions_inside_strings() {
        let text = "{\n  \"a\": [1, {\"code\": \"x = 1\\nreturn y >\"}],\n  \"b\": true\n}";
        let m = JsonMap::new(text);
        assert_eq!(m.position("a"), Some((2, 8)));
        assert_eq!(m.position("a[1].code"), Some((2, 21)));
        assert_eq!(m.position("b"), Some((3, 8)));
        // Line 2, column 10 of the code ("return y >" → '>') is 21 + 1 + 7 + 9 = column 38.
        assert_eq!(m.position_in_string("a[1].code", 2, 10), Some((2, 38)));
        assert_eq!(m.position_in_string("a[1].code", 1, 1), Some((2, 22)));
        // Line starts: "x = 1" at 22, "return y >" at 22 + 7.
        assert_eq!(m.line_starts_in_string("a[1].code"), vec![(2, 22), (2, 29)]);
        let indented = JsonMap::new("{\"c\": \"a\\n   b\\n\\t\\tc\\n\"}");
        assert_eq!(
            indented.line_starts_in_string("c"),
            vec![(1, 8), (1, 14), (1, 21)]
        );
        // Non-ASCII text before the value: byte offsets, char columns.
        let wide = JsonMap::new("{\"ü\": 1, \"c\": \"é\\nx\"}");
        assert_eq!(wide.line_starts_in_string("c"), vec![(1, 16), (1, 19)]);
    }
}
