//! The graph of the open machine, on `egui-snarl`: a node per state (a
//! meta-state looks different and names its machine; the initial state is
//! marked), an output pin per outgoing transition labelled with its name
//! and priority, wired to its target's input pin, and a last "+" pin to
//! drag new transitions from.
//!
//! The document is the truth: the snarl is rebuilt from the machine
//! whenever the document or the machine shown changes, and what the user
//! does in it (connect, drag, menus) comes back as [`Action`]s.

use std::collections::HashMap;

use egui::{Color32, Pos2, RichText, Stroke};
use egui_snarl::ui::{PinInfo, SnarlStyle, SnarlViewer, SnarlWidget, WireStyle};
use egui_snarl::{InPin, InPinId, NodeId, OutPin, OutPinId, Snarl};
use runtime::hfsm::{Finding, Machine, Project, Severity, Transition};

use super::findings::{severity_color, worst};
use super::{Action, Document, Selection, StudioCommand, document::fresh_name};

/// A behavior dragged from the insert list (dropped on the graph: a new
/// state that runs it).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BehaviorDrop(pub String);

/// A node of the snarl: the state it shows.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StateNode {
    pub state: String,
}

#[derive(Default)]
pub struct GraphView {
    snarl: Snarl<StateNode>,
    /// (document version, machine) the snarl was built from.
    key: Option<(u64, String)>,
    /// Per machine: the view fitted to it and the graph's size then,
    /// until the user pans or zooms (then `None`: the view is theirs).
    fitted: std::collections::BTreeMap<String, Option<(egui::emath::TSTransform, egui::Vec2)>>,
    /// The view's transform last frame (graph to screen).
    transform: egui::emath::TSTransform,
    /// A view to put back next frame (after the snarl's state is reset).
    restore: Option<egui::emath::TSTransform>,
    /// Where each node was last frame (to move the rest of a selection
    /// with a dragged node).
    last_pos: HashMap<NodeId, Pos2>,
    /// Where a Shift-drag box selection started (screen).
    box_start: Option<Pos2>,
    /// A wire being dragged from this output pin (state, output).
    wire_from: Option<(String, usize)>,
    /// Bumped to give the snarl a fresh state: its own selection, which
    /// moves nodes together, must never hold a node ours does not.
    epoch: u64,
    /// Each node's extent last frame (graph units).
    rects: HashMap<String, egui::Rect>,
    /// The graph's area on screen last frame.
    area: Option<egui::Rect>,
    /// The selected robot's active HFSM path (its state is highlighted).
    pub active_path: Option<String>,
    /// The HFSM paths with a state breakpoint, and the transitions
    /// (MACHINE/NAME) with one: their red dots.
    pub state_breakpoints: Vec<String>,
    pub transition_breakpoints: Vec<String>,
    /// Said above the graph when the selected robot runs another project.
    pub robot_note: Option<String>,
    /// How states and transitions differ from a file compared with
    /// (machine, name).
    pub diff_marks: HashMap<(String, String), super::compare_ui::Mark>,
}

/// Output `output` of `src` (its transitions `out`, in checking order)
/// wired to `dst`: the transition retargeted, or (from the "+" pin) a new
/// one.
fn wire_command(
    m: &Machine,
    out: &[&Transition],
    src: &str,
    output: usize,
    dst: &str,
) -> StudioCommand {
    match out.get(output) {
        Some(t) => StudioCommand::SetTransitionTarget {
            machine: m.name.clone(),
            name: t.name.clone(),
            to: dst.to_owned(),
        },
        None => StudioCommand::AddTransition {
            machine: m.name.clone(),
            name: fresh_name(
                |n| m.transitions.iter().any(|t| t.name == n),
                &format!("To{}", dst.replace(' ', "")),
            ),
            from: src.to_owned(),
            to: dst.to_owned(),
        },
    }
}

/// The transitions leaving each state of `m`, in checking order.
fn leaving(m: &Machine) -> HashMap<&str, Vec<&Transition>> {
    let mut out: HashMap<&str, Vec<&Transition>> = HashMap::new();
    for t in &m.transitions {
        out.entry(t.from.as_str()).or_default().push(t);
    }
    for ts in out.values_mut() {
        ts.sort_by_key(|t| t.priority); // stable: ties keep file order
    }
    out
}

/// Rough size of a node in graph units, for fitting the view.
const NODE_SIZE: egui::Vec2 = egui::vec2(220.0, 150.0);

/// The transform that shows all of `m`'s nodes inside `viewport`.
pub fn fit_transform(m: &Machine, viewport: egui::Rect) -> egui::emath::TSTransform {
    let mut bb = egui::Rect::NOTHING;
    for (i, s) in m.states.iter().enumerate() {
        let p = s.pos.unwrap_or_else(|| default_pos(i));
        let min = Pos2::new(p[0] as f32, p[1] as f32);
        bb = bb.union(egui::Rect::from_min_size(min, NODE_SIZE));
    }
    if !bb.is_positive() {
        return egui::emath::TSTransform::IDENTITY;
    }
    let bb = bb.expand(40.0);
    let scale = (viewport.width() / bb.width())
        .min(viewport.height() / bb.height())
        .clamp(MIN_SCALE, 1.0);
    egui::emath::TSTransform::new(
        viewport.center().to_vec2() - bb.center().to_vec2() * scale,
        scale,
    )
}

/// Where a state without a saved position goes.
fn default_pos(index: usize) -> [f64; 2] {
    [(index % 4) as f64 * 280.0, (index / 4) as f64 * 200.0]
}

/// The snarl of a machine: nodes in state order, wires for transitions.
pub fn build(m: &Machine) -> Snarl<StateNode> {
    let mut snarl = Snarl::new();
    let mut ids = HashMap::new();
    for (i, s) in m.states.iter().enumerate() {
        let pos = s.pos.unwrap_or_else(|| default_pos(i));
        let id = snarl.insert_node(
            Pos2::new(pos[0] as f32, pos[1] as f32),
            StateNode {
                state: s.name.clone(),
            },
        );
        ids.insert(s.name.as_str(), id);
    }
    for s in &m.states {
        for (k, t) in m.transitions_from(&s.name).iter().enumerate() {
            if let (Some(&from), Some(&to)) = (ids.get(t.from.as_str()), ids.get(t.to.as_str())) {
                snarl.connect(
                    OutPinId {
                        node: from,
                        output: k,
                    },
                    InPinId { node: to, input: 0 },
                );
            }
        }
    }
    snarl
}

/// The farthest the view zooms out (a machine of hundreds of states fits).
const MIN_SCALE: f32 = 0.05;

/// Below this zoom a node shows its name and pins only.
const DETAIL_SCALE: f32 = 0.45;

fn style(detail: bool) -> SnarlStyle {
    SnarlStyle {
        // Input pin on top, the body, then a row per transition: the
        // transition labels get the node's whole width.
        node_layout: Some(egui_snarl::ui::NodeLayout::sandwich()),
        // Pins outside the frame: inside, egui-snarl 0.12 lets an output
        // pin cover the end of its label.
        pin_placement: Some(egui_snarl::ui::PinPlacement::Outside { margin: 2.0 }),
        // Curves read better; from afar, straight wires cost less.
        wire_style: Some(if detail {
            WireStyle::Bezier5
        } else {
            WireStyle::Line
        }),
        wire_width: Some(2.0),
        wire_layer: Some(egui_snarl::ui::WireLayer::BehindNodes),
        // The window's selection is drawn by `node_frame`; the snarl's own
        // (which only moves nodes together) stays invisible.
        select_style: Some(egui_snarl::ui::SelectionStyle {
            margin: egui::Margin::ZERO,
            rounding: egui::CornerRadius::ZERO,
            fill: Color32::TRANSPARENT,
            stroke: Stroke::NONE,
        }),
        collapsible: Some(false),
        centering: Some(true),
        min_scale: Some(MIN_SCALE),
        max_scale: Some(2.0),
        ..SnarlStyle::new()
    }
}

impl GraphView {
    /// The snarl's id (and its layer's) for `machine`.
    pub fn id(&self, machine: &str) -> egui::Id {
        egui::Id::new(("hfsm-graph", machine, self.epoch))
    }

    /// The part of the graph in view (graph units).
    pub fn viewport(&self) -> egui::Rect {
        self.transform
            .inverse()
            .mul_rect(self.area.unwrap_or(egui::Rect::NOTHING))
    }

    /// Where `state`'s node was drawn last frame, on screen.
    pub fn node_rect(&self, state: &str) -> Option<egui::Rect> {
        self.rects.get(state).map(|r| self.transform.mul_rect(*r))
    }

    /// Fit `machine` again next time it is shown (after a layout).
    pub fn refit(&mut self, machine: &str) {
        self.fitted.remove(machine);
    }

    /// The transform to apply this frame, if any: a first fit, a refit
    /// after a resize while the user has not moved the view, or a view
    /// put back.
    fn wanted_transform(
        &mut self,
        m: &Machine,
        viewport: egui::Rect,
    ) -> Option<egui::emath::TSTransform> {
        if let Some(t) = self.restore.take() {
            return Some(t);
        }
        let size = viewport.size();
        let entry = self.fitted.get(&m.name).copied();
        match entry {
            // The user moved the view: leave it.
            Some(None) => None,
            Some(Some((t, _))) if t != self.transform => {
                self.fitted.insert(m.name.clone(), None);
                None
            }
            Some(Some((_, was))) if (was - size).length() < 1.0 => None,
            _ => {
                let t = fit_transform(m, viewport);
                self.fitted.insert(m.name.clone(), Some((t, size)));
                Some(t)
            }
        }
    }

    pub fn show(
        &mut self,
        ui: &mut egui::Ui,
        doc: &Document,
        path: &[String],
        selection: &Selection,
        findings: &[Finding],
        actions: &mut Vec<Action>,
    ) {
        if breadcrumbs(ui, path, self.robot_note.as_deref(), actions)
            && let Some(m) = path.last()
        {
            self.refit(m);
        }
        let Some(m) = path.last().and_then(|m| doc.project().machine(m)) else {
            ui.label("No machine to show: add one with + Machine.");
            return;
        };
        let key = (doc.version(), m.name.clone());
        if self.key.as_ref() != Some(&key) {
            if self.key.as_ref().map(|k| &k.1) != Some(&m.name) {
                self.transform = egui::emath::TSTransform::IDENTITY;
            }
            self.snarl = build(m);
            self.key = Some(key);
            self.last_pos.clear();
        }
        let fit = self.wanted_transform(m, ui.available_rect_before_wrap());
        let active = self
            .active_path
            .as_deref()
            .and_then(|p| active_state(doc.project(), p, &m.name));
        let p = doc.project();
        let (breaks, transition_breaks) = self.breakpoints_of(p, m);
        let scale = fit.map_or(self.transform.scaling, |t| t.scaling);
        let marks = std::mem::take(&mut self.diff_marks);
        let detail = scale >= DETAIL_SCALE;
        let mut viewer = Viewer {
            fit,
            detail,
            live: self.active_path.is_some(),
            seen: None,
            rows: Vec::new(),
            rects: HashMap::new(),
            active,
            breaks,
            transition_breaks,
            project: p,
            machine: m,
            findings,
            selection,
            actions,
            root: doc.project().root == m.name,
            machines: doc
                .project()
                .machines
                .iter()
                .map(|x| x.name.clone())
                .collect(),
            index: m
                .states
                .iter()
                .enumerate()
                .map(|(i, s)| (s.name.as_str(), i))
                .collect(),
            leaving: leaving(m),
            diff_marks: &marks,
        };
        let widget = SnarlWidget::new().id(self.id(&m.name)).style(style(detail));
        let pushed = viewer.actions.len();
        let area = ui.available_rect_before_wrap();
        // Selectable text would take the drag from the node under it: a
        // node moves wherever it is grabbed.
        ui.style_mut().interaction.selectable_labels = false;
        widget.show(&mut self.snarl, &mut viewer, ui);
        let Viewer {
            seen,
            rects,
            rows,
            actions,
            ..
        } = viewer;
        let acted = actions.len() > pushed;
        if let Some(t) = seen {
            self.transform = t;
        }
        self.pointer(ui, m, selection, &rects, area, acted, actions);
        self.wire_onto_body(ui, m, &rows, &rects, acted, actions);
        self.dropped_behavior(ui, m, area, actions);
        self.rects = rects;
        self.area = Some(area);
        self.mini_map(ui, m, selection);
        self.move_selection_along(m, selection);
        // The snarl's own selection (Shift-click) moves its nodes
        // together: reset it when it holds a node ours does not.
        let theirs = widget.get_selected_nodes(ui);
        if theirs.iter().any(|id| {
            self.snarl
                .get_node(*id)
                .is_none_or(|n| !selection.has_state(&m.name, &n.state))
        }) {
            self.epoch += 1;
            self.restore = Some(self.transform);
        }
        self.commit_moves(ui, m, actions);
        self.diff_marks = marks;
    }
}

impl GraphView {
    /// Dragged nodes: their new positions once the pointer is up.
    fn commit_moves(&self, ui: &egui::Ui, m: &Machine, actions: &mut Vec<Action>) {
        if !ui.input(|i| i.pointer.any_down()) {
            let moves: Vec<(String, [f64; 2])> = self
                .snarl
                .nodes_pos_ids()
                .filter_map(|(_, pos, n)| {
                    let s = m.state(&n.state)?;
                    let now = [f64::from(pos.x).round(), f64::from(pos.y).round()];
                    let was = s.pos.unwrap_or([f64::NAN, f64::NAN]);
                    ((now[0] - was[0]).abs() > 0.5
                        || (now[1] - was[1]).abs() > 0.5
                        || was[0].is_nan())
                    .then(|| (n.state.clone(), now))
                })
                .collect();
            if !moves.is_empty() {
                actions.push(Action::Edit(StudioCommand::MoveStates {
                    machine: m.name.clone(),
                    moves,
                }));
            }
        }
    }

    /// The states of `m` with a breakpoint on entering, and its
    /// transitions with one.
    fn breakpoints_of(
        &self,
        p: &Project,
        m: &Machine,
    ) -> (
        std::collections::BTreeSet<String>,
        std::collections::BTreeSet<String>,
    ) {
        let breaks = m
            .states
            .iter()
            .filter(|s| {
                super::state_path(p, &m.name, &s.name)
                    .is_some_and(|path| self.state_breakpoints.contains(&path))
            })
            .map(|s| s.name.clone())
            .collect();
        let transitions = self
            .transition_breakpoints
            .iter()
            .filter_map(|t| t.strip_prefix(&format!("{}/", m.name)))
            .map(str::to_owned)
            .collect();
        (breaks, transitions)
    }

    /// A wire dragged from an output pin and let go over a node's body
    /// (not its input pin, which the snarl handles) connects to it too.
    fn wire_onto_body(
        &mut self,
        ui: &egui::Ui,
        m: &Machine,
        rows: &[(String, usize, egui::Rect)],
        rects: &HashMap<String, egui::Rect>,
        acted: bool,
        actions: &mut Vec<Action>,
    ) {
        let (pos, pressed, released) = ui.input(|i| {
            (
                i.pointer.interact_pos(),
                i.pointer.primary_pressed(),
                i.pointer.primary_released(),
            )
        });
        let Some(pos) = pos else { return };
        let g = self.transform.inverse().mul_pos(pos);
        if pressed {
            // An output pin sits just right of its row.
            self.wire_from = rows
                .iter()
                .find(|(_, _, r)| {
                    g.x >= r.right()
                        && g.x <= r.right() + 30.0
                        && g.y >= r.top()
                        && g.y <= r.bottom()
                })
                .map(|(s, o, _)| (s.clone(), *o));
        }
        if !released {
            return;
        }
        let Some((src, output)) = self.wire_from.take() else {
            return;
        };
        let Some(dst) = rects
            .iter()
            .find(|(_, r)| r.contains(g))
            .map(|(s, _)| s.clone())
        else {
            return;
        };
        // Let go over its own node: most likely a slip (a transition to
        // itself is made on its input pin).
        if acted || dst == src {
            return;
        }
        let out = m.transitions_from(&src);
        actions.push(Action::Edit(wire_command(m, &out, &src, output, &dst)));
    }

    /// A behavior dropped on the graph: a state named after it, running
    /// it, where it was dropped.
    fn dropped_behavior(
        &self,
        ui: &egui::Ui,
        m: &Machine,
        area: egui::Rect,
        actions: &mut Vec<Action>,
    ) {
        let (released, pos) = ui.input(|i| (i.pointer.any_released(), i.pointer.interact_pos()));
        let Some(pos) = pos.filter(|p| released && area.contains(*p)) else {
            return;
        };
        let Some(drop) = egui::DragAndDrop::take_payload::<BehaviorDrop>(ui.ctx()) else {
            return;
        };
        let g = self.transform.inverse().mul_pos(pos);
        let mut base: String = drop.0.clone();
        if let Some(first) = base.get(..1) {
            base = format!("{}{}", first.to_uppercase(), &base[1..]);
        }
        actions.push(Action::Edit(StudioCommand::AddBehaviorState {
            machine: m.name.clone(),
            name: fresh_name(|x| m.state(x).is_some(), &base),
            pos: [f64::from(g.x).round(), f64::from(g.y).round()],
            behavior: drop.0.clone(),
        }));
    }

    /// Clicks and the box: a click on a node selects its state (with
    /// Shift or Ctrl, adds it to the selection or takes it out), a click
    /// on the background selects the machine, a Shift-drag on the
    /// background selects the states its box touches (added).
    #[allow(clippy::too_many_arguments)]
    fn pointer(
        &mut self,
        ui: &egui::Ui,
        m: &Machine,
        selection: &Selection,
        rects: &HashMap<String, egui::Rect>,
        area: egui::Rect,
        acted: bool,
        actions: &mut Vec<Action>,
    ) {
        let to_graph = self.transform.inverse();
        let (pos, pressed, released, clicked, mods) = ui.input(|i| {
            (
                i.pointer.interact_pos(),
                i.pointer.primary_pressed(),
                i.pointer.primary_released(),
                i.pointer.primary_clicked(),
                i.modifiers,
            )
        });
        let Some(pos) = pos else { return };
        let node_at = |p: Pos2| {
            let g = to_graph.mul_pos(p);
            rects
                .iter()
                .find(|(_, r)| r.contains(g))
                .map(|(s, _)| s.clone())
        };
        // Not through a window or menu above the graph.
        let over_graph = area.contains(pos)
            && ui
                .ctx()
                .layer_id_at(pos)
                .is_none_or(|l| l.order == ui.layer_id().order);
        if pressed && over_graph && mods.shift && node_at(pos).is_none() {
            self.box_start = Some(pos);
        }
        if let Some(start) = self.box_start {
            let bx = egui::Rect::from_two_pos(start, pos);
            if released {
                self.box_start = None;
                let g =
                    egui::Rect::from_two_pos(to_graph.mul_pos(bx.min), to_graph.mul_pos(bx.max));
                let mut now: Vec<String> = match selection.states() {
                    Some((mm, s)) if mm == m.name => s.into_iter().map(str::to_owned).collect(),
                    _ => Vec::new(),
                };
                // In state order, so that the selection reads as the graph.
                for s in &m.states {
                    if rects.get(&s.name).is_some_and(|r| r.intersects(g)) && !now.contains(&s.name)
                    {
                        now.push(s.name.clone());
                    }
                }
                actions.push(Action::Select(Selection::of_states(&m.name, now)));
            }
            return;
        }
        if !clicked || !over_graph {
            return;
        }
        match node_at(pos) {
            Some(state) if mods.shift || mods.command => {
                actions.push(Action::Select(selection.toggled(&m.name, &state)));
            }
            // A click on a transition's row or a dot said what it wants.
            Some(state) if !acted => actions.push(Action::Select(Selection::State {
                machine: m.name.clone(),
                state,
            })),
            None if !acted && !mods.shift && !mods.command => {
                actions.push(Action::Select(Selection::Machine(m.name.clone())));
            }
            _ => {}
        }
    }

    /// A dragged node of the selection drags the rest of it along.
    fn move_selection_along(&mut self, m: &Machine, selection: &Selection) {
        let now: HashMap<NodeId, (Pos2, String)> = self
            .snarl
            .nodes_pos_ids()
            .map(|(id, p, n)| (id, (p, n.state.clone())))
            .collect();
        let moved: Vec<(NodeId, egui::Vec2)> = now
            .iter()
            .filter_map(|(id, (p, _))| {
                let was = self.last_pos.get(id)?;
                let d = *p - *was;
                (d.length() > 0.0).then_some((*id, d))
            })
            .collect();
        let drags_selected = moved
            .iter()
            .any(|(id, _)| selection.has_state(&m.name, &now[id].1));
        if let (true, Some(&(_, delta))) = (drags_selected, moved.first()) {
            for (id, (_, state)) in &now {
                let already = moved.iter().any(|(x, _)| x == id);
                if !already
                    && selection.has_state(&m.name, state)
                    && let Some(info) = self.snarl.get_node_info_mut(*id)
                {
                    info.pos += delta;
                }
            }
        }
        self.last_pos = self
            .snarl
            .nodes_pos_ids()
            .map(|(id, p, _)| (id, p))
            .collect();
    }
}

/// The mini map's largest size on screen.
const MINI_MAP: egui::Vec2 = egui::vec2(220.0, 140.0);
/// From this many states on a machine has a mini map (smaller ones have
/// one only when part of them is out of view).
const MINI_MAP_STATES: usize = 12;

impl GraphView {
    /// Each state's extent in graph units: as drawn, or estimated.
    fn extents(&self, m: &Machine) -> Vec<(String, egui::Rect)> {
        m.states
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let r = self.rects.get(&s.name).copied().unwrap_or_else(|| {
                    let p = s.pos.unwrap_or_else(|| default_pos(i));
                    egui::Rect::from_min_size(Pos2::new(p[0] as f32, p[1] as f32), NODE_SIZE)
                });
                (s.name.clone(), r)
            })
            .collect()
    }

    /// The machine in small at the graph's bottom right, with the part in
    /// view outlined; a click or a drag there moves the view.
    fn mini_map(&mut self, ui: &egui::Ui, m: &Machine, selection: &Selection) {
        let nodes = self.extents(m);
        let Some(bb) = nodes.iter().map(|(_, r)| *r).reduce(egui::Rect::union) else {
            return;
        };
        let Some(graph) = self.area else { return };
        let view = self.viewport();
        if m.states.len() < MINI_MAP_STATES && view.contains_rect(bb) {
            return;
        }
        let bb = bb.expand(40.0);
        let k = (MINI_MAP.x / bb.width()).min(MINI_MAP.y / bb.height());
        let size = bb.size() * k;
        let at = graph.right_bottom() - size - egui::vec2(12.0, 12.0);
        let to_map = |p: Pos2| at + (p - bb.min) * k;
        let area = egui::Area::new(ui.id().with(("mini-map", &m.name)))
            .order(egui::Order::Foreground)
            .fixed_pos(at)
            .show(ui.ctx(), |ui| {
                let (rect, r) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
                r.widget_info(|| {
                    egui::WidgetInfo::labeled(egui::WidgetType::Other, true, "mini map")
                });
                let painter = ui.painter_at(rect);
                let visuals = ui.visuals();
                painter.rect_filled(rect, 4.0, visuals.extreme_bg_color.gamma_multiply(0.92));
                painter.rect_stroke(rect, 4.0, visuals.window_stroke, egui::StrokeKind::Inside);
                for (name, n) in &nodes {
                    let fill = if selection.has_state(&m.name, name) {
                        SELECTED
                    } else if self.active_path.is_some()
                        && self
                            .active_path
                            .as_deref()
                            .is_some_and(|p| p.ends_with(&format!("/{name}")))
                    {
                        ACTIVE
                    } else {
                        visuals.text_color().gamma_multiply(0.6)
                    };
                    let r = egui::Rect::from_two_pos(to_map(n.min), to_map(n.max));
                    // At least a visible dot, however small the map.
                    let r = egui::Rect::from_center_size(
                        r.center(),
                        r.size().max(egui::vec2(3.0, 2.0)),
                    );
                    painter.rect_filled(r, 1.0, fill);
                }
                let v = egui::Rect::from_two_pos(to_map(view.min), to_map(view.max));
                painter.rect_stroke(
                    v.intersect(rect),
                    2.0,
                    Stroke::new(1.5, visuals.strong_text_color()),
                    egui::StrokeKind::Inside,
                );
                r
            });
        let r = area.inner;
        if (r.clicked() || r.dragged())
            && let Some(p) = r.interact_pointer_pos()
        {
            // The view's centre goes to the graph point under the pointer.
            let g = bb.min + (p - at) / k;
            let mut t = self.transform;
            t.translation = graph.center().to_vec2() - g.to_vec2() * t.scaling;
            self.restore = Some(t);
            self.fitted.insert(m.name.clone(), None);
            ui.ctx().request_repaint();
        }
    }
}

/// The path of machines shown, and a button to fit the view (true when clicked).
fn breadcrumbs(
    ui: &mut egui::Ui,
    path: &[String],
    note: Option<&str>,
    actions: &mut Vec<Action>,
) -> bool {
    ui.horizontal(|ui| {
        let fit = ui
            .button("Fit")
            .on_hover_text("show the whole machine")
            .clicked();
        for (i, m) in path.iter().enumerate() {
            if i > 0 {
                ui.label("/");
            }
            let last = i + 1 == path.len();
            let text = if last {
                RichText::new(m).strong()
            } else {
                RichText::new(m)
            };
            if ui
                .add_enabled(!last, egui::Button::new(text).frame(!last))
                .on_hover_text("back up to this machine")
                .clicked()
            {
                actions.push(Action::Breadcrumb(i));
            }
        }
        match note {
            Some(n) => {
                ui.colored_label(Color32::from_rgb(230, 170, 50), format!("  ·  {n}"));
            }
            None => {
                ui.weak("  ·  drag a pin to a state to add or retarget a transition, right-click for menus, double-click a meta-state to open it");
            }
        }
        fit
    })
    .inner
}

/// The state of `machine` on a robot's active HFSM path
/// (`Root/State/SubState…`), if the path goes through `machine`.
pub fn active_state(p: &Project, path: &str, machine: &str) -> Option<String> {
    let mut parts = path.split('/');
    let mut current = parts.next()?.to_owned();
    if current != p.root {
        return None;
    }
    for state in parts {
        let m = p.machine(&current)?;
        let s = m.state(state)?;
        if current == machine {
            return Some(state.to_owned());
        }
        current = s.machine.clone()?;
    }
    None
}

struct Viewer<'a> {
    /// A view to set this frame (fitting the machine).
    fit: Option<egui::emath::TSTransform>,
    /// Zoomed in enough to read: dots, code, transition names. Zoomed
    /// out, a node shows its name and pins only (a machine of hundreds of
    /// states stays quick to draw, and its text would be unreadable).
    detail: bool,
    /// The view this frame, as the snarl has it.
    seen: Option<egui::emath::TSTransform>,
    /// A robot reports where it is in the project (its badge may come).
    live: bool,
    /// Each output row drawn: (state, output, row extent in graph units);
    /// its pin is just right of it.
    rows: Vec<(String, usize, egui::Rect)>,
    /// Each node's extent in graph units (header, body and rows drawn).
    rects: HashMap<String, egui::Rect>,
    /// The states of this machine with a breakpoint on entering, and its
    /// transitions with one.
    breaks: std::collections::BTreeSet<String>,
    transition_breaks: std::collections::BTreeSet<String>,
    project: &'a Project,
    /// The state the selected robot is in, in this machine.
    active: Option<String>,
    machine: &'a Machine,
    findings: &'a [Finding],
    selection: &'a Selection,
    actions: &'a mut Vec<Action>,
    root: bool,
    /// Every machine of the project (for new meta-states).
    machines: Vec<String>,
    /// How states and transitions differ from a file compared with.
    diff_marks: &'a HashMap<(String, String), super::compare_ui::Mark>,
    /// Per state: its index, and the transitions leaving it in checking
    /// order (looked up for every pin every frame: a big machine cannot
    /// afford a scan each time).
    index: HashMap<&'a str, usize>,
    leaving: HashMap<&'a str, Vec<&'a Transition>>,
}

impl<'a> Viewer<'a> {
    fn state_sel(&self, state: &str) -> Selection {
        Selection::State {
            machine: self.machine.name.clone(),
            state: state.to_owned(),
        }
    }

    fn outgoing(&self, state: &str) -> Vec<&'a Transition> {
        self.leaving.get(state).cloned().unwrap_or_default()
    }

    fn state(&self, state: &str) -> Option<&'a runtime::hfsm::State> {
        let m: &'a Machine = self.machine;
        self.index.get(state).and_then(|&i| m.states.get(i))
    }

    fn is_meta(&self, state: &str) -> Option<&'a str> {
        self.state(state).and_then(|s| s.machine.as_deref())
    }

    /// How `name` (a state or transition here) differs from the file
    /// compared with.
    fn diff_mark(&self, name: &str) -> Option<super::compare_ui::Mark> {
        if self.diff_marks.is_empty() {
            return None;
        }
        self.diff_marks
            .get(&(self.machine.name.clone(), name.to_owned()))
            .copied()
    }

    /// Output `output` of `src` wired to `dst`.
    fn wire(&mut self, src: &str, output: usize, dst: &str) {
        let cmd = wire_command(self.machine, &self.outgoing(src), src, output, dst);
        self.actions.push(Action::Edit(cmd));
    }

    /// A header seen from afar: the name alone.
    fn header_far(&mut self, n: &StateNode, sel: &Selection, ui: &mut egui::Ui) {
        let mut title = RichText::new(self.title(n)).strong();
        if let Some(s) = worst(self.findings, sel) {
            title = title.color(severity_color(ui, s));
        }
        let r = ui.add(egui::Label::new(title).sense(egui::Sense::click()));
        if double_clicked_on(ui, &r)
            && let Some(sub) = self.is_meta(&n.state)
        {
            self.actions.push(Action::Descend(sub.to_owned()));
        }
        self.note(&n.state, ui);
    }

    /// Grow `state`'s node extent by what `ui` drew.
    fn note(&mut self, state: &str, ui: &egui::Ui) {
        let r = ui.min_rect();
        self.rects
            .entry(state.to_owned())
            .and_modify(|x| *x = x.union(r))
            .or_insert(r);
    }
}

const WIRE_COLORS: [Color32; 6] = [
    Color32::from_rgb(110, 160, 230),
    Color32::from_rgb(120, 200, 140),
    Color32::from_rgb(220, 150, 90),
    Color32::from_rgb(190, 130, 220),
    Color32::from_rgb(90, 200, 210),
    Color32::from_rgb(220, 200, 90),
];
const META_FILL_DARK: Color32 = Color32::from_rgb(36, 52, 78);
const META_FILL_LIGHT: Color32 = Color32::from_rgb(214, 226, 246);
const INITIAL: Color32 = Color32::from_rgb(80, 190, 110);
const SELECTED: Color32 = Color32::from_rgb(250, 200, 60);
const ACTIVE: Color32 = Color32::from_rgb(255, 110, 70);
const BREAKPOINT: Color32 = Color32::from_rgb(225, 50, 50);

impl Viewer<'_> {
    /// The row of output `output` of `n`, and its pin.
    fn output_row(
        &mut self,
        n: &StateNode,
        out: &[&Transition],
        output: usize,
        ui: &mut egui::Ui,
    ) -> PinInfo {
        if !self.detail {
            // From afar a row is its pin: room for it, no text.
            ui.allocate_space(egui::vec2(60.0, 12.0));
            let color = out.get(output).map_or(Color32::from_gray(120), |t| {
                WIRE_COLORS[self.index.get(t.to.as_str()).copied().unwrap_or(0) % WIRE_COLORS.len()]
            });
            return PinInfo::circle().with_fill(color).with_wire_color(color);
        }
        match out.get(output) {
            Some(t) => {
                let sel = Selection::Transition {
                    machine: self.machine.name.clone(),
                    name: t.name.clone(),
                };
                let bad = worst(self.findings, &sel);
                let on = self.transition_breaks.contains(&t.name);
                let dot = ui
                    .add(
                        egui::Label::new(if on {
                            RichText::new("🔴").color(BREAKPOINT)
                        } else {
                            RichText::new("○").weak()
                        })
                        .sense(egui::Sense::click())
                        .selectable(false),
                    )
                    .on_hover_text(if on {
                        "a breakpoint on this transition: click to clear it (when: in the inspector)"
                    } else {
                        "click to pause the selected robot when this transition fires"
                    });
                if clicked_on(ui, &dot) {
                    let transition = format!("{}/{}", self.machine.name, t.name);
                    let when = (!on).then_some(protocol::debug::TransitionWhen::Fired);
                    self.actions
                        .push(Action::SetTransitionBreakpoint(transition, when));
                }
                let mut text = RichText::new(format!("{} [{}]", t.name, t.priority));
                if let Some(mark) = self.diff_mark(&t.name) {
                    text = text.color(mark.color());
                }
                if let Some(s) = bad {
                    text = text.color(severity_color(ui, s));
                }
                if *self.selection == sel {
                    text = text.strong().underline();
                }
                let r = ui.add(
                    egui::Label::new(text)
                        .sense(egui::Sense::click())
                        .selectable(false),
                );
                if r.clicked() {
                    self.actions.push(Action::Select(sel));
                }
                r.on_hover_text(format!("to {}: {}", t.to, first_line(&t.code)));
                self.note(&n.state, ui);
                // Wires take the colour of their target (errors stay red),
                // so that crossing wires can be told apart.
                let target = self.index.get(t.to.as_str()).copied().unwrap_or(0);
                let color = match bad {
                    Some(Severity::Error) => Color32::from_rgb(230, 80, 80),
                    _ => WIRE_COLORS[target % WIRE_COLORS.len()],
                };
                PinInfo::circle().with_fill(color).with_wire_color(color)
            }
            None => {
                ui.weak("+ transition")
                    .on_hover_text("drag from here to a state to add a transition");
                self.note(&n.state, ui);
                PinInfo::square().with_fill(Color32::from_gray(120))
            }
        }
    }
}

impl SnarlViewer<StateNode> for Viewer<'_> {
    fn current_transform(
        &mut self,
        to_global: &mut egui::emath::TSTransform,
        _snarl: &mut Snarl<StateNode>,
    ) {
        if let Some(t) = self.fit.take() {
            *to_global = t;
        }
        self.seen = Some(*to_global);
    }

    fn title(&mut self, node: &StateNode) -> String {
        match self.is_meta(&node.state) {
            Some(_) => format!("⊞ {}", node.state),
            None => node.state.clone(),
        }
    }

    fn node_frame(
        &mut self,
        default: egui::Frame,
        node: NodeId,
        _inputs: &[InPin],
        _outputs: &[OutPin],
        snarl: &Snarl<StateNode>,
    ) -> egui::Frame {
        let Some(n) = snarl.get_node(node) else {
            return default;
        };
        let mut f = default;
        if self.is_meta(&n.state).is_some() {
            f.fill = if f.fill.r() < 128 {
                META_FILL_DARK
            } else {
                META_FILL_LIGHT
            };
        }
        if self.machine.initial == n.state {
            f.stroke = Stroke::new(2.0, INITIAL);
        }
        if let Some(mark) = self.diff_mark(&n.state) {
            // A tint as well as the outline: the selection's outline may
            // cover the latter.
            f.stroke = Stroke::new(3.0, mark.color());
            f.fill = f.fill.lerp_to_gamma(mark.color(), 0.25);
        }
        if self.active.as_deref() == Some(n.state.as_str()) {
            f.stroke = Stroke::new(3.0, ACTIVE);
        }
        if self.selection.has_state(&self.machine.name, &n.state) {
            f.stroke = Stroke::new(3.0, SELECTED);
        }
        f
    }

    fn show_header(
        &mut self,
        node: NodeId,
        _inputs: &[InPin],
        _outputs: &[OutPin],
        ui: &mut egui::Ui,
        snarl: &mut Snarl<StateNode>,
    ) {
        ui.style_mut().wrap_mode = Some(egui::TextWrapMode::Extend);
        let Some(n) = snarl.get_node(node).cloned() else {
            return;
        };
        let sel = self.state_sel(&n.state);
        if !self.detail {
            self.header_far(&n, &sel, ui);
            return;
        }
        // The breakpoint dot: red when set, a faint ring to set one.
        let on = self.breaks.contains(&n.state);
        let (mark, hover) = if on {
            (
                RichText::new("🔴").color(BREAKPOINT),
                "a breakpoint on entering this state: click to clear it",
            )
        } else {
            (
                RichText::new("○").weak(),
                "click to pause the selected robot on entering this state",
            )
        };
        let dot = ui
            .add(
                egui::Label::new(mark)
                    .sense(egui::Sense::click())
                    .selectable(false),
            )
            .on_hover_text(hover);
        if clicked_on(ui, &dot)
            && let Some(path) = super::state_path(self.project, &self.machine.name, &n.state)
        {
            self.actions.push(Action::ToggleBreakpoint(
                protocol::debug::BreakpointKind::State { path },
            ));
        }
        if self.machine.initial == n.state {
            ui.label(RichText::new("▶").color(INITIAL))
                .on_hover_text("the initial state");
        }
        let mut title = RichText::new(self.title(&n)).strong();
        if let Some(s) = worst(self.findings, &sel) {
            title = title.color(severity_color(ui, s));
        }
        let r = ui.add(
            egui::Label::new(title)
                .sense(egui::Sense::click())
                .selectable(false),
        );
        if r.clicked() {
            self.actions.push(Action::Select(sel));
        }
        // The badge's room is kept when the robot is elsewhere, so that a
        // node (and its pins) does not change width as the robot comes
        // and goes.
        if self.active.as_deref() == Some(n.state.as_str()) {
            ui.label(RichText::new("⏵ active").color(ACTIVE).small())
                .on_hover_text("the selected robot is in this state");
        } else if self.live {
            ui.label(
                RichText::new("⏵ active")
                    .color(Color32::TRANSPARENT)
                    .small(),
            );
        }
        // The node's own drag area lies over the title: look at the
        // pointer rather than at the label's response.
        if double_clicked_on(ui, &r)
            && let Some(sub) = self.is_meta(&n.state)
        {
            self.actions.push(Action::Descend(sub.to_owned()));
        }
        self.note(&n.state, ui);
    }

    fn inputs(&mut self, _node: &StateNode) -> usize {
        1
    }

    fn show_input(
        &mut self,
        pin: &InPin,
        ui: &mut egui::Ui,
        snarl: &mut Snarl<StateNode>,
    ) -> impl egui_snarl::ui::SnarlPin + 'static {
        ui.style_mut().wrap_mode = Some(egui::TextWrapMode::Extend);
        if self.detail {
            ui.weak("in");
        }
        let me = snarl
            .get_node(pin.id.node)
            .and_then(|n| self.index.get(n.state.as_str()).copied())
            .unwrap_or(0);
        PinInfo::circle().with_fill(WIRE_COLORS[me % WIRE_COLORS.len()])
    }

    fn outputs(&mut self, node: &StateNode) -> usize {
        self.outgoing(&node.state).len() + 1
    }

    fn show_output(
        &mut self,
        pin: &OutPin,
        ui: &mut egui::Ui,
        snarl: &mut Snarl<StateNode>,
    ) -> impl egui_snarl::ui::SnarlPin + 'static {
        ui.style_mut().wrap_mode = Some(egui::TextWrapMode::Extend);
        let Some(n) = snarl.get_node(pin.id.node).cloned() else {
            return PinInfo::circle();
        };
        let out = self.outgoing(&n.state);
        let row_start = ui.cursor().min;
        let output = pin.id.output;
        let state = n.state.clone();
        let pin_info = self.output_row(&n, &out, output, ui);
        let row = egui::Rect::from_min_max(row_start, ui.min_rect().max);
        self.rows.push((state, output, row));
        pin_info
    }

    fn has_body(&mut self, _node: &StateNode) -> bool {
        self.detail
    }

    fn show_body(
        &mut self,
        node: NodeId,
        _inputs: &[InPin],
        _outputs: &[OutPin],
        ui: &mut egui::Ui,
        snarl: &mut Snarl<StateNode>,
    ) {
        ui.style_mut().wrap_mode = Some(egui::TextWrapMode::Extend);
        let Some(n) = snarl.get_node(node).cloned() else {
            return;
        };
        let Some(s) = self.state(&n.state) else {
            return;
        };
        ui.vertical(|ui| match &s.machine {
            Some(sub) => {
                let r = ui.add(
                    egui::Label::new(RichText::new(format!("machine {sub}")).italics())
                        .sense(egui::Sense::click())
                        .selectable(false),
                );
                if double_clicked_on(ui, &r) {
                    self.actions.push(Action::Descend(sub.clone()));
                }
                r.on_hover_text("double-click to open");
            }
            None => {
                let code = s.code.as_deref().unwrap_or("");
                let calls = runtime::hfsm::validate::behavior_calls(code);
                if calls.is_empty() {
                    ui.weak(first_line(code));
                } else {
                    for (b, _, _) in calls.iter().take(3) {
                        ui.label(RichText::new(b).monospace())
                            .on_hover_text("the behavior this state selects");
                    }
                }
            }
        });
        self.note(&n.state, ui);
    }

    fn connect(&mut self, from: &OutPin, to: &InPin, snarl: &mut Snarl<StateNode>) {
        let (Some(src), Some(dst)) = (snarl.get_node(from.id.node), snarl.get_node(to.id.node))
        else {
            return;
        };
        let (src, dst) = (src.state.clone(), dst.state.clone());
        self.wire(&src, from.id.output, &dst);
    }

    // A transition always has a target: wires are only ever moved, never
    // dropped (delete transitions from their menu or the inspector).
    fn disconnect(&mut self, _from: &OutPin, _to: &InPin, _snarl: &mut Snarl<StateNode>) {}

    fn drop_outputs(&mut self, _pin: &OutPin, _snarl: &mut Snarl<StateNode>) {}

    fn drop_inputs(&mut self, _pin: &InPin, _snarl: &mut Snarl<StateNode>) {}

    fn has_graph_menu(&mut self, _pos: Pos2, _snarl: &mut Snarl<StateNode>) -> bool {
        true
    }

    fn show_graph_menu(&mut self, pos: Pos2, ui: &mut egui::Ui, _snarl: &mut Snarl<StateNode>) {
        let m = self.machine;
        let at = [f64::from(pos.x).round(), f64::from(pos.y).round()];
        ui.label(format!(
            "Machine {}{}",
            m.name,
            if self.root { " (root)" } else { "" }
        ));
        if ui.button("Add state here").clicked() {
            self.actions.push(Action::Edit(StudioCommand::AddState {
                machine: m.name.clone(),
                name: fresh_name(|n| m.state(n).is_some(), "State"),
                pos: at,
                meta: None,
            }));
            ui.close();
        }
        ui.menu_button("Add meta-state here", |ui| {
            for sub in self.machines.iter().filter(|x| **x != m.name) {
                if ui.button(sub).clicked() {
                    self.actions.push(Action::Edit(StudioCommand::AddState {
                        machine: m.name.clone(),
                        name: fresh_name(|n| m.state(n).is_some(), sub),
                        pos: at,
                        meta: Some(sub.clone()),
                    }));
                    ui.close();
                }
            }
        });
    }

    fn has_node_menu(&mut self, _node: &StateNode) -> bool {
        true
    }

    fn show_node_menu(
        &mut self,
        node: NodeId,
        _inputs: &[InPin],
        _outputs: &[OutPin],
        ui: &mut egui::Ui,
        snarl: &mut Snarl<StateNode>,
    ) {
        let Some(n) = snarl.get_node(node).cloned() else {
            return;
        };
        let m = self.machine;
        if let Some(path) = super::state_path(self.project, &m.name, &n.state) {
            let on = self.breaks.contains(&n.state);
            let text = if on {
                "Clear the breakpoint on entering"
            } else {
                "🔴 Break on entering"
            };
            if ui.button(text).clicked() {
                self.actions.push(Action::ToggleBreakpoint(
                    protocol::debug::BreakpointKind::State { path },
                ));
                ui.close();
            }
        }
        if m.initial != n.state && ui.button("Make initial").clicked() {
            self.actions.push(Action::Edit(StudioCommand::SetInitial {
                machine: m.name.clone(),
                state: n.state.clone(),
            }));
            ui.close();
        }
        if let Some(sub) = self.is_meta(&n.state)
            && ui.button(format!("Open machine {sub}")).clicked()
        {
            self.actions.push(Action::Descend(sub.to_owned()));
            ui.close();
        }
        ui.menu_button("Add transition to", |ui| {
            for s in &m.states {
                if ui.button(&s.name).clicked() {
                    self.actions
                        .push(Action::Edit(StudioCommand::AddTransition {
                            machine: m.name.clone(),
                            name: fresh_name(
                                |x| m.transitions.iter().any(|t| t.name == x),
                                &format!("To{}", s.name.replace(' ', "")),
                            ),
                            from: n.state.clone(),
                            to: s.name.clone(),
                        }));
                    ui.close();
                }
            }
        });
        let out = self.outgoing(&n.state);
        if !out.is_empty() {
            ui.menu_button("Delete transition", |ui| {
                for t in &out {
                    if ui.button(&t.name).clicked() {
                        self.actions
                            .push(Action::Edit(StudioCommand::DeleteTransition {
                                machine: m.name.clone(),
                                name: t.name.clone(),
                            }));
                        ui.close();
                    }
                }
            });
        }
        if ui.button("Delete state").clicked() {
            self.actions.push(Action::Edit(StudioCommand::DeleteState {
                machine: m.name.clone(),
                name: n.state.clone(),
            }));
            ui.close();
        }
    }
}

/// A click on `r` even where the node's drag area lies over it.
fn clicked_on(ui: &egui::Ui, r: &egui::Response) -> bool {
    r.clicked()
        || (r.contains_pointer()
            && ui.input(|i| i.pointer.button_clicked(egui::PointerButton::Primary)))
}

fn double_clicked_on(ui: &egui::Ui, r: &egui::Response) -> bool {
    r.contains_pointer()
        && ui.input(|i| {
            i.pointer
                .button_double_clicked(egui::PointerButton::Primary)
        })
}

fn first_line(code: &str) -> String {
    let l = code
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty())
        .unwrap_or("");
    if l.chars().count() > 40 {
        format!("{}…", l.chars().take(39).collect::<String>())
    } else {
        l.to_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use runtime::hfsm::Project;

    #[test]
    fn the_snarl_has_a_node_per_state_and_a_wire_per_transition_in_priority_order() {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../projects/attacker.hfsm.json");
        let p = Project::load(&path).unwrap();
        for m in &p.machines {
            let snarl = build(m);
            assert_eq!(snarl.nodes().count(), m.states.len(), "{}", m.name);
            let wires: Vec<_> = snarl.wires().collect();
            assert_eq!(wires.len(), m.transitions.len(), "{}", m.name);
            for (out, inp) in wires {
                let from = &snarl[out.node].state;
                let to = &snarl[inp.node].state;
                let t = m.transitions_from(from)[out.output];
                assert_eq!((&t.from, &t.to), (from, to));
            }
        }
    }

    #[test]
    fn the_active_state_of_each_machine_comes_from_the_robots_path() {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../projects/attacker.hfsm.json");
        let p = Project::load(&path).unwrap();
        let at = "Attacker/Score/Align";
        assert_eq!(active_state(&p, at, "Attacker").as_deref(), Some("Score"));
        assert_eq!(active_state(&p, at, "Score").as_deref(), Some("Align"));
        assert_eq!(active_state(&p, "Attacker/FaceBall", "Score"), None);
        // Another project's path, or a stale one, highlights nothing.
        assert_eq!(active_state(&p, "Goalie/Play", "Attacker"), None);
        assert_eq!(active_state(&p, "Attacker/Gone/Align", "Score"), None);
    }
}
