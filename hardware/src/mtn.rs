//! RoboPlus Motion `.mtn` files: [`Motion`], [`Page`], [`Step`], their writer and reader, and the
//! splitting of a cyclic gait into chained pages.
//!
//! This file owns the CM-5 "Motion Editor" format the report's prototype was programmed with
//! (report, "Control": "Seven of these poses may be stored per page, and a page may be played
//! multiple times"). Facts (ROBOTIS e-Manual, RoboPlus Motion page; `docs/hardware.md`):
//!
//! - servo IDs 0..=25; a motion enables a subset of them;
//! - up to 255 pages, numbered from 1; a page holds at most 7 steps, a repeat count, a speed rate
//!   (1.0 = normal), an inertial force 0..=127 (default 32), a joint softness per servo (7 levels,
//!   default 5), a next page and an exit page (0 = none);
//! - a step holds one position per enabled servo, a Pause (time after the step, 0..=2.04 s) and a
//!   Time (duration of the move to the step, 0.072..=2.04 s), both in units of 8 ms.
//!
//! Times are quantised by rounding to the nearest 8 ms; a value that rounds outside its range is
//! an error, never clamped. The text layout ([`Motion::to_mtn_string`]):
//!
//! ```text
//! <BOM>type=motion
//! version=1.01
//! enable=<26 flags 0/1, IDs 0..25>
//! motor_type=<26 ints, 0 for AX>
//! page_begin
//! name=<text>
//! compliance=<26 softness levels>
//! play_param=<next> <exit> <repeat> <speed_rate> <inertial_force>
//! step=<26 positions, IDs 0..25> <pause_s> <time_s>      (0 to 7 lines, 3 decimals)
//! page_end
//! ... (pages numbered from 1)
//! ```

use crate::error::{HardwareError, check_positive};
use crate::units::{TICKS_MAX, Ticks};

/// Number of servo slots in a motion: IDs 0..=25.
pub const MTN_SERVO_COUNT: usize = 26;
/// Most steps (poses) in one page.
pub const MAX_STEPS_PER_PAGE: usize = 7;
/// Most pages in one motion (some controllers hold only 127).
pub const MAX_PAGES: usize = 255;
/// The time quantum of Pause and Time, in s (8 ms).
pub const TIME_UNIT_S: f64 = 0.008;
/// Largest inertial force of a page (dimensionless controller setting).
pub const MAX_INERTIAL_FORCE: u8 = 127;
/// Default inertial force of a page.
pub const DEFAULT_INERTIAL_FORCE: u8 = 32;
/// Smallest joint softness (compliance) level.
pub const MIN_SOFTNESS: u8 = 1;
/// Largest joint softness (compliance) level: 7 levels in all.
pub const MAX_SOFTNESS: u8 = 7;
/// Default joint softness level.
pub const DEFAULT_SOFTNESS: u8 = 5;
/// The `version=` value written.
pub const MTN_VERSION: &str = "1.01";
/// Line ending written (the reader accepts `\n` and `\r\n`).
pub const LINE_ENDING: &str = "\n";

const BYTE_ORDER_MARK: char = '\u{feff}';
/// Longest line (in characters, without `=`) accepted as the trailer token after the last page.
const MAX_TRAILER_CHARS: usize = 8;

/// Rounds `seconds` to the nearest multiple of 8 ms and checks the count lies in
/// `min_units..=max_units`; the error names `field` and gives the range in seconds.
fn quantise_seconds(
    field: &str,
    seconds: f64,
    min_units: u8,
    max_units: u8,
) -> Result<u8, HardwareError> {
    let units = (seconds / TIME_UNIT_S).round();
    if (f64::from(min_units)..=f64::from(max_units)).contains(&units) {
        Ok(units as u8)
    } else {
        Err(HardwareError::out_of_range(
            field,
            seconds,
            units_to_seconds(min_units),
            units_to_seconds(max_units),
            "s",
        ))
    }
}

/// `units * 8 ms`, rounded to the microsecond so that e.g. 9 units prints as 0.072 s.
fn units_to_seconds(units: u8) -> f64 {
    (f64::from(units) * TIME_UNIT_S * 1e6).round() / 1e6
}

/// A step's Time (duration of the move to the step), in units of 8 ms: 9..=255 (0.072..=2.04 s).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct StepTime(u8);

impl StepTime {
    /// Smallest Time, in 8 ms units (0.072 s).
    pub const MIN_UNITS: u8 = 9;
    /// Largest Time, in 8 ms units (2.04 s).
    pub const MAX_UNITS: u8 = 255;

    /// The nearest multiple of 8 ms to `seconds`, in s; it must round into 0.072..=2.04 s.
    pub fn from_seconds(seconds: f64) -> Result<Self, HardwareError> {
        quantise_seconds("step time_s", seconds, Self::MIN_UNITS, Self::MAX_UNITS).map(Self)
    }

    /// A Time of `units` * 8 ms; `units` must be in 9..=255.
    pub fn from_units(units: u8) -> Result<Self, HardwareError> {
        if units >= Self::MIN_UNITS {
            Ok(Self(units))
        } else {
            Err(HardwareError::out_of_range(
                "step time_units",
                f64::from(units),
                f64::from(Self::MIN_UNITS),
                f64::from(Self::MAX_UNITS),
                "x 8 ms",
            ))
        }
    }

    /// The Time in 8 ms units.
    pub fn units(self) -> u8 {
        self.0
    }

    /// The Time in s (a multiple of 0.008 s, rounded to the microsecond).
    pub fn seconds(self) -> f64 {
        units_to_seconds(self.0)
    }
}

/// A step's Pause (wait after the step), in units of 8 ms: 0..=255 (0..=2.04 s).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct PauseTime(u8);

impl PauseTime {
    /// No pause.
    pub const ZERO: PauseTime = PauseTime(0);
    /// Largest Pause, in 8 ms units (2.04 s).
    pub const MAX_UNITS: u8 = 255;

    /// The nearest multiple of 8 ms to `seconds`, in s; it must round into 0..=2.04 s.
    pub fn from_seconds(seconds: f64) -> Result<Self, HardwareError> {
        quantise_seconds("step pause_s", seconds, 0, Self::MAX_UNITS).map(Self)
    }

    /// A Pause of `units` * 8 ms (any `u8`: 0..=255).
    pub fn from_units(units: u8) -> Self {
        Self(units)
    }

    /// The Pause in 8 ms units.
    pub fn units(self) -> u8 {
        self.0
    }

    /// The Pause in s (a multiple of 0.008 s, rounded to the microsecond).
    pub fn seconds(self) -> f64 {
        units_to_seconds(self.0)
    }
}

/// One pose of a page: a goal position per enabled servo, then a move Time and a Pause.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Step {
    /// Goal position of servo IDs 0..=25, in ticks; `Some` exactly for the motion's enabled IDs.
    pub positions: [Option<Ticks>; MTN_SERVO_COUNT],
    /// Wait after reaching the pose, in 8 ms units.
    pub pause: PauseTime,
    /// Duration of the move to the pose, in 8 ms units.
    pub time: StepTime,
}

impl Step {
    /// A step from positions, a pause in s and a move time in s (both quantised to 8 ms).
    pub fn from_seconds(
        positions: [Option<Ticks>; MTN_SERVO_COUNT],
        pause_s: f64,
        time_s: f64,
    ) -> Result<Self, HardwareError> {
        Ok(Self {
            positions,
            pause: PauseTime::from_seconds(pause_s)?,
            time: StepTime::from_seconds(time_s)?,
        })
    }

    /// A step from `(servo id, position)` pairs (IDs 0..=25, each at most once; the others
    /// absent), a pause in s and a move time in s.
    pub fn from_ids(
        positions: &[(u8, Ticks)],
        pause_s: f64,
        time_s: f64,
    ) -> Result<Self, HardwareError> {
        let mut slots = [None; MTN_SERVO_COUNT];
        for &(id, position) in positions {
            let slot = slots.get_mut(usize::from(id)).ok_or_else(|| {
                HardwareError::out_of_range(
                    "mtn servo_id",
                    f64::from(id),
                    0.0,
                    (MTN_SERVO_COUNT - 1) as f64,
                    "",
                )
            })?;
            if slot.replace(position).is_some() {
                return Err(HardwareError::InvalidMotion {
                    reason: format!("servo ID {id} is listed twice in one step"),
                });
            }
        }
        Self::from_seconds(slots, pause_s, time_s)
    }
}

/// One page: up to 7 steps and how to play them.
#[derive(Debug, Clone, PartialEq)]
pub struct Page {
    /// Page name (one line; no line breaks).
    pub name: String,
    /// Joint softness of servo IDs 0..=25, levels 1..=7 (default 5).
    pub compliance: [u8; MTN_SERVO_COUNT],
    /// Page played after this one, 1..=255, or 0 to stop.
    pub next: u8,
    /// Page played when the motion is stopped during this one, 1..=255, or 0 for none.
    pub exit: u8,
    /// Times the page is played before `next`, >= 1.
    pub repeat: u8,
    /// Playback speed multiplier, dimensionless (1.0 = the steps' own times); finite and > 0.
    pub speed_rate: f64,
    /// Inertial force (controller acceleration smoothing), dimensionless, 0..=127 (default 32).
    pub inertial_force: u8,
    /// The poses, at most 7.
    pub steps: Vec<Step>,
}

impl Page {
    /// A page with default playback: no next or exit page, repeat 1, speed rate 1.0, inertial
    /// force 32, softness 5 for every servo.
    pub fn new(name: impl Into<String>, steps: Vec<Step>) -> Self {
        Self {
            name: name.into(),
            compliance: [DEFAULT_SOFTNESS; MTN_SERVO_COUNT],
            next: 0,
            exit: 0,
            repeat: 1,
            speed_rate: 1.0,
            inertial_force: DEFAULT_INERTIAL_FORCE,
            steps,
        }
    }

    /// Duration of one play of the page at speed rate 1, in s: the sum of every step's
    /// Time and Pause.
    pub fn duration_s(&self) -> f64 {
        self.steps
            .iter()
            .map(|step| step.time.seconds() + step.pause.seconds())
            .sum()
    }
}

/// A complete RoboPlus motion: which servos take part, and the pages.
#[derive(Debug, Clone, PartialEq)]
pub struct Motion {
    enable: [bool; MTN_SERVO_COUNT],
    motor_types: [u8; MTN_SERVO_COUNT],
    pages: Vec<Page>,
}

impl Motion {
    /// Validates and builds a motion. `enable[i]` says whether servo ID `i` takes part,
    /// `motor_types[i]` is its RoboPlus motor type (0 for AX). Checks: at most 255 pages; per
    /// page a name without line breaks, softness 1..=7, repeat >= 1, speed rate finite and > 0,
    /// inertial force 0..=127, `next` and `exit` 0 or an existing page number, at most 7 steps,
    /// and every step with a position exactly for the enabled IDs.
    pub fn new(
        enable: [bool; MTN_SERVO_COUNT],
        motor_types: [u8; MTN_SERVO_COUNT],
        pages: Vec<Page>,
    ) -> Result<Self, HardwareError> {
        if pages.len() > MAX_PAGES {
            return Err(HardwareError::out_of_range(
                "page_count",
                pages.len() as f64,
                0.0,
                MAX_PAGES as f64,
                "pages",
            ));
        }
        for (index, page) in pages.iter().enumerate() {
            validate_page(index + 1, page, pages.len(), &enable)?;
        }
        Ok(Self {
            enable,
            motor_types,
            pages,
        })
    }

    /// A motion of AX servos (motor type 0) with exactly the IDs in `servo_ids` (0..=25) enabled.
    pub fn for_servos(servo_ids: &[u8], pages: Vec<Page>) -> Result<Self, HardwareError> {
        let mut enable = [false; MTN_SERVO_COUNT];
        for &id in servo_ids {
            let flag = enable.get_mut(usize::from(id)).ok_or_else(|| {
                HardwareError::out_of_range(
                    "mtn servo_id",
                    f64::from(id),
                    0.0,
                    (MTN_SERVO_COUNT - 1) as f64,
                    "",
                )
            })?;
            *flag = true;
        }
        Self::new(enable, [0; MTN_SERVO_COUNT], pages)
    }

    /// Whether each servo ID 0..=25 takes part.
    pub fn enable(&self) -> &[bool; MTN_SERVO_COUNT] {
        &self.enable
    }

    /// RoboPlus motor type of each servo ID 0..=25 (0 for AX).
    pub fn motor_types(&self) -> &[u8; MTN_SERVO_COUNT] {
        &self.motor_types
    }

    /// The pages; page number `n` is `pages()[n - 1]`.
    pub fn pages(&self) -> &[Page] {
        &self.pages
    }

    /// The `.mtn` text: a UTF-8 byte-order mark, then the layout in this module's docs, seconds
    /// with 3 decimals, lines ended by [`LINE_ENDING`]. No trailer token is written.
    pub fn to_mtn_string(&self) -> String {
        let mut lines = Vec::with_capacity(4 + self.pages.len() * (5 + MAX_STEPS_PER_PAGE));
        lines.push(format!("{BYTE_ORDER_MARK}type=motion"));
        lines.push(format!("version={MTN_VERSION}"));
        lines.push(format!(
            "enable={}",
            join(self.enable.iter().map(|&on| u8::from(on)))
        ));
        lines.push(format!("motor_type={}", join(self.motor_types.iter())));
        for page in &self.pages {
            lines.push("page_begin".into());
            lines.push(format!("name={}", page.name));
            lines.push(format!("compliance={}", join(page.compliance.iter())));
            lines.push(format!(
                "play_param={} {} {} {:?} {}",
                page.next, page.exit, page.repeat, page.speed_rate, page.inertial_force
            ));
            for step in &page.steps {
                let positions = join(
                    step.positions
                        .iter()
                        .map(|position| position.map_or(0, Ticks::get)),
                );
                lines.push(format!(
                    "step={positions} {:.3} {:.3}",
                    step.pause.seconds(),
                    step.time.seconds()
                ));
            }
            lines.push("page_end".into());
        }
        let mut text = lines.join(LINE_ENDING);
        text.push_str(LINE_ENDING);
        text
    }

    /// Reads `.mtn` text: skips a leading byte-order mark, blank lines and one short trailer
    /// token (a line of at most 8 characters without `=`) after the last page; accepts `\n` or
    /// `\r\n`. Positions of disabled servos are read as integers and dropped. Every error carries
    /// the 1-based line number.
    pub fn from_mtn_str(text: &str) -> Result<Self, HardwareError> {
        MtnReader::new(text).read()
    }
}

/// Joins values with single spaces.
fn join<T: std::fmt::Display>(values: impl IntoIterator<Item = T>) -> String {
    values
        .into_iter()
        .map(|value| value.to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

fn check_softness(
    page_number: usize,
    compliance: &[u8; MTN_SERVO_COUNT],
) -> Result<(), HardwareError> {
    for (id, &level) in compliance.iter().enumerate() {
        if !(MIN_SOFTNESS..=MAX_SOFTNESS).contains(&level) {
            return Err(HardwareError::out_of_range(
                format!("page {page_number} compliance of servo ID {id}"),
                f64::from(level),
                f64::from(MIN_SOFTNESS),
                f64::from(MAX_SOFTNESS),
                "levels",
            ));
        }
    }
    Ok(())
}

/// Checks the play parameters except the `next` / `exit` page references.
fn check_play(page_number: usize, page: &Page) -> Result<(), HardwareError> {
    if page.repeat == 0 {
        return Err(HardwareError::out_of_range(
            format!("page {page_number} repeat"),
            0.0,
            1.0,
            255.0,
            "plays",
        ));
    }
    check_positive(
        &format!("page {page_number} speed_rate"),
        page.speed_rate,
        "",
    )?;
    if page.inertial_force > MAX_INERTIAL_FORCE {
        return Err(HardwareError::out_of_range(
            format!("page {page_number} inertial_force"),
            f64::from(page.inertial_force),
            0.0,
            f64::from(MAX_INERTIAL_FORCE),
            "",
        ));
    }
    Ok(())
}

/// Checks that `next` and `exit` are 0 or one of the motion's `page_count` page numbers.
fn check_page_refs(
    page_number: usize,
    page: &Page,
    page_count: usize,
) -> Result<(), HardwareError> {
    for (what, target) in [("next", page.next), ("exit", page.exit)] {
        if usize::from(target) > page_count {
            return Err(HardwareError::out_of_range(
                format!("page {page_number} {what} (0 = none)"),
                f64::from(target),
                0.0,
                page_count as f64,
                "page number",
            ));
        }
    }
    Ok(())
}

fn check_step_count(page_number: usize, step_count: usize) -> Result<(), HardwareError> {
    if step_count > MAX_STEPS_PER_PAGE {
        return Err(HardwareError::out_of_range(
            format!("page {page_number} step count"),
            step_count as f64,
            0.0,
            MAX_STEPS_PER_PAGE as f64,
            "steps",
        ));
    }
    Ok(())
}

fn check_step_servos(
    page_number: usize,
    step_number: usize,
    step: &Step,
    enable: &[bool; MTN_SERVO_COUNT],
) -> Result<(), HardwareError> {
    for (id, (position, &enabled)) in step.positions.iter().zip(enable).enumerate() {
        if position.is_some() != enabled {
            let reason = if enabled {
                format!(
                    "page {page_number} step {step_number} has no position for enabled servo ID {id}"
                )
            } else {
                format!(
                    "page {page_number} step {step_number} has a position for disabled servo ID {id}"
                )
            };
            return Err(HardwareError::InvalidMotion { reason });
        }
    }
    Ok(())
}

fn validate_page(
    page_number: usize,
    page: &Page,
    page_count: usize,
    enable: &[bool; MTN_SERVO_COUNT],
) -> Result<(), HardwareError> {
    if page.name.contains(['\n', '\r', BYTE_ORDER_MARK]) {
        return Err(HardwareError::InvalidMotion {
            reason: format!(
                "page {page_number} name {:?} contains a line break or byte-order mark",
                page.name
            ),
        });
    }
    check_softness(page_number, &page.compliance)?;
    check_play(page_number, page)?;
    check_page_refs(page_number, page, page_count)?;
    check_step_count(page_number, page.steps.len())?;
    for (index, step) in page.steps.iter().enumerate() {
        check_step_servos(page_number, index + 1, step, enable)?;
    }
    Ok(())
}

/// Splits a cyclic sequence of poses into pages of at most 7 steps, numbered from
/// `first_page_number`, each page's `next` the following page and the last page's `next` the
/// first, so that playing the first page loops through the cycle forever.
///
/// Pages are named `"{name_prefix}_{k}"` (k = 1, 2, ...) and use [`Page::new`]'s default playback
/// (repeat 1, speed rate 1.0, inertial force 32, softness 5, no exit page); adjust the returned
/// pages' fields as needed. `first_page_number` must be >= 1 and the last page number <= 255.
/// Pages are filled greedily: 16 poses give pages of 7, 7 and 2 steps.
pub fn split_cycle_into_pages(
    poses: &[Step],
    name_prefix: &str,
    first_page_number: u8,
) -> Result<Vec<Page>, HardwareError> {
    if poses.is_empty() {
        return Err(HardwareError::InvalidMotion {
            reason: "a cycle needs at least one pose".into(),
        });
    }
    if first_page_number == 0 {
        return Err(HardwareError::out_of_range(
            "first_page_number",
            0.0,
            1.0,
            MAX_PAGES as f64,
            "page number",
        ));
    }
    let page_count = poses.len().div_ceil(MAX_STEPS_PER_PAGE);
    let last_page_number = usize::from(first_page_number) + page_count - 1;
    if last_page_number > MAX_PAGES {
        return Err(HardwareError::out_of_range(
            "last_page_number",
            last_page_number as f64,
            1.0,
            MAX_PAGES as f64,
            "page number",
        ));
    }
    let pages = poses
        .chunks(MAX_STEPS_PER_PAGE)
        .enumerate()
        .map(|(index, steps)| {
            let mut page = Page::new(format!("{name_prefix}_{}", index + 1), steps.to_vec());
            let next = if index + 1 == page_count {
                usize::from(first_page_number)
            } else {
                usize::from(first_page_number) + index + 1
            };
            page.next = next as u8; // <= last_page_number <= 255, checked above
            page
        })
        .collect();
    Ok(pages)
}

/// Line-by-line `.mtn` parser with 1-based line numbers.
struct MtnReader<'a> {
    /// Non-blank lines with their 1-based line numbers, line endings removed.
    lines: Vec<(usize, &'a str)>,
    /// Index into `lines` of the next line to read.
    cursor: usize,
    /// Line number just past the end of the text, for "unexpected end of file".
    end_line: usize,
}

impl<'a> MtnReader<'a> {
    fn new(text: &'a str) -> Self {
        let text = text.strip_prefix(BYTE_ORDER_MARK).unwrap_or(text);
        let all: Vec<&str> = text.split('\n').collect();
        let end_line = all.len() + 1;
        let lines = all
            .into_iter()
            .enumerate()
            .map(|(index, line)| (index + 1, line.strip_suffix('\r').unwrap_or(line)))
            .filter(|(_, line)| !line.trim().is_empty())
            .collect();
        Self {
            lines,
            cursor: 0,
            end_line,
        }
    }

    fn read(mut self) -> Result<Motion, HardwareError> {
        let (line, kind) = self.expect_key("type")?;
        if kind.trim() != "motion" {
            return Err(malformed(
                line,
                format!("expected type=motion, found type={kind}"),
            ));
        }
        let (line, version) = self.expect_key("version")?;
        if version.trim().is_empty() {
            return Err(malformed(line, "empty version".into()));
        }
        let (line, flags) = self.expect_key("enable")?;
        let mut enable = [false; MTN_SERVO_COUNT];
        for (id, token) in tokens_exact::<MTN_SERVO_COUNT>(line, flags, "enable")?
            .into_iter()
            .enumerate()
        {
            enable[id] = parse_int(
                line,
                token,
                &format!("enable flag of servo ID {id}"),
                0,
                1,
                "",
            )? == 1;
        }
        let (line, types) = self.expect_key("motor_type")?;
        let mut motor_types = [0u8; MTN_SERVO_COUNT];
        for (id, token) in tokens_exact::<MTN_SERVO_COUNT>(line, types, "motor_type")?
            .into_iter()
            .enumerate()
        {
            motor_types[id] = parse_int(
                line,
                token,
                &format!("motor_type of servo ID {id}"),
                0,
                255,
                "",
            )? as u8;
        }

        let mut pages = Vec::new();
        let mut play_param_lines = Vec::new();
        while let Some(&(line, text)) = self.lines.get(self.cursor) {
            if text.trim() == "page_begin" {
                if pages.len() == MAX_PAGES {
                    return Err(HardwareError::out_of_range(
                        "page_count",
                        (MAX_PAGES + 1) as f64,
                        0.0,
                        MAX_PAGES as f64,
                        "pages",
                    )
                    .at_mtn_line(line));
                }
                self.cursor += 1;
                let (page, play_line) = self.read_page(pages.len() + 1, &enable)?;
                pages.push(page);
                play_param_lines.push(play_line);
            } else if self.cursor + 1 == self.lines.len() && is_trailer(text) {
                self.cursor += 1;
            } else {
                return Err(malformed(
                    line,
                    format!("expected page_begin, found {text:?}"),
                ));
            }
        }
        for (index, (page, &line)) in pages.iter().zip(&play_param_lines).enumerate() {
            check_page_refs(index + 1, page, pages.len()).map_err(|err| err.at_mtn_line(line))?;
        }
        let last_line = self.lines.last().map_or(1, |&(line, _)| line);
        Motion::new(enable, motor_types, pages).map_err(|err| err.at_mtn_line(last_line))
    }

    /// Reads one page after its `page_begin`; returns it and the line of its `play_param`.
    fn read_page(
        &mut self,
        page_number: usize,
        enable: &[bool; MTN_SERVO_COUNT],
    ) -> Result<(Page, usize), HardwareError> {
        let (_, name) = self.expect_key("name")?;
        let mut page = Page::new(name, Vec::new());

        let (line, levels) = self.expect_key("compliance")?;
        for (id, token) in tokens_exact::<MTN_SERVO_COUNT>(line, levels, "compliance")?
            .into_iter()
            .enumerate()
        {
            page.compliance[id] = parse_int(
                line,
                token,
                &format!("page {page_number} compliance of servo ID {id}"),
                i64::from(MIN_SOFTNESS),
                i64::from(MAX_SOFTNESS),
                "levels",
            )? as u8;
        }

        let (play_line, play) = self.expect_key("play_param")?;
        let [next, exit, repeat, speed_rate, inertial_force] =
            tokens_exact::<5>(play_line, play, "play_param")?;
        let field = |what: &str| format!("page {page_number} {what}");
        page.next = parse_int(play_line, next, &field("next"), 0, 255, "page number")? as u8;
        page.exit = parse_int(play_line, exit, &field("exit"), 0, 255, "page number")? as u8;
        page.repeat = parse_int(play_line, repeat, &field("repeat"), 1, 255, "plays")? as u8;
        page.speed_rate = parse_f64(play_line, speed_rate, &field("speed_rate"))?;
        page.inertial_force = parse_int(
            play_line,
            inertial_force,
            &field("inertial_force"),
            0,
            i64::from(MAX_INERTIAL_FORCE),
            "",
        )? as u8;
        check_play(page_number, &page).map_err(|err| err.at_mtn_line(play_line))?;

        loop {
            let Some(&(line, text)) = self.lines.get(self.cursor) else {
                return Err(malformed(
                    self.end_line,
                    "unexpected end of file, expected page_end".into(),
                ));
            };
            self.cursor += 1;
            if text.trim() == "page_end" {
                return Ok((page, play_line));
            }
            let Some(values) = text.strip_prefix("step=") else {
                return Err(malformed(
                    line,
                    format!("expected step= or page_end, found {text:?}"),
                ));
            };
            check_step_count(page_number, page.steps.len() + 1)
                .map_err(|err| err.at_mtn_line(line))?;
            let step_number = page.steps.len() + 1;
            page.steps
                .push(read_step(line, values, page_number, step_number, enable)?);
        }
    }

    /// The value after `key=` on the next line.
    fn expect_key(&mut self, key: &str) -> Result<(usize, &'a str), HardwareError> {
        let Some(&(line, text)) = self.lines.get(self.cursor) else {
            return Err(malformed(
                self.end_line,
                format!("unexpected end of file, expected {key}="),
            ));
        };
        self.cursor += 1;
        text.strip_prefix(key)
            .and_then(|rest| rest.strip_prefix('='))
            .map(|value| (line, value))
            .ok_or_else(|| malformed(line, format!("expected {key}=..., found {text:?}")))
    }
}

/// Parses `<26 positions> <pause_s> <time_s>`.
fn read_step(
    line: usize,
    values: &str,
    page_number: usize,
    step_number: usize,
    enable: &[bool; MTN_SERVO_COUNT],
) -> Result<Step, HardwareError> {
    let tokens = tokens_exact::<{ MTN_SERVO_COUNT + 2 }>(line, values, "step")?;
    let mut positions = [None; MTN_SERVO_COUNT];
    for (id, (&token, &enabled)) in tokens.iter().zip(enable).enumerate() {
        let field = format!("page {page_number} step {step_number} position of servo ID {id}");
        if enabled {
            let ticks = parse_int(line, token, &field, 0, i64::from(TICKS_MAX), "ticks")?;
            positions[id] = Some(Ticks::new(ticks as u16).map_err(|err| err.at_mtn_line(line))?);
        } else {
            // A disabled servo's value is ignored, but it must still be an integer.
            parse_int(line, token, &field, i64::MIN, i64::MAX, "ticks")?;
        }
    }
    let pause_s = parse_f64(line, tokens[MTN_SERVO_COUNT], "step pause_s")?;
    let time_s = parse_f64(line, tokens[MTN_SERVO_COUNT + 1], "step time_s")?;
    Step::from_seconds(positions, pause_s, time_s).map_err(|err| err.at_mtn_line(line))
}

fn malformed(line: usize, reason: String) -> HardwareError {
    HardwareError::MalformedMtn { line, reason }
}

/// A trailer token: a short line with no `=` (real files end with one).
fn is_trailer(text: &str) -> bool {
    !text.contains('=') && text.trim().chars().count() <= MAX_TRAILER_CHARS
}

/// Splits `values` on whitespace into exactly `N` tokens.
fn tokens_exact<'t, const N: usize>(
    line: usize,
    values: &'t str,
    key: &str,
) -> Result<[&'t str; N], HardwareError> {
    let tokens: Vec<&str> = values.split_whitespace().collect();
    let count = tokens.len();
    tokens
        .try_into()
        .map_err(|_| malformed(line, format!("{key}= needs {N} values, found {count}")))
}

/// Parses an integer token and checks it lies in `min..=max` (in `unit`).
fn parse_int(
    line: usize,
    token: &str,
    field: &str,
    min: i64,
    max: i64,
    unit: &'static str,
) -> Result<i64, HardwareError> {
    let value: i64 = token
        .parse()
        .map_err(|_| malformed(line, format!("{field}: {token:?} is not an integer")))?;
    if (min..=max).contains(&value) {
        Ok(value)
    } else {
        Err(
            HardwareError::out_of_range(field, value as f64, min as f64, max as f64, unit)
                .at_mtn_line(line),
        )
    }
}

/// Parses a real-number token.
fn parse_f64(line: usize, token: &str, field: &str) -> Result<f64, HardwareError> {
    token
        .parse()
        .map_err(|_| malformed(line, format!("{field}: {token:?} is not a number")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_units_print_exactly() {
        assert_eq!(StepTime::from_units(9).unwrap().seconds(), 0.072);
        assert_eq!(StepTime::from_units(255).unwrap().seconds(), 2.04);
        assert_eq!(
            format!("{:.3}", StepTime::from_units(9).unwrap().seconds()),
            "0.072"
        );
    }

    #[test]
    fn reader_reports_line_of_bad_step() {
        let motion = Motion::for_servos(
            &[1],
            vec![Page::new(
                "a",
                vec![Step::from_ids(&[(1, Ticks::CENTER)], 0.0, 0.1).unwrap()],
            )],
        )
        .unwrap();
        let text = motion.to_mtn_string().replace(" 512 ", " 1024 ");
        let err = Motion::from_mtn_str(&text).unwrap_err();
        match &err {
            HardwareError::MtnValue { line, .. } => assert_eq!(*line, 9, "{err}"),
            other => panic!("unexpected error {other}"),
        }
        assert!(err.to_string().contains("position of servo ID 1"), "{err}");
    }
}
