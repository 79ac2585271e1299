//! One robot process: its controller with the links around it — the
//! studio link, the `GameController` receiver, the team socket — and one
//! [`Robot::tick`] that every harness runs (the single simulated robot,
//! every robot of a match, the robots embedded in the studio; a real
//! robot would run the same against its own body).
//!
//! A tick, at a cycle boundary:
//! 1. the studios' commands (push, run, stop) are carried out;
//! 2. the `GameController`'s newest packet sets the referee (while packets
//!    arrive) and the team's message budget;
//! 3. team messages in (optionally losing a share of them, seeded);
//! 4. the control cycle against the body;
//! 5. the `RGrt` status to the `GameController` (once a second);
//! 6. the team message out;
//! 7. the debugger sees the cycle's record: a breakpoint hit or the end
//!    of a step pauses the robot, which then holds its body still (zero
//!    walk, no kick) and runs no cycle until a studio says continue or
//!    step (see [`crate::debug`]);
//! 8. telemetry (with the simulator's truth, rounded, when there is one)
//!    and log lines to the studios — the same error every cycle at most
//!    once a second.

use protocol::robot_to_studio::{LogLevel, Rejection};
use protocol::telemetry::TelemetryFrame;

use crate::body::{Actuation, Body};
use crate::cycle::{Controller, CycleRecord};
use crate::debug::{Answer, Debugger};
use crate::gamecontroller::{GcReceiver, ReturnData};
use crate::link::{CommandKind, RobotLink, Ticket};
use crate::lua::line_debug::Resume;
use crate::objects::ObjectId;
use crate::rng::Rng;
use crate::tcm::TcmConfig;
use crate::tcm::udp::TeamSocket;

/// The simulator's ground truth of a cycle: robot x, y (mm), θ (degrees),
/// ball x, y (mm).
pub type GroundTruth = [f64; 5];

/// Team messages lost on the way, to try the team logic on a bad network.
struct Loss {
    share: f64,
    rng: Rng,
}

/// A robot: a controller and its links.
pub struct Robot {
    controller: Controller,
    link: Option<RobotLink>,
    gc: Option<GcReceiver>,
    team: Option<TeamSocket>,
    loss: Option<Loss>,
    /// The error line last sent to the studios, and when (robot ms).
    last_logged_error: Option<(String, u64)>,
    /// The body's halt the studios were last told of.
    last_halted: Option<String>,
    /// `tick` serves the studios' commands first (a harness whose world
    /// steps with several robots serves them between steps instead, so
    /// that a pause never lands in the middle of a step).
    commands_in_tick: bool,
    debugger: Debugger,
    /// A step command answered once its cycles have run.
    owed_step: Option<Ticket>,
    /// The last telemetry frame (the debugger answers from it; a paused
    /// robot sends it again).
    last_frame: Option<TelemetryFrame>,
    /// What a paused robot commands: no walk, no kick, the head where it was.
    hold: Actuation,
    /// Where the head was after the last cycle, rad.
    hold_head_pan: f64,
    /// The first persistent global the next frame carries.
    globals_cursor: usize,
    /// The harness records this robot's cycles (their tapes come with
    /// the records `tick` returns).
    recording: bool,
    /// Studio commands carried out that change what the robot does
    /// (pushes, runs, stops): inputs from outside the run.
    outside_commands: u64,
    /// Team messages heard over a real network.
    udp_team_messages: u64,
    /// Pushes handed to the scripts' thread, by their number: the ticket
    /// to answer and the script's source (for the column of a syntax
    /// error).
    pushes: Vec<(u64, Ticket, String)>,
    next_push: u64,
    /// Commands that came after a push still being put in place: carried
    /// out in their order once it is (a run of what was just pushed finds
    /// it).
    deferred: std::collections::VecDeque<crate::link::Command>,
}

/// Persistent globals per telemetry frame (all of them come by within
/// `count / GLOBALS_PER_FRAME` frames).
const GLOBALS_PER_FRAME: usize = 8;

impl Robot {
    pub fn new(controller: Controller) -> Self {
        Self {
            controller,
            link: None,
            gc: None,
            team: None,
            loss: None,
            last_logged_error: None,
            last_halted: None,
            commands_in_tick: true,
            debugger: Debugger::default(),
            owed_step: None,
            last_frame: None,
            hold: Actuation::default(),
            hold_head_pan: 0.0,
            globals_cursor: 0,
            recording: false,
            outside_commands: 0,
            udp_team_messages: 0,
            pushes: Vec::new(),
            next_push: 1,
            deferred: std::collections::VecDeque::new(),
        }
    }

    /// Why this robot's cycles were not a function of the run's inputs
    /// alone, if they were not: it ran in real time, the stuck guard
    /// stopped its scripts, or something from outside the process
    /// changed it (a studio's commands, a `GameController` or teammates
    /// over the network). Empty: what it did follows from the inputs.
    pub fn unreproducible(&self) -> Vec<String> {
        let mut why = Vec::new();
        let watchdog = self.controller.watchdog();
        if watchdog.pacing() == crate::lua::limits::Pacing::RealTime {
            why.push("it ran in real time (Lua's share of a cycle is wall time)".to_owned());
        }
        for s in watchdog.stuck_reports() {
            let at = match s.line {
                Some(l) => format!("{}.lua:{l}", s.script),
                None => format!("{}.lua", s.script),
            };
            why.push(format!(
                "{at} was stuck at {:.1} s (over {} ms of CPU in one cycle): {}",
                s.t_ms as f64 / 1000.0,
                s.used_ms,
                s.outcome
            ));
        }
        let more = watchdog
            .stats
            .stuck
            .saturating_sub(watchdog.stuck_reports().len() as u64);
        if more > 0 {
            why.push(format!("{more} more stuck cycles"));
        }
        if self.outside_commands > 0 {
            why.push(format!(
                "{} command(s) from a studio changed it",
                self.outside_commands
            ));
        }
        if let Some(gc) = &self.gc
            && gc.is_udp()
            && gc.stats.received > 0
        {
            why.push(format!(
                "it heard {} GameController packet(s) over the network",
                gc.stats.received
            ));
        }
        if self.udp_team_messages > 0 {
            why.push(format!(
                "it heard {} team message(s) over the network",
                self.udp_team_messages
            ));
        }
        why
    }

    /// The harness records this robot: every record `tick` returns
    /// carries its cycle's tape.
    pub fn set_recording(&mut self, on: bool) {
        self.recording = on;
    }

    /// Whether the debugger holds the robot (it runs no cycle).
    pub fn is_paused(&self) -> bool {
        self.debugger.is_paused()
    }

    pub fn debugger(&self) -> &Debugger {
        &self.debugger
    }

    /// A debugger command given on the robot itself (no studio): the
    /// state after it, or why not. A step starts here and runs with the
    /// following ticks.
    pub fn debug(
        &mut self,
        command: protocol::debug::DebugCommand,
    ) -> Result<protocol::debug::DebugState, String> {
        if let protocol::debug::DebugCommand::Eval { expr } = command {
            let value = eval_once(&mut self.controller, expr).map_err(|r| r.message)?;
            let mut state = self.debugger.state(self.last_frame.as_ref());
            state.eval = Some(value);
            return Ok(state);
        }
        self.debugger.command(command)?;
        self.sync_debugger();
        Ok(self.debugger.state(self.last_frame.as_ref()))
    }

    /// Give the controller what the debugger needs evaluated and where
    /// the scripts are to pause.
    fn sync_debugger(&mut self) {
        self.controller.set_expressions(self.debugger.expressions());
        self.controller
            .set_line_breakpoints(self.debugger.line_breaks());
    }

    /// While paused: carry out the studios' commands and keep the body
    /// still; the last frame goes out again, marked paused. Returns
    /// whether the robot is still paused.
    pub fn hold(&mut self, body: &mut dyn Body) -> bool {
        self.serve_commands();
        self.hold_still(body)
    }

    /// While paused: keep the body still and send the last frame again.
    fn hold_still(&mut self, body: &mut dyn Body) -> bool {
        if !self.is_paused() {
            return false;
        }
        if !self.pushes.is_empty() {
            // No cycle carries them while the robot is held.
            self.controller.apply_pushes_now();
            self.answer_pushes();
        }
        body.actuate(&self.hold);
        if let (Some(link), Some(frame)) = (&self.link, &self.last_frame) {
            let mut f = frame.clone();
            f.paused = self.debugger.pause_detail().map(str::to_owned);
            link.publish(f);
        }
        true
    }

    /// Whether `tick` serves the studios' commands first (the default).
    /// A harness that steps a world with several robots turns it off and
    /// calls [`Robot::serve_commands`] between its steps: a pause that came
    /// while a step ran then waits for its end, and the whole step, the
    /// world with it, is either done or not begun.
    pub fn set_commands_in_tick(&mut self, on: bool) {
        self.commands_in_tick = on;
    }

    /// Serve studios through `link`.
    pub fn set_link(&mut self, link: RobotLink) {
        self.link = Some(link);
    }

    /// Listen to the `GameController` through `gc`.
    pub fn set_gamecontroller(&mut self, gc: GcReceiver) {
        self.gc = Some(gc);
    }

    /// Talk to teammates over `socket`.
    pub fn set_team(&mut self, config: TcmConfig, socket: TeamSocket) {
        self.controller.enable_team(config);
        self.team = Some(socket);
    }

    /// Lose this share (0..1) of the incoming team messages, drawn from
    /// `rng`.
    pub fn set_team_loss(&mut self, share: f64, rng: Rng) {
        self.loss = (share > 0.0).then_some(Loss { share, rng });
    }

    pub fn controller(&self) -> &Controller {
        &self.controller
    }

    pub fn controller_mut(&mut self) -> &mut Controller {
        &mut self.controller
    }

    pub fn link(&self) -> Option<&RobotLink> {
        self.link.as_ref()
    }

    pub fn gamecontroller(&self) -> Option<&GcReceiver> {
        self.gc.as_ref()
    }

    pub fn team_socket(&self) -> Option<&TeamSocket> {
        self.team.as_ref()
    }

    pub fn team_socket_mut(&mut self) -> Option<&mut TeamSocket> {
        self.team.as_mut()
    }

    /// Between cycles in real time: wait until `deadline`, carrying out
    /// the studios' commands as they arrive (every 2 ms while linked).
    pub fn idle_until(&mut self, deadline: std::time::Instant) {
        loop {
            self.serve_commands();
            let Some(left) = deadline.checked_duration_since(std::time::Instant::now()) else {
                return;
            };
            let nap = if self.link.is_some() {
                left.min(std::time::Duration::from_millis(2))
            } else {
                left
            };
            std::thread::sleep(nap);
        }
    }

    /// Carry out the studios' commands (at a cycle boundary; also called
    /// between cycles by a robot that waits for its next period).
    pub fn serve_commands(&mut self) {
        self.answer_pushes();
        let Some(link) = &mut self.link else { return };
        let mut commands = Vec::new();
        while let Some(cmd) = link.try_command() {
            commands.push(cmd);
        }
        for cmd in commands {
            match cmd.kind {
                CommandKind::Debug(command) => self.serve_debug(cmd.ticket, command),
                kind => {
                    self.outside_commands += 1;
                    let cmd = crate::link::Command {
                        ticket: cmd.ticket,
                        kind,
                    };
                    if self.pushes.is_empty() {
                        self.serve_command(cmd);
                    } else {
                        // After a push still being put in place.
                        self.deferred.push_back(cmd);
                    }
                }
            }
        }
    }

    /// A push goes to the scripts' thread; anything else is carried out now.
    fn serve_command(&mut self, cmd: crate::link::Command) {
        match cmd.kind {
            CommandKind::Push {
                name,
                source,
                project,
                ..
            } => self.hand_push(cmd.ticket, name, source, project),
            kind => {
                let result = apply_command(&mut self.controller, kind);
                if let Some(link) = &self.link {
                    link.reply(cmd.ticket, result);
                }
            }
        }
    }

    /// Hand a push to the scripts' thread: compiled (and the terms file
    /// evaluated) there, under the compiler's budget, never on this one;
    /// answered once its outcome is back ([`Robot::answer_pushes`]).
    fn hand_push(
        &mut self,
        ticket: Ticket,
        name: String,
        source: String,
        project: Option<crate::lua::scripts::PushedProject>,
    ) {
        if let Some(p) = self.controller.line_pause() {
            let message = format!(
                "the scripts are paused at {}.lua:{} by the debugger; continue (or step out of the cycle) and push again",
                p.script, p.line
            );
            if let Some(link) = &self.link {
                link.reply(
                    ticket,
                    Err(Rejection {
                        file: None,
                        line: None,
                        column: None,
                        message,
                    }),
                );
            }
            return;
        }
        let id = self.next_push;
        self.next_push += 1;
        let kept = if project.is_some() {
            String::new()
        } else {
            source.clone()
        };
        self.pushes.push((id, ticket, kept));
        self.controller.queue_push(crate::think::Push {
            id,
            name,
            source,
            project,
        });
        if self.debugger.is_paused() {
            // No cycle runs while the debugger holds the robot.
            self.controller.apply_pushes_now();
            self.answer_pushes();
        }
    }

    /// Answer the pushes whose outcome came back, then carry out the
    /// commands that waited for them.
    fn answer_pushes(&mut self) {
        for outcome in self.controller.take_pushed() {
            let Some(k) = self.pushes.iter().position(|(id, _, _)| *id == outcome.id) else {
                continue;
            };
            let (_, ticket, source) = self.pushes.remove(k);
            let reply = push_reply(&outcome, &source);
            if let Some(link) = &self.link {
                link.reply_pushed(ticket, reply);
            }
        }
        while self.pushes.is_empty()
            && let Some(cmd) = self.deferred.pop_front()
        {
            self.serve_command(cmd);
        }
    }

    /// A debugger command from a studio.
    fn serve_debug(&mut self, ticket: Ticket, command: protocol::debug::DebugCommand) {
        let Some(link) = &self.link else { return };
        if let protocol::debug::DebugCommand::Eval { expr } = command {
            let result = eval_once(&mut self.controller, expr).map(|value| {
                let mut state = self.debugger.state(self.last_frame.as_ref());
                state.eval = Some(value);
                state
            });
            link.reply_debug(ticket, result);
            return;
        }
        let was_stepping = self.debugger.is_stepping();
        let outcome = self.debugger.command(command);
        self.controller.set_expressions(self.debugger.expressions());
        self.controller
            .set_line_breakpoints(self.debugger.line_breaks());
        match outcome {
            Ok(Answer::AfterStep) => {
                // A step that replaces a step answers the first one now.
                if let Some(t) = self.owed_step.replace(ticket) {
                    link.reply_debug(t, Ok(self.debugger.state(self.last_frame.as_ref())));
                }
            }
            Ok(Answer::Now) => {
                let state = self.debugger.state(self.last_frame.as_ref());
                if was_stepping
                    && !self.debugger.is_stepping()
                    && let Some(t) = self.owed_step.take()
                {
                    link.reply_debug(t, Ok(state.clone()));
                }
                link.reply_debug(ticket, Ok(state));
            }
            Err(message) => link.reply_debug(
                ticket,
                Err(Rejection {
                    file: None,
                    line: None,
                    column: None,
                    message,
                }),
            ),
        }
    }

    /// One tick against `body` (see the module's steps). `truth` is the
    /// simulator's ground truth when the cycle senses, if there is one.
    /// None when the robot is paused: it ran no cycle and held the body
    /// still (its harness holds the world too).
    pub fn tick(&mut self, body: &mut dyn Body, truth: Option<GroundTruth>) -> Option<CycleRecord> {
        if self.commands_in_tick {
            self.serve_commands();
        }
        if self.hold_still(body) {
            return None;
        }
        let record = if self.controller.is_suspended() {
            // The cycle paused in its scripts goes on as the studio said.
            let how = self.debugger.take_resume().unwrap_or(Resume::Continue);
            self.controller.resume_cycle(body, how)
        } else {
            self.begin_tick();
            self.controller.cycle_or_pause(body)
        };
        let Some(record) = record else {
            self.pause_in_script(body);
            return None;
        };
        Some(self.end_tick(body, record, truth))
    }

    /// The scripts paused at a line: the robot stops now (zero walk, no
    /// kick) and says where.
    fn pause_in_script(&mut self, body: &mut dyn Body) {
        let Some(pause) = self.controller.line_pause() else {
            return;
        };
        self.debugger
            .paused_in_script(pause, self.controller.cycles() + 1);
        // A breakpoint hit only once is off now.
        self.sync_debugger();
        self.hold = Actuation {
            head_pan: self.hold_head_pan,
            ..Actuation::default()
        };
        body.actuate(&self.hold);
        if let Some(link) = &self.link {
            if let Some(t) = self.owed_step.take() {
                link.reply_debug(t, Ok(self.debugger.state(self.last_frame.as_ref())));
            }
            if let Some(frame) = &self.last_frame {
                let mut f = frame.clone();
                f.paused = self.debugger.pause_detail().map(str::to_owned);
                link.publish(f);
            }
        }
    }

    /// Steps 2–3 of a tick: the referee and the team messages in.
    fn begin_tick(&mut self) {
        // The robot's own time: the wall clock in real time, simulated
        // time in a simulation (see `gamecontroller`).
        let now = self.controller.now_ms();
        // Tape the cycle when someone records it: the harness or a studio.
        let tape = self.recording || self.link.as_ref().is_some_and(RobotLink::wants_tape);
        self.controller.set_taping(tape);
        if let Some(gc) = &mut self.gc {
            gc.poll(now);
            self.controller
                .set_referee_override(gc.referee(now, self.controller.config.team));
            if let (Some((left, secs)), Some(t)) = (gc.budget(now), self.controller.team_mut()) {
                t.set_budget(left, secs);
            }
        }
        if let Some(socket) = &mut self.team {
            let t = self.controller.now_ms();
            let udp = socket.is_udp();
            for m in socket.receive() {
                if udp {
                    self.udp_team_messages += 1;
                }
                if let Some(loss) = &mut self.loss
                    && loss.rng.chance(loss.share)
                {
                    continue;
                }
                self.controller.team_receive(m, t);
            }
        }
    }

    /// Steps 5–8 of a tick, once the cycle is done.
    fn end_tick(
        &mut self,
        body: &mut dyn Body,
        record: CycleRecord,
        truth: Option<GroundTruth>,
    ) -> CycleRecord {
        self.hold_head_pan = record.head_pan.to_radians();
        self.answer_pushes();
        self.report_to_gamecontroller(&record);
        if let Some(socket) = &mut self.team
            && let Some(m) = self.controller.team_outgoing(record.t_ms)
        {
            socket.send(&m);
        }
        let paused = self.debugger.after_cycle(&record);
        let notices = self.debugger.take_notices();
        if !notices.is_empty() {
            self.sync_debugger();
            if let Some(link) = &self.link {
                link.log(
                    notices
                        .into_iter()
                        .map(|text| protocol::robot_to_studio::LogLine {
                            t_ms: record.t_ms,
                            level: LogLevel::Error,
                            behavior: None,
                            text,
                        })
                        .collect(),
                );
            }
        }
        if paused {
            // Stop now: zero walk, no kick, before anything else moves.
            self.hold = Actuation {
                head_pan: record.head_pan.to_radians(),
                ..Actuation::default()
            };
            body.actuate(&self.hold);
        }
        self.publish(&record, truth);
        if !self.debugger.is_stepping()
            && let (Some(t), Some(link)) = (self.owed_step, &self.link)
        {
            self.owed_step = None;
            link.reply_debug(t, Ok(self.debugger.state(self.last_frame.as_ref())));
        }
        record
    }

    /// The robot's `RGrt` status (the receiver sends it once a second).
    fn report_to_gamecontroller(&mut self, record: &CycleRecord) {
        let Some(gc) = &mut self.gc else { return };
        let ball = record.lps.iter().find(|e| e.object == ObjectId::Ball);
        let (ball_age, ball_xy) = match ball {
            Some(b) if b.view.anchoring > 0.0 => (
                b.view.age as f32 / 1000.0,
                [b.view.x as f32, b.view.y as f32],
            ),
            _ => (-1.0, [0.0, 0.0]),
        };
        let status = ReturnData {
            player_num: self.controller.config.player,
            team_num: gc.config().team,
            fallen: 0,
            pose: [
                record.gs.x as f32,
                record.gs.y as f32,
                record.gs.theta.to_radians() as f32,
            ],
            ball_age,
            ball: ball_xy,
        };
        gc.send_status(record.t_ms, &status);
    }

    /// The telemetry frame of a cycle's record (with the simulator's
    /// `truth`, if any): what the studios get, and what a harness that
    /// records the robot writes. Moves the window of globals on.
    pub fn telemetry_frame(
        &mut self,
        record: &CycleRecord,
        truth: Option<GroundTruth>,
    ) -> TelemetryFrame {
        let mut frame = crate::link::frame::frame(
            record,
            self.controller.config.id,
            self.controller.script_errors(),
            self.controller.stopped(),
        );
        frame.truth = truth.map(|t| t.map(protocol::telemetry::round1));
        frame.paused = self.debugger.pause_detail().map(str::to_owned);
        frame.watch = self.debugger.watch_values();
        let config = &self.controller.config;
        let side = config.team.as_str();
        frame.who = Some((side.to_owned(), config.player));
        if let Ok(globals) = self.controller.watchdog().globals().lock() {
            frame.globals = globals.window(self.globals_cursor, GLOBALS_PER_FRAME);
            frame.globals_n = u32::try_from(globals.len()).unwrap_or(u32::MAX);
            self.globals_cursor =
                (self.globals_cursor + frame.globals.len()) % globals.len().max(1);
        }
        frame
    }

    /// The last cycle's telemetry frame (kept while a studio is linked or
    /// the harness records).
    pub fn last_frame(&self) -> Option<&TelemetryFrame> {
        self.last_frame.as_ref()
    }

    /// Telemetry and log lines of a cycle to the studios.
    fn publish(&mut self, record: &CycleRecord, truth: Option<GroundTruth>) {
        if self.link.is_none() && !self.recording {
            return;
        }
        let frame = self.telemetry_frame(record, truth);
        self.last_frame = Some(frame.clone());
        let Some(link) = &self.link else { return };
        link.set_state(record.t_ms, self.controller.config.high_level.clone());
        link.publish(frame);
        if let Some(tape) = &record.tape
            && link.wants_tape()
        {
            link.publish_tape(tape.clone());
        }
        let mut lines = crate::link::frame::log_lines(record);
        if let Some(text) = crate::echo::halted_change(&mut self.last_halted, record) {
            let level = if self.last_halted.is_some() {
                LogLevel::Error
            } else {
                LogLevel::Info
            };
            lines.push(protocol::robot_to_studio::LogLine {
                t_ms: record.t_ms,
                level,
                behavior: None,
                text,
            });
        }
        // The same error every cycle is sent once a second.
        lines.retain(|l| {
            if l.level != LogLevel::Error {
                return true;
            }
            let fresh = match &self.last_logged_error {
                Some((text, at)) => *text != l.text || record.t_ms >= at + 1000,
                None => true,
            };
            if fresh {
                self.last_logged_error = Some((l.text.clone(), record.t_ms));
            }
            fresh
        });
        link.log(lines);
    }
}

/// A one-shot read-only expression: its value, or why not (it does not
/// compile — with line and column — or it failed, a write among others).
fn eval_once(controller: &mut Controller, expr: String) -> Result<serde_json::Value, Rejection> {
    let refuse = |message: String| Rejection {
        file: None,
        line: None,
        column: None,
        message,
    };
    crate::lua::eval::check(&expr).map_err(refuse)?;
    match controller.eval(vec![expr]).pop() {
        Some(Ok(v)) => Ok(v),
        Some(Err(e)) => Err(refuse(e)),
        None => Err(refuse("Lua is not available on the robot right now".into())),
    }
}

/// The answer to a push: the version in place, or why not (a syntax
/// error located at its column).
fn push_reply(
    outcome: &crate::think::PushOutcome,
    source: &str,
) -> Result<protocol::robot_to_studio::Pushed, Rejection> {
    let name = &outcome.name;
    let script = tc_base::names::ScriptName::new(name)
        .unwrap_or_else(|_| tc_base::names::ScriptName::sanitized(name, "script"));
    match (&outcome.result, source.is_empty()) {
        (Ok((version, Some(path))), _) => Ok(protocol::robot_to_studio::Pushed {
            name: script,
            version: *version,
            saved_as: path.display().to_string(),
            project: true,
        }),
        (Ok((version, None)), _) => Ok(protocol::robot_to_studio::Pushed {
            name: script,
            version: *version,
            saved_as: format!("{name}.lua"),
            project: false,
        }),
        (Err(e), true) => Err(Rejection {
            file: Some(format!("{name}.hfsm.json")),
            line: e.line,
            column: e.column,
            message: e.message.clone(),
        }),
        (Err(e), false) => {
            let column = if e.kind == crate::lua::ScriptErrorKind::Syntax {
                crate::lua::syntax::check_source(source)
                    .err()
                    .map(|s| s.column)
            } else {
                None
            };
            Err(Rejection {
                file: Some(format!("{name}.lua")),
                line: e.line,
                column,
                message: e.message.clone(),
            })
        }
    }
}

/// Carry out a studio's command on a robot's controller (at a cycle
/// boundary): push, run alone, run an HFSM, stop. A push is put in place
/// here, on the calling thread (for a harness without a robot loop; a
/// [`Robot`] hands pushes to its scripts' thread instead).
pub fn apply_command(controller: &mut Controller, cmd: CommandKind) -> Result<String, Rejection> {
    let refuse = |message: String| Rejection {
        file: None,
        line: None,
        column: None,
        message,
    };
    let exists = |c: &Controller, name: &str| c.watchdog().path_of(name).is_file();
    match cmd {
        CommandKind::Push {
            name,
            source,
            project,
            ..
        } => {
            let result = match &project {
                Some(project) => controller
                    .replace_project(&name, &source, project)
                    .map(|(v, path)| (v, Some(std::path::PathBuf::from(path)))),
                None => controller.replace_script(&name, &source).map(|v| (v, None)),
            };
            let outcome = crate::think::PushOutcome {
                id: 0,
                name,
                result,
            };
            let kept = if project.is_some() { "" } else { &source };
            push_reply(&outcome, kept).map(|p| p.message())
        }
        CommandKind::RunBehavior(name) => {
            if !exists(controller, &name) {
                return Err(refuse(format!("this robot has no behavior {name}")));
            }
            controller.set_high_level(None);
            controller.set_behavior(&name);
            controller.set_stopped(false);
            Ok(format!("running {name} alone"))
        }
        CommandKind::RunHfsm(name) => {
            if !exists(controller, &name) {
                return Err(refuse(format!(
                    "this robot has no HFSM {name} (push it first)"
                )));
            }
            controller.set_high_level(Some(name.clone()));
            controller.set_behavior("");
            controller.set_stopped(false);
            Ok(format!("running the HFSM {name}"))
        }
        CommandKind::Stop => {
            controller.set_stopped(true);
            Ok("stopped: set-points zero until a run command".into())
        }
        CommandKind::Debug(_) => Err(refuse(
            "debug commands are carried out by the robot's debugger".into(),
        )),
    }
}

#[cfg(test)]
mod tests {
    use std::net::SocketAddr;

    use super::*;
    use crate::cycle::ControllerConfig;
    use crate::game::Team;
    use crate::lua::{LoadStrategy, ScriptStore};
    use crate::sim::{SimConfig, World};

    fn robot(world: &mut World, player: u8, x: f64) -> (usize, Robot) {
        let index = world.add_robot(
            Team::Home,
            player,
            crate::geometry::Pose::in_world(x, 0.0, 0.0),
        );
        let store = ScriptStore::new(crate::testutil::behaviors_dir(), LoadStrategy::Bytecode);
        let controller = Controller::new(
            ControllerConfig {
                behavior: "stand".into(),
                id: index as u32,
                player,
                ..ControllerConfig::default()
            },
            store,
        )
        .expect("controller");
        (index, Robot::new(controller))
    }

    fn socket() -> TeamSocket {
        TeamSocket::bind(SocketAddr::from(([127, 0, 0, 1], 0)), Vec::new()).expect("socket")
    }

    /// Two robots of a team, each ticked the same way; the second loses
    /// every message that comes to it, the first none.
    #[test]
    fn a_tick_carries_team_messages_both_ways_and_loses_the_share_asked_for() {
        let mut world = World::new(SimConfig::default(), 1);
        let (ia, mut a) = robot(&mut world, 2, -1000.0);
        let (ib, mut b) = robot(&mut world, 3, -2000.0);
        let (mut sa, mut sb) = (socket(), socket());
        let (addr_a, addr_b) = (
            sa.local_addr().expect("addr"),
            sb.local_addr().expect("addr"),
        );
        sa.set_peers(vec![addr_b]);
        sb.set_peers(vec![addr_a]);
        a.set_team(TcmConfig::new(9, 2), sa);
        b.set_team(TcmConfig::new(9, 3), sb);
        b.set_team_loss(1.0, Rng::new(7));
        for _ in 0..30 {
            a.tick(&mut world.body(ia), None);
            b.tick(&mut world.body(ib), None);
            world.advance(0.1);
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
        let stats = |r: &Robot| r.controller().team().expect("team").stats;
        assert!(stats(&a).sent > 0 && stats(&b).sent > 0);
        assert!(stats(&a).received > 0, "{:?}", stats(&a));
        assert_eq!(stats(&b).received, 0, "every message to b is lost");
    }

    /// A behavior with a function to step into (line numbers matter).
    const PROBE: &str = "\
local function double(x)
  local y = x * 2
  return y
end
local ball = chaos.lps_getLpo(BALL)
local twice = double(ball.rho)
setVlin(200)
setVlat(0)
setVrot(0)
";

    /// A robot running [`PROBE`] alone, in its world.
    fn probe_robot() -> (crate::testutil::TempDir, crate::sim::World, Robot) {
        let crate::testutil::Rig { dir, world, ctl } =
            crate::testutil::Rig::new(crate::testutil::RigOptions {
                files: &[("probe.lua", PROBE)],
                behavior: "probe",
                ..crate::testutil::RigOptions::default()
            });
        (dir, world, Robot::new(ctl))
    }

    fn line_breakpoint(line: u32) -> protocol::debug::DebugCommand {
        protocol::debug::DebugCommand::SetBreakpoints {
            breakpoints: vec![protocol::debug::Breakpoint::new(
                protocol::debug::BreakpointKind::Line {
                    script: "probe".into(),
                    line,
                },
            )],
        }
    }

    fn step(how: protocol::debug::LineStep) -> protocol::debug::DebugCommand {
        protocol::debug::DebugCommand::StepLine { step: how }
    }

    /// The innermost frame of a paused robot: function, line, locals.
    fn top(robot: &mut Robot) -> protocol::debug::StackFrame {
        let state = robot
            .debug(protocol::debug::DebugCommand::Status)
            .expect("status");
        assert!(state.paused, "{state:?}");
        state.stack.first().cloned().expect("a stack")
    }

    #[test]
    fn a_line_breakpoint_pauses_inside_the_script_and_steps_into_over_and_out() {
        use protocol::debug::{DebugCommand, LineStep};
        let (_dir, mut world, mut robot) = probe_robot();
        let mut tick = |robot: &mut Robot| {
            let record = robot.tick(&mut world.body(0), None);
            if record.is_some() {
                world.advance(0.1);
            }
            (record, world.robots[0].command)
        };
        for _ in 0..3 {
            let (record, command) = tick(&mut robot);
            assert!(record.is_some_and(|r| r.errors.is_empty()));
            assert!(command.vlin > 0.0, "it walks: {command:?}");
        }
        robot.debug(line_breakpoint(6)).expect("set");
        let (record, command) = tick(&mut robot);
        assert!(record.is_none(), "paused inside the cycle");
        assert_eq!((command.vlin, command.vlat, command.vrot), (0.0, 0.0, 0.0));
        let state = robot.debug(DebugCommand::Status).expect("status");
        let reason = state.reason.clone().expect("a reason");
        assert_eq!((reason.kind.as_str(), reason.breakpoint), ("line", Some(0)));
        assert!(
            reason
                .detail
                .starts_with("line breakpoint at probe.lua:6 (inside cycle 4;"),
            "{}",
            reason.detail
        );
        assert_eq!(state.breakpoints[0].hits, 1);
        let f = &state.stack[0];
        assert_eq!(
            (f.function.as_str(), f.source.as_str(), f.line),
            ("main chunk", "probe.lua", Some(6))
        );
        let rho = f.locals["ball"]["rho"].as_f64().expect("the ball's rho");
        assert!(rho > 500.0, "the ball is 1 m away: {rho}");
        assert_eq!(f.locals["double"], "function");
        assert!(!f.locals.contains_key("twice"), "not yet declared");
        // Held: more ticks run nothing.
        assert!(tick(&mut robot).0.is_none());
        // Into the function: its parameter is the ball's distance.
        robot.debug(step(LineStep::Into)).expect("into");
        assert!(tick(&mut robot).0.is_none());
        let f = top(&mut robot);
        assert_eq!((f.function.as_str(), f.line), ("double", Some(2)));
        assert_eq!(f.locals["x"].as_f64(), Some(rho));
        // Over the line: y is computed.
        robot.debug(step(LineStep::Over)).expect("over");
        assert!(tick(&mut robot).0.is_none());
        let f = top(&mut robot);
        assert_eq!(f.line, Some(3));
        assert_eq!(f.locals["y"].as_f64(), Some(rho * 2.0));
        // Out: back in the main chunk, after the call.
        robot.debug(step(LineStep::Out)).expect("out");
        assert!(tick(&mut robot).0.is_none());
        let state = robot.debug(DebugCommand::Status).expect("status");
        assert_eq!(state.reason.expect("why").kind, "step_line");
        let f = &state.stack[0];
        assert_eq!((f.function.as_str(), f.line), ("main chunk", Some(7)));
        assert_eq!(f.locals["twice"].as_f64(), Some(rho * 2.0));
        assert_eq!(state.stack.len(), 1, "{:?}", state.stack);
        // Longer than Lua's share of a cycle: the pause is not charged.
        std::thread::sleep(std::time::Duration::from_millis(80));
        robot.debug(DebugCommand::Continue).expect("continue");
        let (record, command) = tick(&mut robot);
        let record = record.expect("the cycle ends");
        assert!(record.errors.is_empty(), "{:?}", record.errors);
        assert!(command.vlin > 0.0);
        // The breakpoint is still set: the next cycle stops there again.
        assert!(tick(&mut robot).0.is_none());
        assert_eq!(top(&mut robot).line, Some(6));
        robot
            .debug(DebugCommand::SetBreakpoints {
                breakpoints: Vec::new(),
            })
            .expect("clear");
        robot.debug(DebugCommand::Continue).expect("continue");
        for _ in 0..3 {
            assert!(tick(&mut robot).0.is_some());
        }
        assert!(
            robot.debug(step(LineStep::Over)).is_err(),
            "not paused in a script"
        );
    }

    #[test]
    fn stepping_past_the_last_line_ends_the_cycle_and_pauses_after_it() {
        use protocol::debug::{DebugCommand, LineStep};
        let (_dir, mut world, mut robot) = probe_robot();
        let mut tick = |robot: &mut Robot| robot.tick(&mut world.body(0), None);
        robot.debug(line_breakpoint(9)).expect("set");
        assert!(tick(&mut robot).is_none());
        robot.debug(step(LineStep::Over)).expect("over");
        // Nothing runs after line 9: the cycle ends, and the robot pauses
        // at its end instead of on some line of the next cycle.
        let record = tick(&mut robot).expect("the cycle ends");
        assert!(record.errors.is_empty());
        let state = robot.debug(DebugCommand::Status).expect("status");
        assert!(state.paused && state.stack.is_empty(), "{state:?}");
        let reason = state.reason.expect("why");
        assert_eq!(reason.kind, "step");
        assert!(
            reason.detail.contains(&format!("cycle {}", record.cycle)),
            "{}",
            reason.detail
        );
        assert!(tick(&mut robot).is_none(), "held at the cycle boundary");
        robot
            .debug(DebugCommand::SetBreakpoints {
                breakpoints: Vec::new(),
            })
            .expect("clear");
        robot.debug(DebugCommand::Step { cycles: 2 }).expect("step");
        assert!(tick(&mut robot).is_some());
        assert!(tick(&mut robot).is_some());
        assert!(tick(&mut robot).is_none(), "paused after two cycles");
    }
}
