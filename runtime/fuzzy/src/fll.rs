//! The Mamdani subset of fuzzylite's FLL text format: `InputVariable` and
//! `OutputVariable` with `Triangle`, `Trapezoid` and `Ramp` terms, a
//! `RuleBlock` with `and`/`or`/`not` (and parentheses, `with` weights),
//! `Minimum`/`Maximum` operators and the `Centroid` defuzzifier. Anything
//! else is refused with the line it is on, so a controller designed with
//! fuzzylite tools can be checked against this engine.

use std::collections::BTreeMap;
use std::fmt;

use crate::defuzz::{Clipped, centroid_exact, centroid_midpoint};
use crate::membership::Shape;

/// A problem in an FLL file, at a line (1-based).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub struct FllError {
    pub line: usize,
    pub message: String,
}

impl fmt::Display for FllError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}: {}", self.line, self.message)
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: String,
    pub lo: f64,
    pub hi: f64,
    pub lock_range: bool,
    pub terms: Vec<(String, Shape)>,
    /// Outputs only.
    pub resolution: usize,
    pub default: Option<f64>,
}

impl Variable {
    fn new(name: &str) -> Self {
        Self {
            name: name.to_owned(),
            lo: f64::NEG_INFINITY,
            hi: f64::INFINITY,
            lock_range: false,
            terms: Vec::new(),
            resolution: 1000,
            default: None,
        }
    }

    fn term(&self, name: &str) -> Option<usize> {
        self.terms.iter().position(|(n, _)| n == name)
    }
}

/// An antecedent: input propositions combined with and/or.
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    Is {
        input: usize,
        term: usize,
        negated: bool,
    },
    And(Box<Expr>, Box<Expr>),
    Or(Box<Expr>, Box<Expr>),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    pub line: usize,
    pub antecedent: Expr,
    /// (output index, term index)
    pub consequents: Vec<(usize, usize)>,
    pub weight: f64,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct Engine {
    pub name: String,
    pub inputs: Vec<Variable>,
    pub outputs: Vec<Variable>,
    pub rules: Vec<Rule>,
}

enum Section {
    None,
    Engine,
    Input(usize),
    Output(usize),
    Rules,
}

fn err(line: usize, message: impl Into<String>) -> FllError {
    FllError {
        line,
        message: message.into(),
    }
}

fn number(line: usize, s: &str) -> Result<f64, FllError> {
    match s {
        "nan" | "NaN" => Ok(f64::NAN),
        "inf" | "+inf" => Ok(f64::INFINITY),
        "-inf" => Ok(f64::NEG_INFINITY),
        _ => s
            .parse()
            .map_err(|_| err(line, format!("'{s}' is not a number"))),
    }
}

fn parse_term(line: usize, rest: &str) -> Result<(String, Shape), FllError> {
    let parts: Vec<&str> = rest.split_whitespace().collect();
    let [name, kind, params @ ..] = &parts[..] else {
        return Err(err(
            line,
            "a term needs a name and a type: term: NAME Triangle a b c",
        ));
    };
    let p = params
        .iter()
        .map(|s| number(line, s))
        .collect::<Result<Vec<_>, _>>()?;
    let (shape, height) = match (*kind, &p[..]) {
        ("Triangle", [a, b, c, h @ ..]) => (
            Shape::Triangle {
                a: *a,
                b: *b,
                c: *c,
            },
            h.first(),
        ),
        ("Trapezoid", [a, b, c, d, h @ ..]) => (
            Shape::Trapezoid {
                a: *a,
                b: *b,
                c: *c,
                d: *d,
            },
            h.first(),
        ),
        ("Ramp", [s, e, h @ ..]) => (Shape::Ramp { start: *s, end: *e }, h.first()),
        ("Triangle" | "Trapezoid" | "Ramp", _) => {
            return Err(err(
                line,
                format!("{kind} {name}: wrong number of parameters"),
            ));
        }
        _ => {
            return Err(err(
                line,
                format!("term type {kind} is not supported (Triangle, Trapezoid and Ramp are)"),
            ));
        }
    };
    if height.is_some_and(|h| *h != 1.0) {
        return Err(err(
            line,
            format!("term {name}: a height other than 1 is not supported"),
        ));
    }
    shape
        .validate()
        .map_err(|m| err(line, format!("term {name}: {m}")))?;
    Ok(((*name).to_owned(), shape))
}

/// Parse FLL text.
pub fn parse(text: &str) -> Result<Engine, FllError> {
    let mut engine = Engine::default();
    let mut section = Section::None;
    let mut pending_rules: Vec<(usize, String)> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let content = raw.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        let (key, value) = content
            .split_once(':')
            .map(|(k, v)| (k.trim(), v.trim()))
            .ok_or_else(|| err(line, format!("expected 'key: value', got '{content}'")))?;
        match key {
            "Engine" => {
                value.clone_into(&mut engine.name);
                section = Section::Engine;
                continue;
            }
            "InputVariable" => {
                engine.inputs.push(Variable::new(value));
                section = Section::Input(engine.inputs.len() - 1);
                continue;
            }
            "OutputVariable" => {
                engine.outputs.push(Variable::new(value));
                section = Section::Output(engine.outputs.len() - 1);
                continue;
            }
            "RuleBlock" => {
                section = Section::Rules;
                continue;
            }
            "description" => continue,
            _ => {}
        }
        property(&mut engine, &section, line, key, value, &mut pending_rules)?;
    }
    for (line, text) in pending_rules {
        let rule = parse_rule(&engine, line, &text)?;
        engine.rules.push(rule);
    }
    for v in engine.inputs.iter().chain(&engine.outputs) {
        if v.terms.is_empty() {
            return Err(err(0, format!("variable {} has no terms", v.name)));
        }
    }
    for v in &engine.outputs {
        if !(v.lo.is_finite() && v.hi.is_finite()) {
            return Err(err(0, format!("output {} needs a finite range", v.name)));
        }
    }
    Ok(engine)
}

/// One `key: value` line inside a section.
fn property(
    engine: &mut Engine,
    section: &Section,
    line: usize,
    key: &str,
    value: &str,
    pending_rules: &mut Vec<(usize, String)>,
) -> Result<(), FllError> {
    let var = match *section {
        Section::Input(k) => Some(&mut engine.inputs[k]),
        Section::Output(k) => Some(&mut engine.outputs[k]),
        _ => None,
    };
    let is_output = matches!(section, Section::Output(_));
    match (key, var) {
        ("enabled", _) => {
            if value != "true" {
                return Err(err(
                    line,
                    "disabled variables or rule blocks are not supported",
                ));
            }
        }
        ("range", Some(v)) => {
            let p: Vec<&str> = value.split_whitespace().collect();
            let [lo, hi] = p[..] else {
                return Err(err(line, "range needs two numbers"));
            };
            (v.lo, v.hi) = (number(line, lo)?, number(line, hi)?);
            if v.lo.partial_cmp(&v.hi) != Some(std::cmp::Ordering::Less) {
                return Err(err(line, "range needs lo < hi"));
            }
        }
        ("lock-range", Some(v)) => v.lock_range = value == "true",
        ("term", Some(v)) => {
            let t = parse_term(line, value)?;
            v.terms.push(t);
        }
        ("aggregation", Some(_)) if is_output => {
            if value != "Maximum" {
                return Err(err(
                    line,
                    format!("aggregation {value} is not supported (Maximum is)"),
                ));
            }
        }
        ("defuzzifier", Some(v)) if is_output => {
            let p: Vec<&str> = value.split_whitespace().collect();
            match p[..] {
                ["Centroid"] => {}
                ["Centroid", n] => {
                    v.resolution = n
                        .parse()
                        .ok()
                        .filter(|n| *n > 0)
                        .ok_or_else(|| err(line, format!("'{n}' is not a resolution")))?;
                }
                _ => {
                    return Err(err(
                        line,
                        format!("defuzzifier {value} is not supported (Centroid is)"),
                    ));
                }
            }
        }
        ("default", Some(v)) if is_output => {
            let d = number(line, value)?;
            v.default = (!d.is_nan()).then_some(d);
        }
        ("lock-previous", Some(_)) if is_output => {
            if value != "false" {
                return Err(err(line, "lock-previous is not supported"));
            }
        }
        (_, None) if matches!(section, Section::Rules) && key != "rule" => {
            rule_block_property(line, key, value)?;
        }
        ("rule", None) if matches!(section, Section::Rules) => {
            pending_rules.push((line, value.to_owned()));
        }
        _ => return Err(err(line, format!("'{key}' is not supported here"))),
    }
    Ok(())
}

/// The operators of a rule block: only the Mamdani subset is accepted.
fn rule_block_property(line: usize, key: &str, value: &str) -> Result<(), FllError> {
    match key {
        "conjunction" => {
            if !matches!(value, "Minimum" | "none") {
                return Err(err(
                    line,
                    format!("conjunction {value} is not supported (Minimum is)"),
                ));
            }
        }
        "disjunction" => {
            if !matches!(value, "Maximum" | "none") {
                return Err(err(
                    line,
                    format!("disjunction {value} is not supported (Maximum is)"),
                ));
            }
        }
        "implication" => {
            if value != "Minimum" {
                return Err(err(
                    line,
                    format!("implication {value} is not supported (Minimum is)"),
                ));
            }
        }
        "activation" => {
            if !matches!(value, "General" | "none") {
                return Err(err(
                    line,
                    format!("activation {value} is not supported (General is)"),
                ));
            }
        }
        _ => return Err(err(line, format!("'{key}' is not supported here"))),
    }
    Ok(())
}

fn parse_rule(engine: &Engine, line: usize, text: &str) -> Result<Rule, FllError> {
    let tokens: Vec<String> = text
        .replace('(', " ( ")
        .replace(')', " ) ")
        .split_whitespace()
        .map(str::to_owned)
        .collect();
    if tokens.first().map(String::as_str) != Some("if") {
        return Err(err(line, "a rule starts with 'if'"));
    }
    let then = tokens
        .iter()
        .position(|t| t == "then")
        .ok_or_else(|| err(line, "a rule needs 'then'"))?;
    let mut pos = 0;
    let ante = &tokens[1..then];
    let antecedent = parse_or(engine, line, ante, &mut pos)?;
    if pos != ante.len() {
        return Err(err(
            line,
            format!("unexpected '{}' in the antecedent", ante[pos]),
        ));
    }
    let mut rest = &tokens[then + 1..];
    let mut weight = 1.0;
    if let Some(w) = rest.iter().position(|t| t == "with") {
        let [value] = &rest[w + 1..] else {
            return Err(err(line, "'with' takes one weight"));
        };
        weight = number(line, value)?;
        rest = &rest[..w];
    }
    let mut consequents = Vec::new();
    for part in rest.split(|t| t == "and") {
        let [out, is, term] = part else {
            return Err(err(
                line,
                format!("a consequent is 'OUTPUT is TERM', got '{}'", part.join(" ")),
            ));
        };
        if is != "is" {
            return Err(err(line, format!("expected 'is' after {out}")));
        }
        let o = engine
            .outputs
            .iter()
            .position(|v| &v.name == out)
            .ok_or_else(|| err(line, format!("unknown output variable {out}")))?;
        let t = engine.outputs[o]
            .term(term)
            .ok_or_else(|| err(line, format!("output {out} has no term {term}")))?;
        consequents.push((o, t));
    }
    Ok(Rule {
        line,
        antecedent,
        consequents,
        weight,
    })
}

fn parse_or(engine: &Engine, line: usize, t: &[String], pos: &mut usize) -> Result<Expr, FllError> {
    let mut left = parse_and(engine, line, t, pos)?;
    while t.get(*pos).map(String::as_str) == Some("or") {
        *pos += 1;
        let right = parse_and(engine, line, t, pos)?;
        left = Expr::Or(Box::new(left), Box::new(right));
    }
    Ok(left)
}

fn parse_and(
    engine: &Engine,
    line: usize,
    t: &[String],
    pos: &mut usize,
) -> Result<Expr, FllError> {
    let mut left = parse_atom(engine, line, t, pos)?;
    while t.get(*pos).map(String::as_str) == Some("and") {
        *pos += 1;
        let right = parse_atom(engine, line, t, pos)?;
        left = Expr::And(Box::new(left), Box::new(right));
    }
    Ok(left)
}

fn parse_atom(
    engine: &Engine,
    line: usize,
    t: &[String],
    pos: &mut usize,
) -> Result<Expr, FllError> {
    if t.get(*pos).map(String::as_str) == Some("(") {
        *pos += 1;
        let e = parse_or(engine, line, t, pos)?;
        if t.get(*pos).map(String::as_str) != Some(")") {
            return Err(err(line, "missing ')'"));
        }
        *pos += 1;
        return Ok(e);
    }
    let var = t
        .get(*pos)
        .ok_or_else(|| err(line, "the antecedent ends too early"))?;
    let input = engine
        .inputs
        .iter()
        .position(|v| &v.name == var)
        .ok_or_else(|| err(line, format!("unknown input variable {var}")))?;
    if t.get(*pos + 1).map(String::as_str) != Some("is") {
        return Err(err(line, format!("expected 'is' after {var}")));
    }
    *pos += 2;
    let mut negated = false;
    if t.get(*pos).map(String::as_str) == Some("not") {
        negated = true;
        *pos += 1;
    }
    let term = t
        .get(*pos)
        .ok_or_else(|| err(line, format!("{var} is ... what?")))?;
    if matches!(
        term.as_str(),
        "very" | "somewhat" | "seldom" | "extremely" | "any"
    ) {
        return Err(err(
            line,
            format!("hedge '{term}' is not supported (only 'not' is)"),
        ));
    }
    let term_index = engine.inputs[input]
        .term(term)
        .ok_or_else(|| err(line, format!("input {var} has no term {term}")))?;
    *pos += 1;
    Ok(Expr::Is {
        input,
        term: term_index,
        negated,
    })
}

impl Engine {
    fn truth(&self, e: &Expr, x: &[f64]) -> f64 {
        match e {
            Expr::Is {
                input,
                term,
                negated,
            } => {
                let mu = self.inputs[*input].terms[*term].1.eval(x[*input]);
                if *negated { 1.0 - mu } else { mu }
            }
            Expr::And(a, b) => self.truth(a, x).min(self.truth(b, x)),
            Expr::Or(a, b) => self.truth(a, x).max(self.truth(b, x)),
        }
    }

    /// Evaluate with one value per input variable. `exact` integrates the
    /// aggregate exactly instead of with each output's FLL resolution.
    pub fn eval(
        &self,
        values: &BTreeMap<String, f64>,
        exact: bool,
    ) -> Result<BTreeMap<String, Option<f64>>, String> {
        for name in values.keys() {
            if !self.inputs.iter().any(|v| &v.name == name) {
                let known: Vec<&str> = self.inputs.iter().map(|v| v.name.as_str()).collect();
                return Err(format!(
                    "{name} is not an input variable (inputs: {})",
                    known.join(", ")
                ));
            }
        }
        let mut x = Vec::with_capacity(self.inputs.len());
        for v in &self.inputs {
            let value = *values
                .get(&v.name)
                .ok_or_else(|| format!("missing --input {}=VALUE", v.name))?;
            x.push(if v.lock_range {
                value.clamp(v.lo, v.hi)
            } else {
                value
            });
        }
        let mut activation: Vec<Vec<f64>> = self
            .outputs
            .iter()
            .map(|o| vec![0.0; o.terms.len()])
            .collect();
        for r in &self.rules {
            let t = r.weight * self.truth(&r.antecedent, &x);
            for &(o, term) in &r.consequents {
                activation[o][term] = activation[o][term].max(t);
            }
        }
        let mut out = BTreeMap::new();
        for (o, var) in self.outputs.iter().enumerate() {
            let clipped: Vec<Clipped> = var
                .terms
                .iter()
                .zip(&activation[o])
                .filter(|(_, a)| **a > 0.0)
                .map(|((_, shape), a)| Clipped {
                    shape: *shape,
                    level: a.min(1.0),
                })
                .collect();
            let value = if exact {
                centroid_exact(&clipped, var.lo, var.hi)
            } else {
                centroid_midpoint(&clipped, var.lo, var.hi, var.resolution)
            };
            let value = value.or(var.default).map(|v| {
                if var.lock_range {
                    v.clamp(var.lo, var.hi)
                } else {
                    v
                }
            });
            out.insert(var.name.clone(), value);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TWO_INPUTS: &str = "Engine: t\nInputVariable: a\n  range: 0 1\n  term: lo Ramp 1 0\n  term: hi Ramp 0 1\nInputVariable: b\n  range: 0 1\n  term: lo Triangle 0 0 1\n  term: hi Triangle 0 1 1\nOutputVariable: y\n  range: 0 10\n  defuzzifier: Centroid 1000\n  default: nan\n  term: small Triangle 0 2 4\n  term: big Triangle 6 8 10\nRuleBlock: r\n  conjunction: Minimum\n  disjunction: Maximum\n  implication: Minimum\n  rule: if a is hi and b is hi or a is not hi then y is big\n  rule: if (a is lo or b is lo) and b is not hi then y is small with 0.5\n";

    #[test]
    fn and_binds_tighter_than_or_and_weights_scale() {
        let e = parse(TWO_INPUTS).unwrap();
        // a=1, b=0: rule1 = max(min(1, 0), 1-1) = 0; rule2 = 0.5 * min(max(0, 1), 1) = 0.5.
        let out = e
            .eval(
                &BTreeMap::from([("a".into(), 1.0), ("b".into(), 0.0)]),
                true,
            )
            .unwrap();
        assert!((out["y"].unwrap() - 2.0).abs() < 1e-9);
        assert_eq!(e.rules[1].weight, 0.5);
    }

    #[test]
    fn nothing_fired_gives_the_default() {
        let e = parse(TWO_INPUTS).unwrap();
        let out = e
            .eval(
                &BTreeMap::from([("a".into(), 1.0), ("b".into(), 1.0)]),
                false,
            )
            .unwrap();
        assert!(out["y"].unwrap() > 5.0);
        let none = parse(&TWO_INPUTS.replace(
            "rule: if (a is lo or b is lo) and b is not hi then y is small with 0.5\n",
            "",
        ))
        .unwrap()
        .eval(
            &BTreeMap::from([("a".into(), 1.0), ("b".into(), 0.0)]),
            false,
        )
        .unwrap();
        assert_eq!(none["y"], None);
    }

    #[test]
    fn unsupported_features_name_their_line() {
        let e = parse("Engine: t\nInputVariable: a\n  range: 0 1\n  term: lo Gaussian 0 1\n")
            .unwrap_err();
        assert_eq!(e.line, 4);
        assert!(e.message.contains("Gaussian"), "{e}");
        let e = parse("Engine: t\nOutputVariable: y\n  range: 0 1\n  defuzzifier: Bisector 100\n")
            .unwrap_err();
        assert_eq!(e.line, 4);
        assert!(e.message.contains("Bisector"), "{e}");
        let cases = [
            ("rule: if a is very hi then y is big", "hedge"),
            ("implication: AlgebraicProduct", "implication"),
        ];
        for (bad, what) in cases {
            let text = format!(
                "Engine: t\nInputVariable: a\n  range: 0 1\n  term: hi Ramp 0 1\nOutputVariable: y\n  range: 0 1\n  term: s Triangle 0 0.5 1\nRuleBlock: r\n  {bad}\n"
            );
            let e = parse(&text).unwrap_err();
            assert_eq!(e.line, 9, "{bad}: {e}");
            assert!(e.message.contains(what), "{bad}: {e}");
        }
        let e = parse(
            "Engine: t\nInputVariable: a\n  range: 0 1\n  term: hi Ramp 0 1\n  colour: red\n",
        )
        .unwrap_err();
        assert_eq!(e.line, 5);
    }

    #[test]
    fn inputs_are_checked_by_name() {
        let e = parse(TWO_INPUTS).unwrap();
        let missing = e
            .eval(&BTreeMap::from([("a".into(), 1.0)]), false)
            .unwrap_err();
        assert!(missing.contains("--input b="), "{missing}");
        let extra = e
            .eval(
                &BTreeMap::from([("a".into(), 1.0), ("b".into(), 1.0), ("c".into(), 1.0)]),
                false,
            )
            .unwrap_err();
        assert!(extra.contains("c is not an input"), "{extra}");
    }
}
