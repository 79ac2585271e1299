//! A harness's stderr: what a cycle printed, its script events and its
//! errors (the same error once until another comes), and a body's
//! condition when it changes.

use crate::cycle::CycleRecord;

/// Echoes cycles to stderr, remembering what it said last.
#[derive(Debug, Default)]
pub struct Echo {
    last_error: Option<String>,
    last_halted: Option<String>,
}

impl Echo {
    pub fn record(&mut self, record: &CycleRecord) {
        let t = record.t_ms as f64 / 1000.0;
        for line in &record.log {
            eprintln!("[{t:8.1}s {}] {line}", record.behavior);
        }
        for ev in &record.script_events {
            eprintln!("[{t:8.1}s] {}", ev.text());
        }
        for e in &record.errors {
            let text = e.to_string();
            if self.last_error.as_deref() != Some(&text) {
                eprintln!("[{t:8.1}s {}] script error: {text}", record.behavior);
                self.last_error = Some(text);
            }
        }
        if let Some(line) = halted_change(&mut self.last_halted, record) {
            eprintln!("[{t:8.1}s] {line}");
        }
    }
}

/// The line to say when the body's halt changes with `record` (`last`
/// is what was said before, and becomes the new state).
pub fn halted_change(last: &mut Option<String>, record: &CycleRecord) -> Option<String> {
    let now = record.body.as_ref().and_then(|b| b.halted.clone());
    if now == *last {
        return None;
    }
    let line = match &now {
        Some(why) => format!("body halted, commanding zero walk: {why}"),
        None => "body inputs fresh again: walking as the behaviors say".to_owned(),
    };
    *last = now;
    Some(line)
}
