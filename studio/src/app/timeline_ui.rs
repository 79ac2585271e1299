//! The timelines panel of the monitor: for every robot, lanes over time
//! (HFSM levels, behavior, role, booking) with the marks above them
//! (transitions, script errors, breakpoint hits, goals, kick-offs, two
//! attackers, booking overlaps, bookmarks) and the cursor. Live it shows
//! the last minute; in a replay the whole recording, and a click moves the
//! replay there.

use egui::{Color32, FontId, Pos2, Rect, Sense, Stroke, StrokeKind, pos2, vec2};

use crate::marks::Mark;
use crate::timeline::{Lane, at};

/// One robot's rows.
pub struct RobotRows<'a> {
    pub label: &'a str,
    pub robot: u32,
    pub lanes: &'a [Lane],
}

/// What the panel shows: the robots, the marks (time, robot, kind; a
/// bookmark's robot is `u32::MAX`: all of them), the time range and the
/// cursor.
pub struct TimelineView<'a> {
    pub robots: Vec<RobotRows<'a>>,
    pub marks: &'a [(u64, u32, Mark)],
    pub from_ms: u64,
    pub to_ms: u64,
    pub cursor_ms: Option<u64>,
}

const ROW: f32 = 15.0;
const MARKS_ROW: f32 = 9.0;
const LABELS: f32 = 150.0;

/// A colour for a value, the same every time.
fn color_of(value: &str, dark: bool) -> Color32 {
    let mut h: u32 = 2_166_136_261;
    for b in value.bytes() {
        h = (h ^ u32::from(b)).wrapping_mul(16_777_619);
    }
    let hue = (h % 360) as f32 / 360.0;
    let (s, v) = if dark { (0.4, 0.8) } else { (0.3, 0.95) };
    egui::ecolor::Hsva::new(hue, s, v, 1.0).into()
}

fn mark_color(m: Mark) -> Color32 {
    match m {
        Mark::ScriptError => Color32::from_rgb(230, 60, 60),
        Mark::Transition => Color32::from_gray(150),
        Mark::Breakpoint => super::robots::AMBER,
        Mark::Goal => Color32::from_rgb(80, 200, 110),
        Mark::KickOff => Color32::from_rgb(90, 160, 240),
        Mark::TwoAttackers => Color32::from_rgb(230, 120, 40),
        Mark::BookingOverlap => Color32::from_rgb(200, 90, 200),
        Mark::Bookmark => Color32::from_rgb(250, 220, 60),
        Mark::Divergence => Color32::from_rgb(255, 0, 140),
    }
}

/// How times map to x on the plot area.
struct Scale {
    plot: Rect,
    from_ms: u64,
    span: f32,
}

impl Scale {
    fn x(&self, t: u64) -> f32 {
        self.plot.left() + (t.saturating_sub(self.from_ms)) as f32 / self.span * self.plot.width()
    }

    fn t(&self, x: f32) -> u64 {
        self.from_ms
            + (((x - self.plot.left()) / self.plot.width()).clamp(0.0, 1.0) * self.span) as u64
    }

    fn seconds(&self, t: u64) -> f64 {
        t.saturating_sub(self.from_ms) as f64 / 1000.0
    }
}

/// Draw the timelines; the time clicked, if any.
pub fn show(ui: &mut egui::Ui, view: &TimelineView<'_>) -> Option<u64> {
    if view.robots.is_empty() || view.to_ms <= view.from_ms {
        ui.weak("Timelines: no telemetry yet.");
        return None;
    }
    let rows: f32 = view
        .robots
        .iter()
        .map(|r| MARKS_ROW + ROW * r.lanes.len() as f32 + 4.0)
        .sum();
    let width = ui.available_width().max(LABELS + 100.0);
    let (rect, response) = ui.allocate_exact_size(vec2(width, rows), Sense::click());
    response.widget_info(|| egui::WidgetInfo::labeled(egui::WidgetType::Other, true, "Timelines"));
    let painter = ui.painter_at(rect);
    let scale = Scale {
        plot: Rect::from_min_max(pos2(rect.left() + LABELS, rect.top()), rect.max),
        from_ms: view.from_ms,
        span: (view.to_ms - view.from_ms) as f32,
    };
    let text = ui.visuals().text_color();
    let font = FontId::proportional(11.0);
    let pointer = response.hover_pos();
    let mut hover: Option<String> = None;
    let mut y = rect.top();
    for r in &view.robots {
        painter.text(
            pos2(rect.left() + 2.0, y),
            egui::Align2::LEFT_TOP,
            r.label,
            font.clone(),
            text,
        );
        hover = draw_marks(&painter, &scale, view, r.robot, y, pointer).or(hover);
        y += MARKS_ROW;
        for lane in r.lanes {
            hover = draw_lane(ui, &painter, &scale, view, lane, y, pointer).or(hover);
            y += ROW;
        }
        y += 4.0;
    }
    if let Some(c) = view.cursor_ms {
        let x = scale.x(c);
        painter.line_segment(
            [Pos2::new(x, rect.top()), Pos2::new(x, rect.bottom())],
            Stroke::new(1.5, super::robots::AMBER),
        );
    }
    let weak = ui.visuals().weak_text_color();
    painter.rect_stroke(scale.plot, 0.0, Stroke::new(1.0, weak), StrokeKind::Inside);
    if let Some(h) = hover {
        response.clone().on_hover_text(h);
    }
    if response.clicked()
        && let Some(p) = response.interact_pointer_pos()
        && p.x >= scale.plot.left()
    {
        return Some(scale.t(p.x));
    }
    None
}

/// A robot's marks on the row at `y`; what the pointer is over.
fn draw_marks(
    painter: &egui::Painter,
    scale: &Scale,
    view: &TimelineView<'_>,
    robot: u32,
    y: f32,
    pointer: Option<Pos2>,
) -> Option<String> {
    let mut hover = None;
    for &(t, who, kind) in view.marks {
        if (who != robot && who != u32::MAX) || t < view.from_ms || t > view.to_ms {
            continue;
        }
        let x = scale.x(t);
        painter.line_segment(
            [pos2(x, y + 1.0), pos2(x, y + MARKS_ROW - 1.0)],
            Stroke::new(2.0, mark_color(kind)),
        );
        if let Some(p) = pointer
            && (p.x - x).abs() < 3.0
            && (y..y + MARKS_ROW).contains(&p.y)
        {
            hover = Some(format!("{} at {:.1} s", kind.name(), scale.seconds(t)));
        }
    }
    hover
}

/// One lane at `y`: its name and segments; what the pointer is over.
fn draw_lane(
    ui: &egui::Ui,
    painter: &egui::Painter,
    scale: &Scale,
    view: &TimelineView<'_>,
    lane: &Lane,
    y: f32,
    pointer: Option<Pos2>,
) -> Option<String> {
    let dark = ui.visuals().dark_mode;
    // Dark text on the light fills, in both themes.
    let text = Color32::from_gray(25);
    let font = FontId::proportional(11.0);
    painter.text(
        pos2(scale.plot.left() - LABELS + 12.0, y + 1.0),
        egui::Align2::LEFT_TOP,
        &lane.name,
        font.clone(),
        ui.visuals().weak_text_color(),
    );
    for s in &lane.segments {
        if s.to_ms < view.from_ms || s.from_ms > view.to_ms {
            continue;
        }
        let left = scale.x(s.from_ms.max(view.from_ms));
        let right = scale.x(s.to_ms.min(view.to_ms)).max(left + 1.0);
        let seg = Rect::from_min_max(pos2(left, y + 1.0), pos2(right, y + ROW - 1.0));
        painter.rect_filled(seg, 2.0, color_of(&s.value, dark));
        let galley = painter.layout_no_wrap(s.value.clone(), font.clone(), text);
        if galley.size().x + 4.0 < seg.width() {
            painter.galley(seg.left_top() + vec2(2.0, 1.0), galley, text);
        }
    }
    let p = pointer.filter(|p| (y..y + ROW).contains(&p.y) && p.x >= scale.plot.left())?;
    let s = at(lane, scale.t(p.x))?;
    Some(format!(
        "{}: {} ({:.1}–{:.1} s)",
        lane.name,
        s.value,
        scale.seconds(s.from_ms),
        scale.seconds(s.to_ms)
    ))
}
