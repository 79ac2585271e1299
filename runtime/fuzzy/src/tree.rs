//! Introspection of one HBM step: the activation tree (behavior,
//! activation, sub-behaviors) with every rule's truth, for the trace, the
//! telemetry and the monitor.

use serde::{Deserialize, Serialize};

use crate::terms::ControlVar;
use tc_base::body::Kick;
use tc_base::objects::ObjectId;

/// Crisp values of the control variables, API units (mm, mm/s, deg/s); `None` = not set.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct VarValues {
    pub go: Option<f64>,
    pub strafe: Option<f64>,
    pub turn: Option<f64>,
}

impl VarValues {
    pub fn get(&self, v: ControlVar) -> Option<f64> {
        match v {
            ControlVar::Go => self.go,
            ControlVar::Strafe => self.strafe,
            ControlVar::Turn => self.turn,
        }
    }

    pub fn set(&mut self, v: ControlVar, value: Option<f64>) {
        match v {
            ControlVar::Go => self.go = value,
            ControlVar::Strafe => self.strafe = value,
            ControlVar::Turn => self.turn = value,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RuleTrace {
    pub var: ControlVar,
    pub term: String,
    pub truth: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NeedTrace {
    pub object: ObjectId,
    pub truth: f64,
    /// A perceptual rule (`fuzzy.need`) rather than a direct assertion.
    pub rule: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct KickTrace {
    pub kick: Kick,
    pub truth: f64,
}

/// One behavior in the activation tree.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HbmNode {
    pub behavior: String,
    /// The meta-rule's truth (1 for the top behavior), as used for blending.
    pub activation: f64,
    /// False for a sub-behavior whose meta-rule did not fire (not run).
    pub ran: bool,
    /// This behavior's own contribution: its rules or direct set-points.
    pub own: VarValues,
    /// The blended output of this behavior and its sub-behaviors.
    pub output: VarValues,
    pub rules: Vec<RuleTrace>,
    pub needs: Vec<NeedTrace>,
    pub kicks: Vec<KickTrace>,
    pub children: Vec<HbmNode>,
}

impl HbmNode {
    pub fn inactive(behavior: &str) -> Self {
        Self {
            behavior: behavior.to_owned(),
            activation: 0.0,
            ran: false,
            own: VarValues::default(),
            output: VarValues::default(),
            rules: Vec::new(),
            needs: Vec::new(),
            kicks: Vec::new(),
            children: Vec::new(),
        }
    }

    /// Every node of the tree, depth first.
    pub fn walk(&self) -> Vec<&HbmNode> {
        let mut out = vec![self];
        for c in &self.children {
            out.extend(c.walk());
        }
        out
    }

    /// The fuzzy rules of this node: Mamdani rules, meta-rules and kick
    /// rules (perceptual rules are counted apart).
    pub fn own_rule_count(&self) -> usize {
        self.rules.len() + self.children.len() + self.kicks.len()
    }

    pub fn own_perceptual_rule_count(&self) -> usize {
        self.needs.iter().filter(|n| n.rule).count()
    }
}
