//! `fuzzy.rule`, `fuzzy.use`, `fuzzy.need`, `fuzzy.kick`: they record
//! into the running behavior's frame (and the cycle's outputs) through
//! [`ChaosState`], as the HBM step reads them.

use std::ffi::c_int;
use std::fmt::Write;

use mlua::{Lua, ffi};

use super::{Fail, Message, State, caller_line, entry, integer, string, truth, with_chaos};
use crate::body::Kick;
use crate::lua::chaos::{ChaosState, RuleFire, UseCall};
use crate::lua::fuzzy_api::{MAX_RULES, MAX_USES};
use crate::objects::ObjectId;
use tc_fuzzy::terms::ControlVar;

/// What an unknown object's error offers instead.
pub(super) const OBJECTS: &str = "(use BALL, NET1, NET2, LM1, LM2, LM3 or LM4)";

/// The longest term or behavior name a rule may give.
const NAME_BYTES: usize = 64;

/// Argument `i`: a string of at most [`NAME_BYTES`] bytes; else the error
/// `"{func}: {wanted}, got TYPE"` or `"{func}: {what} is at most … characters"`.
fn name_arg<'a>(
    state: State,
    i: c_int,
    func: &str,
    wanted: &str,
    what: &str,
) -> Result<&'a [u8], Fail> {
    let Some(name) = string(state, i) else {
        return Err(Message::of(format_args!(
            "{func}: {wanted}, got {}",
            super::type_name(state, i)
        )));
    };
    if name.len() > NAME_BYTES {
        return Err(Message::of(format_args!(
            "{func}: {what} is at most {NAME_BYTES} characters"
        )));
    }
    Ok(name)
}

/// `fuzzy.rule(truth, VAR, "term")`.
fn rule(state: State) -> Result<c_int, Fail> {
    let truth = truth(state, "fuzzy.rule", 1)?;
    let Some(var) = integer(state, 2).and_then(ControlVar::from_lua) else {
        return Err(super::unknown(
            state,
            2,
            "fuzzy.rule: unknown control variable",
            "(use GO, STRAFE or TURN)",
            1,
        ));
    };
    let term = name_arg(
        state,
        3,
        "fuzzy.rule",
        "the term must be a name",
        "a term name",
    )?;
    // Looked up by its bytes and recorded in one visit of the state: a
    // rule allocates nothing (but for the frame's list, now and then).
    with_chaos(state, |s: &mut ChaosState| {
        let Some(terms) = s.terms.as_ref().map(|t| t.var(var)) else {
            return Err(Message::of(format_args!(
                "fuzzy.rule: no output terms are loaded (fuzzy_terms.lua)"
            )));
        };
        let Some(index) = terms.terms.iter().position(|t| t.name.as_bytes() == term) else {
            let mut m = Message::of(format_args!(
                "fuzzy.rule: {} has no term \"{}\" (terms: ",
                var.name(),
                String::from_utf8_lossy(term)
            ));
            for (k, t) in terms.terms.iter().enumerate() {
                let _ = write!(m, "{}{}", if k == 0 { "" } else { ", " }, t.name);
            }
            let _ = write!(m, ")");
            return Err(m);
        };
        if s.frame.rules.len() >= MAX_RULES {
            return Err(Message::of(format_args!(
                "fuzzy.rule: more than {MAX_RULES} rules in one run of a behavior"
            )));
        }
        s.frame.rules.push(RuleFire {
            var,
            term: index,
            truth,
        });
        Ok(0)
    })?
}

/// `fuzzy.use(truth, "behavior")`.
fn use_behavior(state: State) -> Result<c_int, Fail> {
    let truth = truth(state, "fuzzy.use", 1)?;
    let name = name_arg(
        state,
        2,
        "fuzzy.use",
        "expected a behavior name",
        "a behavior name",
    )?;
    let name = String::from_utf8_lossy(name);
    if !crate::lua::scripts::valid_name(&name) {
        return Err(Message::of(format_args!(
            "fuzzy.use: '{name}' is not a behavior name"
        )));
    }
    let line = caller_line(state);
    with_chaos(state, |s| {
        if s.frame.uses.len() >= MAX_USES {
            return Err(Message::of(format_args!(
                "fuzzy.use: more than {MAX_USES} meta-rules in one run of a behavior"
            )));
        }
        s.frame.uses.push(UseCall {
            name: name.into_owned(),
            truth,
            line,
        });
        Ok(0)
    })?
}

/// `fuzzy.need(truth, OBJECT)`: a perceptual rule.
fn need(state: State) -> Result<c_int, Fail> {
    let truth = truth(state, "fuzzy.need", 1)?;
    let Some(object) = integer(state, 2).and_then(ObjectId::from_lua_index) else {
        return Err(super::unknown(
            state,
            2,
            "fuzzy.need: unknown object",
            OBJECTS,
            1,
        ));
    };
    with_chaos(state, |s| s.need(object, truth, true))?;
    Ok(0)
}

/// `fuzzy.kick(truth, KICK)`: a kick's applicability.
fn kick(state: State) -> Result<c_int, Fail> {
    let truth = truth(state, "fuzzy.kick", 1)?;
    let Some(kick) = integer(state, 2).and_then(Kick::from_lua) else {
        return Err(Message::of(format_args!(
            "fuzzy.kick: unknown kick (use KICK_FORWARD, KICK_HEAD, KICK_ARMS, KICK_LEFT or KICK_RIGHT)"
        )));
    };
    with_chaos(state, |s| s.kick(kick, truth))?;
    Ok(0)
}

macro_rules! c_function {
    ($name:ident, $work:ident) => {
        unsafe extern "C-unwind" fn $name(state: State) -> c_int {
            // SAFETY: called by Lua as a C function on `state`.
            unsafe { entry(state, $work) }
        }
    };
}

c_function!(rule_c, rule);
c_function!(use_c, use_behavior);
c_function!(need_c, need);
c_function!(kick_c, kick);

const FUNCTIONS: [(&str, ffi::lua_CFunction); 4] = [
    ("rule", rule_c),
    ("use", use_c),
    ("need", need_c),
    ("kick", kick_c),
];

/// Put the functions into `fuzzy`.
pub fn install(lua: &Lua, fuzzy: &mlua::Table) -> mlua::Result<()> {
    super::install(lua, fuzzy, &FUNCTIONS)
}
