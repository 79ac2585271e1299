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
            .insert(path.to_owned(), (self.line, self.col, self.i));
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
        let &(mut fl, mut fc, start) = self.positions.get(path)?;
        let chars: Vec<char> = self.text.chars().collect();
        if chars.get(start) != Some(&'"') {
            return Some((fl, fc));
        }
        let (mut dl, mut dc) = (1_u32, 1_u32);
        let mut i = start + 1;
        fc += 1;
        while i < chars.len() {
            if (dl, dc) == (line, col) {
                return Some((fl, fc));
            }
            match chars[i] {
                '"' => break,
                '\\' => {
                    let e = chars.get(i + 1).copied().unwrap_or(' ');
                    let width = if e == 'u' { 6 } else { 2 };
                    i += width;
                    fc += width;
                    if e == 'n' {
                        dl += 1;
                        dc = 1;
                    } else {
                        dc += 1;
                    }
                }
                '\n' => {
                    i += 1;
                    fl += 1;
                    fc = 1;
                    dc += 1;
                }
                _ => {
                    i += 1;
                    fc += 1;
                    dc += 1;
                }
            }
        }
        Some((fl, fc))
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
    }
}
