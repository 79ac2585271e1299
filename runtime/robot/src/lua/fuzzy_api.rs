//! `fuzzy` — the HBM library described in behaviors/README.md for behaviors written with fuzzy
//! rules: membership helpers, connectives, Mamdani rules over the control
//! variables `GO`, `STRAFE`, `TURN`, kick applicability, perceptual rules
//! and meta-rules (`fuzzy.use`) for context-dependent blending. The
//! inference itself happens in the HBM step (`hbm::step`) after the chunk ran.

use mlua::Lua;

use tc_fuzzy::terms::ControlVar;

/// Rules and meta-rules one run of a behavior may record.
pub const MAX_RULES: usize = 1024;
pub const MAX_USES: usize = 64;

/// Every `fuzzy` function with a call to insert and a one-line doc (the
/// HBM editor's completion list; a test keeps it equal to what `install`
/// defines).
pub const DOCS: &[(&str, &str, &str)] = &[
    (
        "rule",
        "fuzzy.rule(truth, GO, \"fast\")",
        "Mamdani rule: if truth then VAR (GO, STRAFE, TURN) is term",
    ),
    (
        "use",
        "fuzzy.use(truth, \"behavior\")",
        "meta-rule: run a sub-behavior with activation truth (blending)",
    ),
    (
        "need",
        "fuzzy.need(truth, BALL)",
        "perceptual rule: how much this behavior needs to see the object",
    ),
    (
        "kick",
        "fuzzy.kick(truth, KICK_FORWARD)",
        "kick applicability; the most applicable above 0.5 is requested",
    ),
    (
        "tri",
        "fuzzy.tri(x, a, b, c)",
        "triangle membership: 0 at a, 1 at b, 0 at c",
    ),
    (
        "trap",
        "fuzzy.trap(x, a, b, c, d)",
        "trapezoid membership: rises a..b, 1 on b..c, falls c..d",
    ),
    (
        "up",
        "fuzzy.up(x, a, b)",
        "0 below a, 1 above b, linear between",
    ),
    (
        "down",
        "fuzzy.down(x, a, b)",
        "1 below a, 0 above b, linear between",
    ),
    ("AND", "fuzzy.AND(t1, t2)", "fuzzy and: the minimum"),
    ("OR", "fuzzy.OR(t1, t2)", "fuzzy or: the maximum"),
    ("NOT", "fuzzy.NOT(t)", "fuzzy not: 1 - t"),
    ("clamp", "fuzzy.clamp(x, lo, hi)", "x limited to [lo, hi]"),
];

/// Install the `fuzzy` table and the `GO`, `STRAFE`, `TURN` constants.
pub fn install(lua: &Lua) -> mlua::Result<()> {
    let fuzzy = lua.create_table()?;
    let globals = lua.globals();
    for v in ControlVar::ALL {
        fuzzy.set(v.name(), v as i64)?;
        globals.set(v.name(), v as i64)?;
    }
    fuzzy.set("ALWAYS", 1.0)?;

    membership_functions(lua, &fuzzy)?;
    rule_functions(lua, &fuzzy)?;
    globals.set("fuzzy", fuzzy)?;
    Ok(())
}

/// Membership helpers and connectives: pure functions of numbers.
fn membership_functions(lua: &Lua, fuzzy: &mlua::Table) -> mlua::Result<()> {
    crate::lua::cfn::numbers::install(lua, fuzzy)
}

/// Rules, meta-rules, perceptual rules and kicks: they record into the
/// running behavior's frame.
fn rule_functions(lua: &Lua, fuzzy: &mlua::Table) -> mlua::Result<()> {
    crate::lua::cfn::rules::install(lua, fuzzy)
}
