//! Lua 5.4 patterns with a budget: `string.find`, `string.match`,
//! `string.gmatch` and `string.gsub` for the robot's scripts.
//!
//! Lua's own matcher (`lstrlib.c`) is C code that backtracks without
//! limit and never returns to the VM, so the count hook cannot stop it:
//! `string.find(("a"):rep(3000), ".-.-.-.-.-b")` runs for hours. This is
//! the same algorithm, step for step (the same results, captures and error
//! messages), with every step counted against the cycle's instruction
//! budget: a pattern that backtracks too much trips the budget like a
//! runaway loop does, at the line that called it.

use mlua::{Function, Lua, MultiValue, Table, Value};

use crate::lua::limits::charge_at;

const MAXCAPTURES: usize = 32;
const MAXCCALLS: u32 = 200;
const ESC: u8 = b'%';
const SPECIALS: &[u8] = b"^$*+?.([%-";
/// Matcher steps charged to the budget at a time, and what one step
/// counts for (a step costs about two VM instructions, measured).
const STEPS_PER_CHARGE: u64 = 512;
const STEP_COST: u64 = 2;

const CAP_UNFINISHED: isize = -1;
const CAP_POSITION: isize = -2;

/// A capture's value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Capture {
    /// Bytes `start..end` of the subject.
    Text(usize, usize),
    /// A position capture `()`, 1-based.
    Position(usize),
}

struct Matcher<'a> {
    lua: &'a Lua,
    src: &'a [u8],
    pat: &'a [u8],
    level: usize,
    capture: [(usize, isize); MAXCAPTURES],
    depth: u32,
    steps: u64,
}

type M<T> = mlua::Result<T>;

/// `c`'s class `cl` (`%a`, `%d`, …; other characters stand for themselves).
fn match_class(c: u8, cl: u8) -> bool {
    let res = match cl.to_ascii_lowercase() {
        b'a' => c.is_ascii_alphabetic(),
        b'c' => c.is_ascii_control(),
        b'd' => c.is_ascii_digit(),
        b'g' => c.is_ascii_graphic(),
        b'l' => c.is_ascii_lowercase(),
        b'p' => c.is_ascii_punctuation(),
        b's' => matches!(c, b' ' | b'\t' | b'\n' | b'\r' | 0x0b | 0x0c),
        b'u' => c.is_ascii_uppercase(),
        b'w' => c.is_ascii_alphanumeric(),
        b'x' => c.is_ascii_hexdigit(),
        b'z' => c == 0, // deprecated in Lua, still there
        _ => return cl == c,
    };
    if cl.is_ascii_uppercase() { !res } else { res }
}

impl<'a> Matcher<'a> {
    fn new(lua: &'a Lua, src: &'a [u8], pat: &'a [u8]) -> Self {
        Self {
            lua,
            src,
            pat,
            level: 0,
            capture: [(0, 0); MAXCAPTURES],
            depth: MAXCCALLS,
            steps: 0,
        }
    }

    /// The pattern byte at `i`, 0 past the end (as C reads the NUL).
    fn p(&self, i: usize) -> u8 {
        self.pat.get(i).copied().unwrap_or(0)
    }

    fn s(&self, i: usize) -> u8 {
        self.src.get(i).copied().unwrap_or(0)
    }

    fn error(&self, msg: &str) -> mlua::Error {
        located(self.lua, msg)
    }

    /// Count one step; charge the budget now and then.
    fn step(&mut self) -> M<()> {
        self.steps += 1;
        if self.steps >= STEPS_PER_CHARGE {
            self.steps = 0;
            charge_at(self.lua, STEPS_PER_CHARGE * STEP_COST, 2)?;
        }
        Ok(())
    }

    fn reprep(&mut self) {
        self.level = 0;
        self.depth = MAXCCALLS;
    }

    fn check_capture(&self, l: u8) -> M<usize> {
        let l = i32::from(l) - i32::from(b'1');
        if l < 0 || l as usize >= self.level || self.capture[l as usize].1 == CAP_UNFINISHED {
            return Err(self.error(&format!("invalid capture index %{}", l + 1)));
        }
        Ok(l as usize)
    }

    fn capture_to_close(&self) -> M<usize> {
        (0..self.level)
            .rev()
            .find(|&l| self.capture[l].1 == CAP_UNFINISHED)
            .ok_or_else(|| self.error("invalid pattern capture"))
    }

    fn class_end(&self, mut p: usize) -> M<usize> {
        let c = self.p(p);
        p += 1;
        match c {
            ESC => {
                if p >= self.pat.len() {
                    return Err(self.error("malformed pattern (ends with '%')"));
                }
                Ok(p + 1)
            }
            b'[' => {
                if self.p(p) == b'^' {
                    p += 1;
                }
                loop {
                    if p >= self.pat.len() {
                        return Err(self.error("malformed pattern (missing ']')"));
                    }
                    let c = self.p(p);
                    p += 1;
                    if c == ESC && p < self.pat.len() {
                        p += 1;
                    }
                    if self.p(p) == b']' {
                        break;
                    }
                }
                Ok(p + 1)
            }
            _ => Ok(p),
        }
    }

    /// `p` is the `[` of a class ending at `ec` (its `]`).
    fn match_bracket_class(&self, c: u8, mut p: usize, ec: usize) -> bool {
        let mut sig = true;
        if self.p(p + 1) == b'^' {
            sig = false;
            p += 1;
        }
        loop {
            p += 1;
            if p >= ec {
                break;
            }
            if self.p(p) == ESC {
                p += 1;
                if match_class(c, self.p(p)) {
                    return sig;
                }
            } else if self.p(p + 1) == b'-' && p + 2 < ec {
                p += 2;
                if self.p(p - 2) <= c && c <= self.p(p) {
                    return sig;
                }
            } else if self.p(p) == c {
                return sig;
            }
        }
        !sig
    }

    fn single_match(&self, s: usize, p: usize, ep: usize) -> bool {
        if s >= self.src.len() {
            return false;
        }
        let c = self.src[s];
        match self.p(p) {
            b'.' => true,
            ESC => match_class(c, self.p(p + 1)),
            b'[' => self.match_bracket_class(c, p, ep - 1),
            pc => pc == c,
        }
    }

    fn match_balance(&mut self, s: usize, p: usize) -> M<Option<usize>> {
        if p + 1 >= self.pat.len() {
            return Err(self.error("malformed pattern (missing arguments to '%b')"));
        }
        if self.s(s) != self.p(p) || s >= self.src.len() {
            return Ok(None);
        }
        let (b, e) = (self.p(p), self.p(p + 1));
        let mut cont = 1;
        let mut s = s;
        loop {
            s += 1;
            if s >= self.src.len() {
                return Ok(None);
            }
            self.step()?;
            let c = self.src[s];
            if c == e {
                cont -= 1;
                if cont == 0 {
                    return Ok(Some(s + 1));
                }
            } else if c == b {
                cont += 1;
            }
        }
    }

    fn max_expand(&mut self, s: usize, p: usize, ep: usize) -> M<Option<usize>> {
        let mut i = 0;
        while self.single_match(s + i, p, ep) {
            self.step()?;
            i += 1;
        }
        loop {
            if let Some(r) = self.do_match(s + i, ep + 1)? {
                return Ok(Some(r));
            }
            if i == 0 {
                return Ok(None);
            }
            i -= 1;
        }
    }

    fn min_expand(&mut self, mut s: usize, p: usize, ep: usize) -> M<Option<usize>> {
        loop {
            if let Some(r) = self.do_match(s, ep + 1)? {
                return Ok(Some(r));
            }
            if self.single_match(s, p, ep) {
                s += 1;
            } else {
                return Ok(None);
            }
        }
    }

    fn start_capture(&mut self, s: usize, p: usize, what: isize) -> M<Option<usize>> {
        let level = self.level;
        if level >= MAXCAPTURES {
            return Err(self.error("too many captures"));
        }
        self.capture[level] = (s, what);
        self.level = level + 1;
        let res = self.do_match(s, p)?;
        if res.is_none() {
            self.level -= 1;
        }
        Ok(res)
    }

    fn end_capture(&mut self, s: usize, p: usize) -> M<Option<usize>> {
        let l = self.capture_to_close()?;
        self.capture[l].1 = (s - self.capture[l].0) as isize;
        let res = self.do_match(s, p)?;
        if res.is_none() {
            self.capture[l].1 = CAP_UNFINISHED;
        }
        Ok(res)
    }

    fn match_capture(&mut self, s: usize, l: u8) -> M<Option<usize>> {
        let l = self.check_capture(l)?;
        let (init, len) = self.capture[l];
        let Ok(len) = usize::try_from(len) else {
            return Ok(None); // a position capture matches nothing
        };
        charge_at(self.lua, len as u64 / 16 + 1, 2)?;
        if self.src.len() - s >= len && self.src[init..init + len] == self.src[s..s + len] {
            Ok(Some(s + len))
        } else {
            Ok(None)
        }
    }

    /// `lstrlib.c`'s `match`: the end of the match of `pat[p..]` at `s`.
    fn do_match(&mut self, s: usize, p: usize) -> M<Option<usize>> {
        if self.depth == 0 {
            return Err(self.error("pattern too complex"));
        }
        self.depth -= 1;
        let r = self.match_body(s, p);
        self.depth += 1;
        r
    }

    fn match_body(&mut self, mut s: usize, mut p: usize) -> M<Option<usize>> {
        loop {
            self.step()?;
            if p >= self.pat.len() {
                return Ok(Some(s));
            }
            match self.p(p) {
                b'(' => {
                    return if self.p(p + 1) == b')' {
                        self.start_capture(s, p + 2, CAP_POSITION)
                    } else {
                        self.start_capture(s, p + 1, CAP_UNFINISHED)
                    };
                }
                b')' => return self.end_capture(s, p + 1),
                b'$' if p + 1 == self.pat.len() => {
                    return Ok((s == self.src.len()).then_some(s));
                }
                ESC if self.p(p + 1) == b'b' => match self.match_balance(s, p + 2)? {
                    Some(e) => {
                        s = e;
                        p += 4;
                    }
                    None => return Ok(None),
                },
                ESC if self.p(p + 1) == b'f' => {
                    p += 2;
                    if self.p(p) != b'[' {
                        return Err(self.error("missing '[' after '%f' in pattern"));
                    }
                    let ep = self.class_end(p)?;
                    let previous = if s == 0 { 0 } else { self.s(s - 1) };
                    if !self.match_bracket_class(previous, p, ep - 1)
                        && self.match_bracket_class(self.s(s), p, ep - 1)
                    {
                        p = ep;
                        continue;
                    }
                    return Ok(None);
                }
                ESC if self.p(p + 1).is_ascii_digit() => {
                    match self.match_capture(s, self.p(p + 1))? {
                        Some(e) => {
                            s = e;
                            p += 2;
                        }
                        None => return Ok(None),
                    }
                }
                _ => {
                    let ep = self.class_end(p)?;
                    let suffix = self.p(ep);
                    if !self.single_match(s, p, ep) {
                        if matches!(suffix, b'*' | b'?' | b'-') {
                            p = ep + 1;
                            continue;
                        }
                        return Ok(None);
                    }
                    match suffix {
                        b'?' => {
                            if let Some(r) = self.do_match(s + 1, ep + 1)? {
                                return Ok(Some(r));
                            }
                            p = ep + 1;
                        }
                        b'+' => return self.max_expand(s + 1, p, ep),
                        b'*' => return self.max_expand(s, p, ep),
                        b'-' => return self.min_expand(s, p, ep),
                        _ => {
                            s += 1;
                            p = ep;
                        }
                    }
                }
            }
        }
    }

    /// Capture `i` of a match `s..e` (the whole match when there are no
    /// captures and `i` is 0).
    fn get_capture(&self, i: usize, s: usize, e: usize) -> M<Capture> {
        if i >= self.level {
            if i != 0 {
                return Err(self.error(&format!("invalid capture index %{}", i + 1)));
            }
            return Ok(Capture::Text(s, e));
        }
        let (init, len) = self.capture[i];
        match len {
            CAP_UNFINISHED => Err(self.error("unfinished capture")),
            CAP_POSITION => Ok(Capture::Position(init + 1)),
            l => Ok(Capture::Text(init, init + l as usize)),
        }
    }

    /// Every capture (or the whole match when `whole` and there are none).
    fn captures(&self, s: usize, e: usize, whole: bool) -> M<Vec<Capture>> {
        let n = if self.level == 0 && whole {
            1
        } else {
            self.level
        };
        (0..n).map(|i| self.get_capture(i, s, e)).collect()
    }
}

fn capture_values(lua: &Lua, src: &[u8], caps: &[Capture]) -> M<Vec<Value>> {
    caps.iter()
        .map(|c| match *c {
            Capture::Text(a, b) => lua.create_string(&src[a..b]).map(Value::String),
            Capture::Position(p) => Ok(Value::Integer(p as i64)),
        })
        .collect()
}

/// `luaL_checklstring`: a string, or a number converted to one.
fn string_arg(lua: &Lua, func: &str, n: usize, v: Option<&Value>) -> M<mlua::LuaString> {
    match v {
        Some(Value::String(s)) => Ok(s.clone()),
        Some(v @ (Value::Integer(_) | Value::Number(_))) => {
            lua.coerce_string(v.clone())?.ok_or_else(|| {
                located(
                    lua,
                    &format!("bad argument #{n} to '{func}' (string expected)"),
                )
            })
        }
        other => Err(located(
            lua,
            &format!(
                "bad argument #{n} to '{func}' (string expected, got {})",
                other.map_or("no value", Value::type_name)
            ),
        )),
    }
}

/// `luaL_optinteger`.
fn int_arg(lua: &Lua, func: &str, n: usize, v: Option<&Value>, default: i64) -> M<i64> {
    match v {
        None | Some(Value::Nil) => Ok(default),
        Some(Value::Integer(i)) => Ok(*i),
        Some(Value::Number(f)) if f.fract() == 0.0 && f.abs() < 9.2e18 => Ok(*f as i64),
        Some(Value::Number(_)) => Err(located(
            lua,
            &format!("bad argument #{n} to '{func}' (number has no integer representation)"),
        )),
        Some(Value::String(s)) => {
            let text = s.to_string_lossy();
            let t = text.trim();
            t.parse::<i64>()
                .ok()
                .or_else(|| {
                    t.parse::<f64>()
                        .ok()
                        .filter(|f| f.fract() == 0.0)
                        .map(|f| f as i64)
                })
                .ok_or_else(|| {
                    located(
                        lua,
                        &format!("bad argument #{n} to '{func}' (number expected, got string)"),
                    )
                })
        }
        Some(other) => Err(located(
            lua,
            &format!(
                "bad argument #{n} to '{func}' (number expected, got {})",
                other.type_name()
            ),
        )),
    }
}

/// `posrelatI`: a 1-based start position from a possibly negative one.
fn posrelat(pos: i64, len: usize) -> usize {
    if pos > 0 {
        pos as usize
    } else if pos == 0 || pos.unsigned_abs() as usize > len {
        1
    } else {
        len - pos.unsigned_abs() as usize + 1
    }
}

fn truthy(v: Option<&Value>) -> bool {
    !matches!(v, None | Some(Value::Nil | Value::Boolean(false)))
}

/// `string.find` (`find`) and `string.match`.
fn find_aux(lua: &Lua, args: &MultiValue, find: bool) -> M<MultiValue> {
    let func = if find { "find" } else { "match" };
    let s = string_arg(lua, func, 1, args.front())?;
    let p = string_arg(lua, func, 2, args.get(1))?;
    let (s, p) = (s.as_bytes(), p.as_bytes());
    let (s, p): (&[u8], &[u8]) = (&s, &p);
    let init = posrelat(int_arg(lua, func, 3, args.get(2), 1)?, s.len()) - 1;
    if init > s.len() {
        return Ok(MultiValue::from_vec(vec![Value::Nil]));
    }
    if find && (truthy(args.get(3)) || !p.iter().any(|c| SPECIALS.contains(c))) {
        charge_at(lua, (s.len() - init) as u64 / 16 + 1, 2)?;
        if let Some(at) = memchr::memmem::find(&s[init..], p) {
            let start = init + at;
            return Ok(MultiValue::from_vec(vec![
                Value::Integer(start as i64 + 1),
                Value::Integer((start + p.len()) as i64),
            ]));
        }
        return Ok(MultiValue::from_vec(vec![Value::Nil]));
    }
    let anchor = p.first() == Some(&b'^');
    let p = if anchor { &p[1..] } else { p };
    let mut m = Matcher::new(lua, s, p);
    let mut s1 = init;
    loop {
        m.reprep();
        if let Some(e) = m.do_match(s1, 0)? {
            let mut out = Vec::new();
            if find {
                out.push(Value::Integer(s1 as i64 + 1));
                out.push(Value::Integer(e as i64));
                out.extend(capture_values(lua, s, &m.captures(s1, e, false)?)?);
            } else {
                out.extend(capture_values(lua, s, &m.captures(s1, e, true)?)?);
            }
            return Ok(MultiValue::from_vec(out));
        }
        s1 += 1;
        if s1 > s.len() || anchor {
            break;
        }
    }
    Ok(MultiValue::from_vec(vec![Value::Nil]))
}

/// `string.gmatch`: an iterator over the matches.
fn gmatch(lua: &Lua, args: &MultiValue) -> M<Function> {
    let s = string_arg(lua, "gmatch", 1, args.front())?;
    let p = string_arg(lua, "gmatch", 2, args.get(1))?;
    let len = s.as_bytes().len();
    let mut init = posrelat(int_arg(lua, "gmatch", 3, args.get(2), 1)?, len) - 1;
    if init > len {
        init = len + 1;
    }
    let mut src = init;
    let mut last: Option<usize> = None;
    lua.create_function_mut(move |lua, ()| status(lua, step(lua, &s, &p, &mut src, &mut last)))
}

/// One step of a `gmatch` iterator.
fn step(
    lua: &Lua,
    s: &mlua::LuaString,
    p: &mlua::LuaString,
    src: &mut usize,
    last: &mut Option<usize>,
) -> M<MultiValue> {
    {
        let (sb, pb) = (s.as_bytes(), p.as_bytes());
        let (sb, pb): (&[u8], &[u8]) = (&sb, &pb);
        let mut m = Matcher::new(lua, sb, pb);
        while *src <= sb.len() {
            m.reprep();
            if let Some(e) = m.do_match(*src, 0)?
                && Some(e) != *last
            {
                let start = *src;
                *src = e;
                *last = Some(e);
                let caps = m.captures(start, e, true)?;
                return Ok(MultiValue::from_vec(capture_values(lua, sb, &caps)?));
            }
            *src += 1;
        }
        Ok(MultiValue::new())
    }
}

/// The replacement of `string.gsub`.
enum Repl {
    Text(Vec<u8>),
    Table(Table),
    Function(Function),
}

/// A buffer for `gsub`'s result, bounded by the memory the Lua state has
/// left (it lives outside the Lua allocator).
struct Out<'a> {
    lua: &'a Lua,
    bytes: Vec<u8>,
    room: usize,
}

impl Out<'_> {
    fn add(&mut self, b: &[u8]) -> M<()> {
        if self.bytes.len() + b.len() > self.room {
            return Err(mlua::Error::MemoryError("not enough memory".into()));
        }
        charge_at(self.lua, b.len() as u64 / 16, 2)?;
        self.bytes.extend_from_slice(b);
        Ok(())
    }
}

fn add_text(m: &Matcher, out: &mut Out, news: &[u8], s: usize, e: usize) -> M<()> {
    let mut i = 0;
    while let Some(at) = memchr::memchr(ESC, &news[i..]) {
        out.add(&news[i..i + at])?;
        let c = news.get(i + at + 1).copied().unwrap_or(0);
        if c == ESC {
            out.add(&[ESC])?;
        } else if c == b'0' {
            out.add(&m.src[s..e])?;
        } else if c.is_ascii_digit() {
            match m.get_capture(usize::from(c - b'1'), s, e)? {
                Capture::Text(a, b) => out.add(&m.src[a..b])?,
                Capture::Position(p) => out.add(p.to_string().as_bytes())?,
            }
        } else {
            return Err(m.error("invalid use of '%' in replacement string"));
        }
        i += at + 2;
    }
    out.add(&news[i.min(news.len())..])
}

/// Add the replacement of match `s..e`; whether something changed.
fn add_value(lua: &Lua, m: &Matcher, out: &mut Out, s: usize, e: usize, repl: &Repl) -> M<bool> {
    let value: Value = match repl {
        Repl::Text(t) => {
            add_text(m, out, t, s, e)?;
            return Ok(true);
        }
        Repl::Function(f) => {
            let caps = capture_values(lua, m.src, &m.captures(s, e, true)?)?;
            f.call::<Value>(MultiValue::from_vec(caps))?
        }
        Repl::Table(t) => {
            let first = capture_values(lua, m.src, &[m.get_capture(0, s, e)?])?;
            t.get::<Value>(first.into_iter().next().unwrap_or(Value::Nil))?
        }
    };
    match value {
        Value::Nil | Value::Boolean(false) => {
            out.add(&m.src[s..e])?;
            Ok(false)
        }
        v @ (Value::String(_) | Value::Integer(_) | Value::Number(_)) => {
            let text = lua
                .coerce_string(v)?
                .map(|s| s.as_bytes().to_vec())
                .unwrap_or_default();
            out.add(&text)?;
            Ok(true)
        }
        other => Err(m.error(&format!(
            "invalid replacement value (a {})",
            other.type_name()
        ))),
    }
}

/// `string.gsub`.
fn gsub(lua: &Lua, args: &MultiValue) -> M<MultiValue> {
    let subject = string_arg(lua, "gsub", 1, args.front())?;
    let pattern = string_arg(lua, "gsub", 2, args.get(1))?;
    let repl = match args.get(2) {
        Some(Value::String(t)) => Repl::Text(t.as_bytes().to_vec()),
        Some(v @ (Value::Integer(_) | Value::Number(_))) => Repl::Text(
            lua.coerce_string(v.clone())?
                .map(|s| s.as_bytes().to_vec())
                .unwrap_or_default(),
        ),
        Some(Value::Table(t)) => Repl::Table(t.clone()),
        Some(Value::Function(f)) => Repl::Function(f.clone()),
        other => {
            return Err(located(
                lua,
                &format!(
                    "bad argument #3 to 'gsub' (string/function/table expected, got {})",
                    other.map_or("no value", Value::type_name)
                ),
            ));
        }
    };
    let (sb, pb) = (subject.as_bytes(), pattern.as_bytes());
    let (src, p): (&[u8], &[u8]) = (&sb, &pb);
    let max_s = int_arg(lua, "gsub", 4, args.get(3), src.len() as i64 + 1)?;
    let anchor = p.first() == Some(&b'^');
    let p = if anchor { &p[1..] } else { p };
    let limit = lua_memory_left(lua);
    let mut out = Out {
        lua,
        bytes: Vec::new(),
        room: limit / 2,
    };
    let mut m = Matcher::new(lua, src, p);
    let (mut s, mut last, mut n, mut changed) = (0usize, None, 0i64, false);
    while n < max_s {
        m.reprep();
        match m.do_match(s, 0)? {
            Some(e) if Some(e) != last => {
                n += 1;
                changed |= add_value(lua, &m, &mut out, s, e, &repl)?;
                s = e;
                last = Some(e);
            }
            _ if s < src.len() => {
                out.add(&src[s..=s])?;
                s += 1;
            }
            _ => break,
        }
        if anchor {
            break;
        }
    }
    let result = if changed {
        out.add(&src[s..])?;
        Value::String(lua.create_string(&out.bytes)?)
    } else {
        Value::String(subject.clone())
    };
    Ok(MultiValue::from_vec(vec![result, Value::Integer(n)]))
}

/// Bytes the Lua state may still allocate.
fn lua_memory_left(lua: &Lua) -> usize {
    let limit = lua
        .app_data_ref::<crate::lua::limits::CycleBudget>()
        .map_or(16 << 20, |b| b.limits.lua_state_bytes());
    limit.saturating_sub(lua.used_memory())
}

/// An error of the matcher located at the script's line: the Rust side
/// is called by a small Lua wrapper, so the script is two levels up.
fn located(lua: &Lua, msg: &str) -> mlua::Error {
    let at = lua.inspect_stack(2, |d| {
        let src = d.source().short_src.map(std::borrow::Cow::into_owned);
        (src, d.current_line())
    });
    match at {
        Some((Some(src), Some(line))) => mlua::Error::runtime(format!("{src}:{line}: {msg}")),
        _ => mlua::Error::runtime(msg.to_owned()),
    }
}

/// `Ok((true, results…))`, or `(false, message)` for an error the script
/// may catch as a string (as Lua's own matcher raises them); a tripped
/// budget or a memory error stays an error.
fn status(lua: &Lua, r: M<MultiValue>) -> M<MultiValue> {
    match r {
        Ok(mut v) => {
            v.push_front(Value::Boolean(true));
            Ok(v)
        }
        Err(e) => {
            let tripped = lua
                .app_data_ref::<crate::lua::limits::CycleBudget>()
                .is_some_and(|b| b.tripped.is_some());
            match e {
                mlua::Error::RuntimeError(msg) if !tripped => Ok(MultiValue::from_vec(vec![
                    Value::Boolean(false),
                    Value::String(lua.create_string(&msg)?),
                ])),
                other => Err(other),
            }
        }
    }
}

const GLUE: &str = r"
local find, match, gmatch, gsub, string = ...
local error = error
local function check(ok, ...)
  if ok then return ... end
  error((...), 0)
end
string.find = function(...) return check(find(...)) end
string.match = function(...) return check(match(...)) end
string.gsub = function(...) return check(gsub(...)) end
string.gmatch = function(...)
  local step = check(gmatch(...))
  return function() return check(step()) end
end
";

/// Put the budgeted pattern functions into `string`.
pub fn install(lua: &Lua, string: &Table) -> mlua::Result<()> {
    let find =
        lua.create_function(|lua, args: MultiValue| status(lua, find_aux(lua, &args, true)))?;
    let matcher =
        lua.create_function(|lua, args: MultiValue| status(lua, find_aux(lua, &args, false)))?;
    let gmatcher = lua.create_function(|lua, args: MultiValue| {
        status(
            lua,
            gmatch(lua, &args).map(|f| MultiValue::from_vec(vec![Value::Function(f)])),
        )
    })?;
    let gsubber = lua.create_function(|lua, args: MultiValue| status(lua, gsub(lua, &args)))?;
    lua.load(GLUE).set_name("=string").call::<()>((
        find,
        matcher,
        gmatcher,
        gsubber,
        string.clone(),
    ))
}

#[cfg(test)]
mod tests;
