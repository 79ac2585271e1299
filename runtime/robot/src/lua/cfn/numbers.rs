//! The `fuzzy` library's pure number functions: `tri`, `trap`, `up`,
//! `down`, `AND`, `OR`, `NOT`, `clamp`. Results and error messages are
//! those of [`tc_fuzzy::membership`] with [`clamp_truth`]: the arguments
//! are read as floats, a NaN gives 0, every result is a float in [0, 1].

use std::ffi::c_int;

use mlua::{Lua, ffi};
use tc_fuzzy::membership;

use super::{Fail, Message, State, entry, number, push_number, truth, type_name};
use crate::lua::chaos::clamp_truth;

/// The `N` number arguments of a membership function, or its error.
fn numbers<const N: usize>(state: State, func: &str) -> Result<[f64; N], Fail> {
    // SAFETY: reading the argument count is always allowed.
    let top = unsafe { ffi::lua_gettop(state) };
    if top > N as c_int {
        return Err(Message::of(format_args!(
            "{func}: expected {N} numbers, got {top} arguments"
        )));
    }
    let mut out = [0.0; N];
    for (k, slot) in out.iter_mut().enumerate() {
        let i = k as c_int + 1;
        *slot = number(state, i).ok_or_else(|| {
            Message::of(format_args!(
                "{func}: expected numbers, got {}",
                type_name(state, i)
            ))
        })?;
    }
    Ok(out)
}

/// One number pushed: the function's result (how many it pushed).
fn one(state: State, v: f64) -> c_int {
    push_number(state, v);
    1
}

macro_rules! membership_fn {
    ($name:ident, $sig:literal, $n:literal, |$a:ident| $body:expr) => {
        unsafe extern "C-unwind" fn $name(state: State) -> c_int {
            // SAFETY: called by Lua as a C function on `state`.
            unsafe {
                entry(state, |state| {
                    let $a = numbers::<$n>(state, $sig)?;
                    Ok(one(state, clamp_truth($body)))
                })
            }
        }
    };
}

membership_fn!(tri, "fuzzy.tri(x, a, b, c)", 4, |v| membership::tri(
    v[0], v[1], v[2], v[3]
));
membership_fn!(trap, "fuzzy.trap(x, a, b, c, d)", 5, |v| membership::trap(
    v[0], v[1], v[2], v[3], v[4]
));
membership_fn!(up, "fuzzy.up(x, a, b)", 3, |v| membership::up(
    v[0], v[1], v[2]
));
membership_fn!(down, "fuzzy.down(x, a, b)", 3, |v| membership::down(
    v[0], v[1], v[2]
));

/// A connective over all the arguments, each read as a truth; the first
/// bad one's error.
fn connective(
    state: State,
    func: &str,
    fold: fn(&mut dyn Iterator<Item = f64>) -> f64,
) -> Result<c_int, Fail> {
    // SAFETY: reading the argument count is always allowed.
    let top = unsafe { ffi::lua_gettop(state) };
    let mut first_error = None;
    let mut truths = (1..=top).filter_map(|i| match truth(state, func, i) {
        Ok(t) => Some(t),
        Err(e) => {
            first_error.get_or_insert(e);
            None
        }
    });
    let folded = fold(&mut truths);
    match first_error {
        Some(e) => Err(e),
        None => Ok(one(state, folded)),
    }
}

unsafe extern "C-unwind" fn and(state: State) -> c_int {
    // SAFETY: called by Lua as a C function on `state`.
    unsafe {
        entry(state, |state| {
            connective(state, "fuzzy.AND", |t| membership::and(t))
        })
    }
}

unsafe extern "C-unwind" fn or(state: State) -> c_int {
    // SAFETY: called by Lua as a C function on `state`.
    unsafe {
        entry(state, |state| {
            connective(state, "fuzzy.OR", |t| membership::or(t))
        })
    }
}

unsafe extern "C-unwind" fn not(state: State) -> c_int {
    // SAFETY: called by Lua as a C function on `state`.
    unsafe {
        entry(state, |state| {
            let t = truth(state, "fuzzy.NOT", 1)?;
            Ok(one(state, membership::not(t)))
        })
    }
}

/// `fuzzy.clamp(x, lo, hi)`: three finite numbers.
unsafe extern "C-unwind" fn clamp(state: State) -> c_int {
    // SAFETY: called by Lua as a C function on `state`.
    unsafe {
        entry(state, |state| {
            let mut v = [0.0; 3];
            for (k, slot) in v.iter_mut().enumerate() {
                let i = k as c_int + 1;
                *slot = match number(state, i) {
                    Some(n) if n.is_finite() => n,
                    Some(n) => {
                        return Err(Message::of(format_args!(
                            "fuzzy.clamp: expected a finite number, got {n}"
                        )));
                    }
                    None => {
                        return Err(Message::of(format_args!(
                            "fuzzy.clamp: expected a number, got {}",
                            type_name(state, i)
                        )));
                    }
                };
            }
            let [x, lo, hi] = v;
            Ok(one(state, x.max(lo).min(hi)))
        })
    }
}

/// The functions, by their names in the `fuzzy` table.
const FUNCTIONS: [(&str, ffi::lua_CFunction); 8] = [
    ("tri", tri),
    ("trap", trap),
    ("up", up),
    ("down", down),
    ("AND", and),
    ("OR", or),
    ("NOT", not),
    ("clamp", clamp),
];

/// Put the functions into `fuzzy`.
pub fn install(lua: &Lua, fuzzy: &mlua::Table) -> mlua::Result<()> {
    super::install(lua, fuzzy, &FUNCTIONS)
}

#[cfg(test)]
mod tests {
    use mlua::{Lua, Value};
    use tc_fuzzy::membership;

    use crate::lua::chaos::clamp_truth;

    fn lua() -> Lua {
        let lua = Lua::new();
        let fuzzy = lua.create_table().unwrap();
        super::install(&lua, &fuzzy).unwrap();
        lua.globals().set("fuzzy", fuzzy).unwrap();
        lua
    }

    /// Awkward inputs: signed zeros, infinities, NaN, integers that are
    /// not exact as floats, values on the shapes' corners.
    const GRID: [f64; 13] = [
        f64::NEG_INFINITY,
        -1e300,
        -150.0,
        -0.0,
        0.0,
        1e-300,
        0.5,
        1.0,
        2.0,
        150.0,
        9.007_199_254_740_993e15,
        f64::INFINITY,
        f64::NAN,
    ];

    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits()
    }

    #[test]
    fn the_membership_functions_give_the_rust_results_bit_for_bit() {
        let lua = lua();
        let fuzzy: mlua::Table = lua.globals().get("fuzzy").unwrap();
        let f = |name: &str| fuzzy.get::<mlua::Function>(name).unwrap();
        let (up, down, tri, trap) = (f("up"), f("down"), f("tri"), f("trap"));
        let mut checked = 0;
        for &x in &GRID {
            for &a in &GRID {
                for &b in &GRID {
                    let got: f64 = up.call((x, a, b)).unwrap();
                    assert!(
                        same(got, clamp_truth(membership::up(x, a, b))),
                        "up {x} {a} {b}: {got}"
                    );
                    let got: f64 = down.call((x, a, b)).unwrap();
                    assert!(
                        same(got, clamp_truth(membership::down(x, a, b))),
                        "down {x} {a} {b}: {got}"
                    );
                    for &c in &[-1.0, 0.0, 2.0, 150.0, f64::INFINITY, f64::NAN] {
                        let got: f64 = tri.call((x, a, b, c)).unwrap();
                        let want = clamp_truth(membership::tri(x, a, b, c));
                        assert!(same(got, want), "tri {x} {a} {b} {c}: {got} vs {want}");
                        let got: f64 = trap.call((x, a, b, c, 200.0)).unwrap();
                        let want = clamp_truth(membership::trap(x, a, b, c, 200.0));
                        assert!(same(got, want), "trap {x} {a} {b} {c}: {got} vs {want}");
                        checked += 2;
                    }
                    checked += 2;
                }
            }
        }
        assert_eq!(checked, 13 * 13 * 13 * 14);
    }

    #[test]
    fn integers_and_booleans_are_read_as_the_api_says() {
        let lua = lua();
        let v: Vec<Value> = lua
            .load(
                "return fuzzy.up(3, 2, 4), fuzzy.AND(1, 0), fuzzy.OR(true, 0.5), fuzzy.NOT(false), \
                 fuzzy.AND(), fuzzy.OR(), fuzzy.AND(0.7, 2, true), fuzzy.OR(-1, 0 / 0), \
                 fuzzy.clamp(5, 0, 3), fuzzy.clamp(-1, 0, 3), fuzzy.tri(math.maxinteger, 0, 1, math.maxinteger)",
            )
            .eval::<mlua::MultiValue>()
            .unwrap()
            .into_vec();
        let want = [0.5, 0.0, 1.0, 1.0, 1.0, 0.0, 0.7, 0.0, 3.0, 0.0, 0.0];
        assert_eq!(v.len(), want.len());
        for (got, want) in v.iter().zip(want) {
            // Every result is a float, whatever the arguments were.
            assert_eq!(*got, Value::Number(want), "{v:?}");
        }
    }

    #[test]
    fn a_bad_argument_is_an_error_at_the_scripts_line_naming_the_function() {
        let lua = lua();
        let cases = [
            (
                "fuzzy.up(1, 2)",
                "fuzzy.up(x, a, b): expected numbers, got nil",
            ),
            (
                "fuzzy.up(1, 2, 3, 4)",
                "fuzzy.up(x, a, b): expected 3 numbers, got 4 arguments",
            ),
            (
                "fuzzy.tri('1', 0, 1, 2)",
                "fuzzy.tri(x, a, b, c): expected numbers, got string",
            ),
            (
                "fuzzy.trap(1, 0, 1, 2, {})",
                "fuzzy.trap(x, a, b, c, d): expected numbers, got table",
            ),
            (
                "fuzzy.down(1, 2, nil)",
                "fuzzy.down(x, a, b): expected numbers, got nil",
            ),
            (
                "fuzzy.AND(0.5, {})",
                "fuzzy.AND: the truth must be a number in [0, 1], got table",
            ),
            (
                "fuzzy.OR('x', 1)",
                "fuzzy.OR: the truth must be a number in [0, 1], got string",
            ),
            (
                "fuzzy.NOT()",
                "fuzzy.NOT: the truth must be a number in [0, 1], got nil",
            ),
            (
                "fuzzy.clamp(1, 0, 1 / 0)",
                "fuzzy.clamp: expected a finite number, got inf",
            ),
            (
                "fuzzy.clamp(1, print, 2)",
                "fuzzy.clamp: expected a number, got function",
            ),
        ];
        for (call, message) in cases {
            let code = format!("local x = 1\n{call}");
            let e = lua
                .load(&code)
                .set_name("@b.lua")
                .exec()
                .unwrap_err()
                .to_string();
            let want = format!("b.lua:2: {message}");
            assert!(e.contains(&want), "{call}: {e}");
        }
        // A long argument list is still one message, cut to fit.
        let e = lua
            .load("fuzzy.up(1, 2, 3, ".to_owned() + &"1, ".repeat(100) + "1)")
            .exec()
            .unwrap_err()
            .to_string();
        assert!(e.contains("expected 3 numbers, got 104 arguments"), "{e}");
    }

    #[test]
    fn a_pcall_catches_the_error_and_the_state_goes_on() {
        let lua = lua();
        let (ok, msg, after): (bool, String, f64) = lua
            .load("local ok, e = pcall(fuzzy.tri, 1) return ok, e, fuzzy.tri(5, 0, 10, 20)")
            .eval()
            .unwrap();
        assert!(!ok);
        assert!(msg.contains("expected numbers, got nil"), "{msg}");
        assert_eq!(after, 0.5);
    }
}
