//! Live validation (projects/README.md): the findings of the document, recomputed
//! when it or the known behaviors change, and the panel that lists them
//! next to the studio's messages. Clicking a finding selects its element
//! and puts the editor at its line.

use runtime::hfsm::{Context, Finding, Location, Severity, validate};

use super::catalog::Catalog;
use super::{Action, Document, Level, Message, Selection};

#[derive(Default)]
pub struct FindingsCache {
    key: Option<(u64, u64)>,
    findings: Vec<Finding>,
}

impl FindingsCache {
    pub fn get(&mut self, doc: &Document, catalog: &Catalog) -> &[Finding] {
        let key = (doc.version(), catalog.version());
        if self.key != Some(key) {
            let ctx = Context {
                behaviors: catalog.disk_names(),
            };
            self.findings = validate(doc.project(), &ctx);
            self.key = Some(key);
        }
        &self.findings
    }
}

/// The element a finding is about.
pub fn selection_of(loc: &Location) -> Selection {
    match (&loc.machine, &loc.state, &loc.transition) {
        (Some(m), Some(s), _) => Selection::State {
            machine: m.clone(),
            state: s.clone(),
        },
        (Some(m), None, Some(t)) => Selection::Transition {
            machine: m.clone(),
            name: t.clone(),
        },
        (Some(m), None, None) => Selection::Machine(m.clone()),
        _ => Selection::None,
    }
}

/// The findings about `sel` (its code's lines included).
pub fn about<'a>(findings: &'a [Finding], sel: &Selection) -> impl Iterator<Item = &'a Finding> {
    findings
        .iter()
        .filter(move |f| selection_of(&f.location) == *sel)
}

/// The worst severity of the findings about `sel`.
pub fn worst(findings: &[Finding], sel: &Selection) -> Option<Severity> {
    about(findings, sel).map(|f| f.severity).min()
}

pub fn severity_color(ui: &egui::Ui, s: Severity) -> egui::Color32 {
    match s {
        Severity::Error => ui.visuals().error_fg_color,
        Severity::Warning => ui.visuals().warn_fg_color,
    }
}

pub fn panel(
    ui: &mut egui::Ui,
    findings: &[Finding],
    messages: &[Message],
    actions: &mut Vec<Action>,
) {
    let errors = findings
        .iter()
        .filter(|f| f.severity == Severity::Error)
        .count();
    let warnings = findings.len() - errors;
    ui.columns(2, |cols| {
        let ui = &mut cols[0];
        ui.strong(format!(
            "Problems: {errors} error(s), {warnings} warning(s)"
        ));
        egui::ScrollArea::vertical()
            .id_salt("findings")
            .auto_shrink([false, false])
            .show(ui, |ui| {
                if findings.is_empty() {
                    ui.label("No problems: the project can be generated and pushed.");
                }
                for f in findings {
                    // `describe` names the line:column inside the code.
                    let text = egui::RichText::new(format!(
                        "{}: {}: {}",
                        f.severity.name(),
                        f.location.describe(),
                        f.message
                    ))
                    .color(severity_color(ui, f.severity));
                    if ui.link(text).clicked() {
                        let sel = selection_of(&f.location);
                        actions.push(match f.location.line {
                            Some(l) => Action::SelectLine(sel, l, f.location.column.unwrap_or(1)),
                            None => Action::Select(sel),
                        });
                    }
                }
            });
        messages_list(&mut cols[1], messages);
    });
}

/// The studio's messages (pushes, saves, robots), newest last.
pub fn messages_list(ui: &mut egui::Ui, messages: &[Message]) {
    ui.strong("Messages");
    egui::ScrollArea::vertical()
        .id_salt("messages")
        .auto_shrink([false, false])
        .stick_to_bottom(true)
        .show(ui, |ui| {
            for m in messages {
                match m.level {
                    Level::Info => ui.label(&m.text),
                    Level::Error => ui.colored_label(ui.visuals().error_fg_color, &m.text),
                };
            }
        });
}
