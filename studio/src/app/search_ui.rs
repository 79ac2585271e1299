//! Find (Ctrl+F): a window listing every hit of the typed text in the
//! names and code of every machine; a click selects the element and puts
//! the cursor at the hit.

use runtime::hfsm::search::{Hit, MAX_HITS, Place, search};

use super::{Action, Document, Selection};

#[derive(Default)]
pub struct SearchPanel {
    pub open: bool,
    pub text: String,
    focus: bool,
    /// The hits of (document version, text).
    cache: Option<(u64, String, Vec<Hit>)>,
}

impl SearchPanel {
    /// Open it with the keyboard in its field.
    pub fn open(&mut self) {
        self.open = true;
        self.focus = true;
    }

    /// The hits for the document as it is.
    pub fn hits(&mut self, doc: &Document) -> &[Hit] {
        let fresh = self
            .cache
            .as_ref()
            .is_some_and(|(v, t, _)| *v == doc.version() && *t == self.text);
        if !fresh {
            let hits = search(doc.project(), &self.text);
            self.cache = Some((doc.version(), self.text.clone(), hits));
        }
        self.cache.as_ref().map_or(&[], |(_, _, h)| h.as_slice())
    }

    pub fn show(&mut self, ctx: &egui::Context, doc: &Document, actions: &mut Vec<Action>) {
        if !self.open {
            return;
        }
        let mut open = true;
        egui::Window::new("Find")
            .open(&mut open)
            .default_width(460.0)
            .default_pos(ctx.content_rect().right_top() + egui::vec2(-480.0, 60.0))
            .show(ctx, |ui| self.contents(ui, doc, actions));
        if !open || ctx.input(|i| i.key_pressed(egui::Key::Escape)) {
            self.open = false;
        }
    }

    fn contents(&mut self, ui: &mut egui::Ui, doc: &Document, actions: &mut Vec<Action>) {
        let label = ui.label("Find in names and code");
        let r = ui
            .add(
                egui::TextEdit::singleline(&mut self.text)
                    .hint_text("text (any case)")
                    .desired_width(f32::INFINITY),
            )
            .labelled_by(label.id);
        if std::mem::take(&mut self.focus) {
            r.request_focus();
        }
        let enter = r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
        let hits = self.hits(doc).to_vec();
        if self.text.trim().is_empty() {
            ui.weak("type to search every machine");
            return;
        }
        ui.label(match hits.len() {
            0 => "no hits".to_owned(),
            n if n >= MAX_HITS => format!("the first {n} hits"),
            n => format!("{n} hit(s)"),
        });
        if enter && let Some(h) = hits.first() {
            actions.push(jump(h));
        }
        egui::ScrollArea::vertical()
            .max_height(360.0)
            .show(ui, |ui| {
                for h in &hits {
                    if ui.link(describe(h)).clicked() {
                        actions.push(jump(h));
                    }
                }
            });
    }
}

/// `Score / DoKick, line 2:17: chaos.setBehavior(…)`.
pub fn describe(h: &Hit) -> String {
    let place = match &h.place {
        Place::Machine => format!("machine {}", h.machine),
        Place::State(s) => format!("{} / {s}", h.machine),
        Place::Transition(t) => format!("{} / transition {t}", h.machine),
    };
    match h.line {
        Some((l, c)) => format!("{place}, line {l}:{c}: {}", h.text),
        None => format!("{place} (name)"),
    }
}

/// Select the hit's element, the cursor at the hit in code.
fn jump(h: &Hit) -> Action {
    let sel = match &h.place {
        Place::Machine => Selection::Machine(h.machine.clone()),
        Place::State(s) => Selection::State {
            machine: h.machine.clone(),
            state: s.clone(),
        },
        Place::Transition(t) => Selection::Transition {
            machine: h.machine.clone(),
            name: t.clone(),
        },
    };
    match h.line {
        Some((l, c)) => Action::SelectLine(sel, l, c),
        None => Action::Select(sel),
    }
}
