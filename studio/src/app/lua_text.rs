//! Lua syntax colouring for the code editors: a small tokenizer (keywords,
//! strings, long strings, comments, numbers, `chaos`/`fuzzy` calls) turned
//! into an egui layout job; an error line is underlined in red.

use egui::text::{LayoutJob, TextFormat};
use egui::{Color32, FontId, Stroke};

const KEYWORDS: [&str; 22] = [
    "and", "break", "do", "else", "elseif", "end", "false", "for", "function", "goto", "if", "in",
    "local", "nil", "not", "or", "repeat", "return", "then", "true", "until", "while",
];

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Token {
    Keyword,
    Str,
    Comment,
    Number,
    Library,
    Text,
}

/// Byte ranges of tokens covering `src`.
pub fn tokens(src: &str) -> Vec<(usize, usize, Token)> {
    let b = src.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    let long_end = |from: usize, level: usize| -> usize {
        let close = format!("]{}]", "=".repeat(level));
        src[from..]
            .find(&close)
            .map_or(src.len(), |k| from + k + close.len())
    };
    let long_level = |at: usize| -> Option<usize> {
        // at points to '['
        let mut j = at + 1;
        while j < b.len() && b[j] == b'=' {
            j += 1;
        }
        (j < b.len() && b[j] == b'[').then_some(j - at - 1)
    };
    while i < b.len() {
        let c = b[i];
        let start = i;
        let kind = if c == b'-' && b.get(i + 1) == Some(&b'-') {
            if b.get(i + 2) == Some(&b'[')
                && let Some(level) = long_level(i + 2)
            {
                i = long_end(i + 4 + level, level);
            } else {
                i = src[i..].find('\n').map_or(b.len(), |k| i + k);
            }
            Token::Comment
        } else if c == b'"' || c == b'\'' {
            i += 1;
            while i < b.len() && b[i] != c && b[i] != b'\n' {
                if b[i] == b'\\' {
                    i += 1;
                }
                i += 1;
            }
            i = (i + 1).min(b.len());
            Token::Str
        } else if c == b'['
            && let Some(level) = long_level(i)
        {
            i = long_end(i + 2 + level, level);
            Token::Str
        } else if c.is_ascii_digit() {
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'.') {
                i += 1;
            }
            Token::Number
        } else if c.is_ascii_alphabetic() || c == b'_' {
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            let word = &src[start..i];
            if KEYWORDS.contains(&word) {
                Token::Keyword
            } else if word == "chaos"
                || word == "fuzzy"
                || word
                    .chars()
                    .all(|c| c.is_ascii_uppercase() || c == '_' || c.is_ascii_digit())
                    && word.len() > 1
            {
                Token::Library
            } else {
                Token::Text
            }
        } else {
            // Multi-byte characters advance by their UTF-8 length.
            i += src[i..].chars().next().map_or(1, char::len_utf8);
            Token::Text
        };
        out.push((start, i.min(src.len()), kind));
    }
    out
}

fn color(t: Token, dark: bool) -> Color32 {
    match (t, dark) {
        (Token::Keyword, true) => Color32::from_rgb(198, 120, 221),
        (Token::Keyword, false) => Color32::from_rgb(140, 40, 160),
        (Token::Str, true) => Color32::from_rgb(152, 195, 121),
        (Token::Str, false) => Color32::from_rgb(40, 120, 40),
        (Token::Comment, _) => Color32::from_rgb(128, 128, 128),
        (Token::Number, true) => Color32::from_rgb(209, 154, 102),
        (Token::Number, false) => Color32::from_rgb(160, 90, 20),
        (Token::Library, true) => Color32::from_rgb(97, 175, 239),
        (Token::Library, false) => Color32::from_rgb(20, 90, 180),
        (Token::Text, true) => Color32::from_rgb(220, 220, 220),
        (Token::Text, false) => Color32::from_rgb(30, 30, 30),
    }
}

/// The background of the line a paused script is about to run.
pub const PAUSED_LINE: Color32 = Color32::from_rgba_premultiplied(120, 90, 0, 90);
/// A line breakpoint's dot in the gutter.
pub const BREAKPOINT: Color32 = Color32::from_rgb(225, 50, 50);

/// A coloured layout of `src`; `error_line` (1-based) is underlined,
/// `paused_line` has the paused background.
pub fn layout(
    src: &str,
    dark: bool,
    error_line: Option<u32>,
    paused_line: Option<u32>,
    wrap_width: f32,
) -> LayoutJob {
    let mut job = LayoutJob::default();
    job.wrap.max_width = wrap_width;
    let font = FontId::monospace(13.0);
    let line_of = |byte: usize| src[..byte].matches('\n').count() as u32 + 1;
    for (s, e, t) in tokens(src) {
        let mut fmt = TextFormat {
            font_id: font.clone(),
            color: color(t, dark),
            ..TextFormat::default()
        };
        if error_line.is_some_and(|l| l == line_of(s)) && !src[s..e].trim().is_empty() {
            fmt.underline = Stroke::new(1.5, Color32::from_rgb(230, 60, 60));
        }
        if paused_line.is_some_and(|l| l == line_of(s)) {
            fmt.background = PAUSED_LINE;
        }
        job.append(&src[s..e], 0.0, fmt);
    }
    job
}

/// Char index of the start of 1-based `line`.
pub fn line_start(text: &str, line: u32) -> usize {
    let mut chars = 0;
    for (i, l) in text.split('\n').enumerate() {
        if i + 1 >= line as usize {
            return chars;
        }
        chars += l.chars().count() + 1;
    }
    text.chars().count()
}

/// The character index of `line`:`column` (1-based) in `text`, the column
/// kept within the line.
pub fn line_column(text: &str, line: u32, column: u32) -> usize {
    let start = line_start(text, line);
    let len = text
        .split('\n')
        .nth(line.saturating_sub(1) as usize)
        .map_or(0, |l| l.chars().count());
    start + (column.saturating_sub(1) as usize).min(len)
}

/// What a code area is asked to do this frame besides editing.
#[derive(Debug, Default)]
pub struct CodeRequest {
    /// Insert this text at the cursor (from a completion list).
    pub insert: Option<String>,
    /// Put the cursor at this line and column (1-based, characters).
    pub goto_line: Option<(u32, u32)>,
}

/// The debugger's marks in a code area (1-based lines of its text).
#[derive(Debug, Default, Clone, PartialEq, Eq)]
pub struct LineMarks {
    /// Lines with a breakpoint (a red dot in the gutter).
    pub breakpoints: Vec<u32>,
    /// The line the paused script is about to run.
    pub paused: Option<u32>,
    /// Whether clicking the gutter sets a breakpoint (false: it cannot be
    /// mapped to a line the robot runs, said in the hover text).
    pub clickable: bool,
}

/// What happened in a code area this frame.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct CodeOutcome {
    pub changed: bool,
    /// The gutter was clicked at this line: toggle its breakpoint.
    pub toggle: Option<u32>,
}

/// A Lua code area: line numbers (the lines in `bad_lines` in the error
/// colour; a red dot at a breakpoint, ▶ at the paused line, which is
/// also shaded), syntax colouring, `error_line` underlined, labelled by
/// `label`. Clicking a line number toggles its breakpoint.
#[allow(clippy::too_many_arguments)] // a code area's whole context
pub fn code_area(
    ui: &mut egui::Ui,
    id: egui::Id,
    text: &mut String,
    bad_lines: &[u32],
    label: egui::Id,
    max_height: f32,
    request: CodeRequest,
    marks: &LineMarks,
) -> CodeOutcome {
    use egui::text::{CCursor, CCursorRange};
    let mut changed = false;
    let place = |ui: &egui::Ui, at: usize| {
        let mut state = egui::TextEdit::load_state(ui.ctx(), id).unwrap_or_default();
        state
            .cursor
            .set_char_range(Some(CCursorRange::one(CCursor::new(at))));
        state.store(ui.ctx(), id);
        ui.memory_mut(|m| m.request_focus(id));
    };
    if let Some(ins) = request.insert {
        let state = egui::TextEdit::load_state(ui.ctx(), id).unwrap_or_default();
        let n = text.chars().count();
        let at = state
            .cursor
            .char_range()
            .map_or(n, |r| r.primary.index.0.min(n));
        let byte = text.char_indices().nth(at).map_or(text.len(), |(b, _)| b);
        text.insert_str(byte, &ins);
        place(ui, at + ins.chars().count());
        changed = true;
    }
    if let Some((line, column)) = request.goto_line {
        place(ui, line_column(text, line, column));
    }
    let error_line = bad_lines.first().copied();
    let dark = ui.visuals().dark_mode;
    let lines = text.split('\n').count().max(1);
    let mut gutter = LayoutJob::default();
    for n in 1..=lines {
        let line = n as u32;
        let color = if bad_lines.contains(&line) {
            ui.visuals().error_fg_color
        } else {
            ui.visuals().weak_text_color()
        };
        let (mark, mark_color) = if marks.paused == Some(line) {
            ("▶", super::robots::AMBER)
        } else if marks.breakpoints.contains(&line) {
            ("●", BREAKPOINT)
        } else {
            (" ", color)
        };
        gutter.append(
            mark,
            0.0,
            TextFormat::simple(FontId::monospace(13.0), mark_color),
        );
        gutter.append(
            &format!("{n:>3}{}", if n < lines { "\n" } else { "" }),
            0.0,
            TextFormat::simple(FontId::monospace(13.0), color),
        );
    }
    let mut toggle = None;
    let paused_line = marks.paused;
    egui::ScrollArea::vertical()
        .id_salt((id, "scroll"))
        .max_height(max_height)
        .show(ui, |ui| {
            ui.horizontal_top(|ui| {
                let g = ui
                    .add(
                        egui::Label::new(gutter)
                            .selectable(false)
                            .sense(egui::Sense::click()),
                    )
                    .on_hover_text(if marks.clickable {
                        "click a line number to set or clear a breakpoint there"
                    } else {
                        "breakpoints: fix the project's errors first (its lines on the robot are not known)"
                    });
                if g.clicked()
                    && marks.clickable
                    && let Some(pos) = g.interact_pointer_pos()
                {
                    let row = g.rect.height() / lines as f32;
                    let at = ((pos.y - g.rect.top()) / row).floor() as u32 + 1;
                    toggle = Some(at.clamp(1, lines as u32));
                }
                let mut layouter = |ui: &egui::Ui, buf: &dyn egui::TextBuffer, wrap: f32| {
                    let job = layout(buf.as_str(), dark, error_line, paused_line, wrap);
                    ui.fonts_mut(|f| f.layout_job(job))
                };
                let r = ui
                    .add(
                        egui::TextEdit::multiline(text)
                            .id(id)
                            .code_editor()
                            .desired_rows(6)
                            .desired_width(f32::INFINITY)
                            .lock_focus(true)
                            .layouter(&mut layouter),
                    )
                    .labelled_by(label);
                changed |= r.changed();
            });
        });
    CodeOutcome { changed, toggle }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_starts_count_characters() {
        let t = "ab\nçd\n\nx";
        assert_eq!(line_start(t, 1), 0);
        assert_eq!(line_start(t, 2), 3);
        assert_eq!(line_start(t, 3), 6);
        assert_eq!(line_start(t, 4), 7);
        assert_eq!(line_start(t, 9), 8);
        assert_eq!(line_column(t, 2, 2), 4, "after the ç");
        assert_eq!(line_column(t, 2, 99), 5, "kept within the line");
        assert_eq!(line_column(t, 1, 0), 0);
    }

    #[test]
    fn tokens_cover_the_source_and_classify() {
        let src = "local x = \"a\" -- note\nif x then chaos.setVrot(10) end\n--[[ long\n]] s = [==[ y ]==] BALL";
        let t = tokens(src);
        let joined: String = t.iter().map(|&(s, e, _)| &src[s..e]).collect();
        assert_eq!(joined, src, "no byte lost or repeated");
        let kind = |text: &str| t.iter().find(|&&(s, e, _)| &src[s..e] == text).map(|x| x.2);
        assert_eq!(kind("local"), Some(Token::Keyword));
        assert_eq!(kind("\"a\""), Some(Token::Str));
        assert_eq!(kind("-- note"), Some(Token::Comment));
        assert_eq!(kind("chaos"), Some(Token::Library));
        assert_eq!(kind("10"), Some(Token::Number));
        assert_eq!(kind("--[[ long\n]]"), Some(Token::Comment));
        assert_eq!(kind("[==[ y ]==]"), Some(Token::Str));
        assert_eq!(kind("BALL"), Some(Token::Library));
    }
}
