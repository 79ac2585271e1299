//! The terms file as Lua gives it: the table `behaviors/fuzzy_terms.lua`
//! returns, read into a [`TermSet`].

use tc_fuzzy::membership::Shape;
use tc_fuzzy::terms::{ControlVar, Term, TermSet, VariableTerms};

/// Read the table a terms file returns:
/// `{ GO = { range = {lo, hi}, terms = { name = {"tri", a, b, c}, ... } }, ... }`
/// with shapes `tri`, `trap`, `up`, `down`.
pub fn term_set(t: &mlua::Table) -> Result<TermSet, String> {
    let mut vars = Vec::new();
    for v in ControlVar::ALL {
        let vt: mlua::Table = t
            .get(v.name())
            .map_err(|_| format!("{} is missing (a table with range and terms)", v.name()))?;
        let range: Vec<f64> = vt
            .get("range")
            .map_err(|_| format!("{}.range must be {{lo, hi}}", v.name()))?;
        let [lo, hi] = range[..] else {
            return Err(format!("{}.range must be {{lo, hi}}", v.name()));
        };
        if lo.partial_cmp(&hi) != Some(std::cmp::Ordering::Less) {
            return Err(format!("{}.range needs lo < hi, got {lo} {hi}", v.name()));
        }
        let terms_t: mlua::Table = vt
            .get("terms")
            .map_err(|_| format!("{}.terms must be a table of named shapes", v.name()))?;
        let mut terms = Vec::new();
        for pair in terms_t.pairs::<String, mlua::Table>() {
            let (name, spec) = pair.map_err(|e| format!("{}.terms: {e}", v.name()))?;
            let kind: String = spec
                .get(1)
                .map_err(|_| format!("{}.{name}: the first entry names the shape", v.name()))?;
            let p: Vec<f64> = (2..=spec.raw_len() as i64)
                .map(|i| spec.get::<f64>(i))
                .collect::<Result<_, _>>()
                .map_err(|_| format!("{}.{name}: parameters must be numbers", v.name()))?;
            let shape = match (kind.as_str(), &p[..]) {
                ("tri", &[a, b, c]) => Shape::Triangle { a, b, c },
                ("trap", &[a, b, c, d]) => Shape::Trapezoid { a, b, c, d },
                ("up", &[a, b]) => Shape::Ramp { start: a, end: b },
                ("down", &[a, b]) => Shape::Ramp { start: b, end: a },
                _ => {
                    return Err(format!(
                        "{}.{name}: unknown shape {kind} with {} parameters (use {{\"tri\", a, b, c}}, {{\"trap\", a, b, c, d}}, {{\"up\", a, b}} or {{\"down\", a, b}})",
                        v.name(),
                        p.len()
                    ));
                }
            };
            shape
                .validate()
                .map_err(|e| format!("{}.{name}: {e}", v.name()))?;
            terms.push(Term { name, shape });
        }
        if terms.is_empty() {
            return Err(format!("{}.terms is empty", v.name()));
        }
        terms.sort_by(|a, b| a.name.cmp(&b.name));
        vars.push(VariableTerms { lo, hi, terms });
    }
    let vars: [VariableTerms; 3] = vars
        .try_into()
        .map_err(|_| "three variables expected".to_owned())?;
    Ok(TermSet { vars })
}
