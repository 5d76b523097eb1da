//! The trajectory as CSV: named columns with units in the header, one row per sample.
//!
//! Every number is written in its shortest round-trip form (zmij, the formatter
//! serde_json uses: `1e-7` rather than `0.0000001`), so that `replay` reads back exactly
//! the values that were flown; the last column, `limit_active`, is `0` or `1`.
//!
//! [`CsvWriter`] formats on the caller's thread. [`record`], used by
//! [`super::run_any`], moves the formatting to a second thread: the step loop copies
//! each sample's numbers into a block of [`BLOCK_ROWS`] rows and puts full blocks on a
//! shelf that the formatting thread takes them from, oldest first, and puts them back
//! formatted; the step thread writes the text in file order (block by block, so the
//! writer need not be `Send`). When more than [`BLOCKS_IN_FLIGHT`] blocks wait (the
//! formatting thread is behind, or not running because the cores are busy), the step
//! thread takes the oldest one and formats it itself instead of waiting, and at the end
//! it formats whatever is still waiting: the two threads share the formatting, and the
//! step thread never waits for more than the one block the other is formatting. Both
//! threads format with the same function ([`format_rows`]), so the bytes do not depend
//! on who formatted a row. A write error stops the run with that error; after any other
//! run error (a divergence) the rows before it are all written, each whole.

use super::Observer;
use crate::closed_loop::Outputs;
use crate::dynamics::State;
use crate::error::{Error, Result};
use std::collections::VecDeque;
use std::io::Write;
use std::sync::{Condvar, Mutex, MutexGuard, PoisonError};

/// Rows per block handed to the formatting thread: 256 rows of 4 rotors are 58 kB of
/// numbers, which stays in a core's L2 cache, and the channel is used about 40 times
/// in a 10 s run at 1 ms.
pub const BLOCK_ROWS: usize = 256;

/// Most full blocks left waiting for the formatting thread; with more, the step thread
/// formats the oldest itself. Four absorb a hiccup of either thread and bound the memory
/// (about 0.8 MB of numbers and text for 4 rotors).
pub const BLOCKS_IN_FLIGHT: usize = 4;

/// The numbers of one row for `rotors` rotors (the `limit_active` flag counted as one).
pub fn row_width(rotors: usize) -> usize {
    1 + 3 + 3 + 4 + 3 + 3 + rotors + 7 + 1
}

/// The header for `rotors` rotors (without the newline).
pub fn header(rotors: usize) -> String {
    let mut h = String::from(
        "t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,qw,qx,qy,qz,roll_deg,pitch_deg,yaw_deg,p_rad_s,q_rad_s,r_rad_s",
    );
    for i in 1..=rotors {
        h.push_str(&format!(",omega_{i}_rad_s"));
    }
    h.push_str(",omega_r_rad_s,power_w,energy_j,u1_n,u2_nm,u3_nm,u4_nm,limit_active");
    h
}

/// Appends the [`row_width`] numbers of one sample to `row`, in the header's order;
/// the last is the `limit_active` flag (0 or 1).
pub fn push_row<const R: usize>(row: &mut Vec<f64>, t: f64, x: &State<R>, out: &Outputs<R>) {
    let u = out.command;
    row.push(t);
    row.extend_from_slice(x.position.as_slice());
    row.extend_from_slice(x.velocity.as_slice());
    row.extend_from_slice(x.quaternion.as_slice());
    row.extend(out.euler.iter().map(|e| e.to_degrees()));
    row.extend_from_slice(x.body_rates.as_slice());
    row.extend_from_slice(out.speeds.as_slice());
    row.extend_from_slice(&[out.omega_r, out.power, x.energy, u[0], u[1], u[2], u[3]]);
    row.push(if out.mix.saturated { 1.0 } else { 0.0 });
}

/// The longest text of one number: zmij's (a sign, 17 digits, the point and an
/// exponent such as `e-308` fit in its 24-byte buffer).
const NUMBER_MAX: usize = 24;

/// Formats whole rows of `width` numbers each (the last the `limit_active` flag) into
/// `text`, one line per row: each number in zmij's shortest round-trip form, the
/// numbers separated by commas.
///
/// Each row is written into room reserved for its longest text and cut to its length
/// after, each number's text copied in fixed-size pieces (`put`), and only once the
/// next number has been formatted (into a second buffer): zmij writes a text with
/// stores of several widths, and a load that reads them back at once waits for them
/// to reach the cache (they cannot be forwarded to it). Copying each text at once
/// with a call (`extend_from_slice`) cost a quarter of the formatting.
pub fn format_rows(values: &[f64], width: usize, text: &mut Vec<u8>) {
    let (mut even, mut odd) = (zmij::Buffer::new(), zmij::Buffer::new());
    // Every number and its comma, then the flag and the newline.
    let room = width * (NUMBER_MAX + 1) + 1;
    for row in values.chunks_exact(width) {
        let (flag, numbers) = row.split_last().unwrap_or((&0.0, &[]));
        let start = text.len();
        text.resize(start + room, 0);
        let line = &mut text[start..];
        let mut at = 0;
        let mut field = |line: &mut [u8], s: &str| {
            at = put(line, at, s.as_bytes());
            line[at] = b',';
            at += 1;
        };
        // Numbers 0, 2, 4, ... in `even`, 1, 3, 5, ... in `odd`: each copied after
        // the next one is formatted.
        let mut rest = numbers.iter();
        let mut pending = rest.next().map(|v| even.format(*v));
        while let Some(p) = pending {
            let next = rest.next().map(|v| odd.format(*v));
            field(line, p);
            pending = rest.next().map(|v| even.format(*v));
            if let Some(q) = next {
                field(line, q);
            }
        }
        line[at] = if *flag != 0.0 { b'1' } else { b'0' };
        line[at + 1] = b'\n';
        text.truncate(start + at + 2);
    }
}

/// Copies `s` (at most [`NUMBER_MAX`] bytes) into `line` at `at`, which has room for
/// [`NUMBER_MAX`] bytes there, and returns the end: in two or three pieces of 8 bytes
/// (the last overlapping the one before) or two of 4, so that no copy has a length
/// known only at run time; shorter texts byte by byte.
#[inline(always)]
fn put(line: &mut [u8], at: usize, s: &[u8]) -> usize {
    let n = s.len();
    let end = at + n;
    if n >= 8 {
        line[at..at + 8].copy_from_slice(&s[..8]);
        if n > 16 {
            line[at + 8..at + 16].copy_from_slice(&s[8..16]);
        }
        line[end - 8..end].copy_from_slice(&s[n - 8..]);
    } else if n >= 4 {
        line[at..at + 4].copy_from_slice(&s[..4]);
        line[end - 4..end].copy_from_slice(&s[n - 4..]);
    } else {
        for (d, c) in line[at..end].iter_mut().zip(s) {
            *d = *c;
        }
    }
    end
}

fn io_error(path: &str, e: &std::io::Error) -> Error {
    Error::Io {
        path: path.to_string(),
        message: e.to_string(),
    }
}

/// Writes the trajectory as CSV on the caller's thread.
pub struct CsvWriter<W: Write> {
    out: W,
    path: String,
    header_done: bool,
    /// The row's numbers and text (kept to reuse their allocations).
    row: Vec<f64>,
    text: Vec<u8>,
}

impl<W: Write> CsvWriter<W> {
    /// A writer to `out`; `path` names it in error messages.
    pub fn new(out: W, path: impl Into<String>) -> Self {
        CsvWriter {
            out,
            path: path.into(),
            header_done: false,
            row: Vec::with_capacity(64),
            text: Vec::with_capacity(1024),
        }
    }

    /// Flushes the output.
    pub fn finish(mut self) -> Result<()> {
        self.out.flush().map_err(|e| io_error(&self.path, &e))
    }

    /// The header for `rotors` rotors (see [`header`]).
    pub fn header(rotors: usize) -> String {
        header(rotors)
    }
}

impl<const R: usize, W: Write> Observer<R> for CsvWriter<W> {
    /// One row, assembled in a reused buffer and written with one call (a call per
    /// number cost as much as the formatting).
    fn observe(&mut self, t: f64, x: &State<R>, out: &Outputs<R>) -> Result<()> {
        self.text.clear();
        if !self.header_done {
            self.text.extend_from_slice(header(R).as_bytes());
            self.text.push(b'\n');
            self.header_done = true;
        }
        self.row.clear();
        push_row(&mut self.row, t, x, out);
        format_rows(&self.row, row_width(R), &mut self.text);
        self.out
            .write_all(&self.text)
            .map_err(|e| io_error(&self.path, &e))
    }
}

/// A block of whole rows: its place in the file, its numbers and (once formatted) its
/// text; both buffers are reused.
struct Block {
    seq: u64,
    numbers: Vec<f64>,
    text: Vec<u8>,
}

impl Block {
    /// An empty block with room for [`BLOCK_ROWS`] rows of `width` numbers and their
    /// text (about 20 bytes a number, and the room [`format_rows`] reserves for the
    /// last row).
    fn with_room(width: usize) -> Self {
        Block {
            seq: 0,
            numbers: Vec::with_capacity(BLOCK_ROWS * width),
            text: Vec::with_capacity(BLOCK_ROWS * width * 20 + width * (NUMBER_MAX + 1) + 1),
        }
    }

    fn format(&mut self, width: usize) {
        self.text.clear();
        format_rows(&self.numbers, width, &mut self.text);
    }
}

/// The blocks between the two threads.
#[derive(Default)]
struct Shelf {
    /// Full blocks not yet taken, in file order.
    waiting: VecDeque<Block>,
    /// Blocks the formatting thread has formatted.
    formatted: Vec<Block>,
    /// True while the formatting thread holds a block.
    busy: bool,
    /// Set by the step thread: no more blocks will come.
    closed: bool,
    /// Set when the formatting thread has ended (also by a panic).
    gone: bool,
}

/// The shelf and its two signals: work for the formatting thread, a formatted block
/// for the step thread.
#[derive(Default)]
struct Queue {
    shelf: Mutex<Shelf>,
    work: Condvar,
    formatted: Condvar,
}

impl Queue {
    fn lock(&self) -> MutexGuard<'_, Shelf> {
        // The lock is held for a few moves only, none of which can panic.
        self.shelf.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

/// Marks the formatting thread gone when it ends, normally or not.
struct Gone<'a>(&'a Queue);

impl Drop for Gone<'_> {
    fn drop(&mut self) {
        self.0.lock().gone = true;
        self.0.formatted.notify_all();
    }
}

/// The formatting thread: takes the oldest waiting block, formats it, puts it back.
fn formatter(queue: &Queue, width: usize) {
    let _gone = Gone(queue);
    loop {
        let mut block = {
            let mut shelf = queue.lock();
            loop {
                if let Some(b) = shelf.waiting.pop_front() {
                    shelf.busy = true;
                    break b;
                }
                if shelf.closed {
                    return;
                }
                shelf = queue
                    .work
                    .wait(shelf)
                    .unwrap_or_else(PoisonError::into_inner);
            }
        };
        block.format(width);
        let mut shelf = queue.lock();
        shelf.formatted.push(block);
        shelf.busy = false;
        drop(shelf);
        queue.formatted.notify_one();
    }
}

/// The step thread's end of the CSV: an [`Observer`] that fills blocks of rows, puts
/// them on the shelf for the formatting thread (taking the oldest one back to format
/// itself when more than `in_flight` wait), and writes the formatted blocks to the
/// output in file order.
pub struct CsvRows<'w, const R: usize> {
    out: &'w mut dyn Write,
    path: &'w str,
    queue: &'w Queue,
    /// The block being filled.
    block: Block,
    /// Emptied blocks, to reuse.
    spare: Vec<Block>,
    /// Formatted blocks waiting for their turn to be written.
    ready: Vec<Block>,
    /// The most blocks left waiting for the formatting thread.
    in_flight: usize,
    /// Blocks this thread formatted itself.
    formatted_here: usize,
    next_seq: u64,
    next_write: u64,
    header_done: bool,
}

impl<'w, const R: usize> CsvRows<'w, R> {
    /// The step thread's end, with an empty first block, writing to `out`.
    fn new(out: &'w mut dyn Write, path: &'w str, queue: &'w Queue, in_flight: usize) -> Self {
        CsvRows {
            out,
            path,
            queue,
            block: Block::with_room(row_width(R)),
            spare: Vec::new(),
            ready: Vec::new(),
            in_flight,
            formatted_here: 0,
            next_seq: 1,
            next_write: 0,
            header_done: false,
        }
    }

    fn fresh(&mut self) -> Block {
        let mut b = self
            .spare
            .pop()
            .unwrap_or_else(|| Block::with_room(row_width(R)));
        b.numbers.clear();
        b.seq = self.next_seq;
        self.next_seq += 1;
        b
    }

    /// Writes the ready blocks whose turn it is.
    fn write_due(&mut self) -> Result<()> {
        while let Some(i) = self.ready.iter().position(|b| b.seq == self.next_write) {
            let block = self.ready.swap_remove(i);
            self.next_write += 1;
            let result = self
                .out
                .write_all(&block.text)
                .map_err(|e| io_error(self.path, &e));
            self.spare.push(block);
            result?;
        }
        Ok(())
    }

    /// Puts the full block on the shelf, takes the oldest waiting one back to format
    /// here when more than `in_flight` wait, and writes what is due.
    fn hand_on(&mut self) -> Result<()> {
        let next = self.fresh();
        let block = std::mem::replace(&mut self.block, next);
        let taken = {
            let mut shelf = self.queue.lock();
            shelf.waiting.push_back(block);
            self.ready.append(&mut shelf.formatted);
            if shelf.waiting.len() > self.in_flight {
                shelf.waiting.pop_front()
            } else {
                None
            }
        };
        self.queue.work.notify_one();
        if let Some(mut b) = taken {
            b.format(row_width(R));
            self.formatted_here += 1;
            self.ready.push(b);
        }
        self.write_due()
    }

    /// The number of blocks the step thread formatted itself so far.
    pub fn formatted_here(&self) -> usize {
        self.formatted_here
    }

    /// Writes the last, partial block and every block still out (formatting here those
    /// the formatting thread has not taken), then flushes.
    fn finish(&mut self) -> Result<()> {
        if !self.block.numbers.is_empty() {
            let next = self.fresh();
            let last = std::mem::replace(&mut self.block, next);
            self.queue.lock().waiting.push_back(last);
        }
        loop {
            let taken = {
                let mut shelf = self.queue.lock();
                loop {
                    self.ready.append(&mut shelf.formatted);
                    if let Some(b) = shelf.waiting.pop_front() {
                        break Some(b);
                    }
                    if !shelf.busy {
                        break None;
                    }
                    if shelf.gone {
                        return Err(Error::internal(
                            "the CSV formatting thread ended holding a block",
                        ));
                    }
                    shelf = self
                        .queue
                        .formatted
                        .wait(shelf)
                        .unwrap_or_else(PoisonError::into_inner);
                }
            };
            match taken {
                Some(mut b) => {
                    b.format(row_width(R));
                    self.formatted_here += 1;
                    self.ready.push(b);
                }
                None => break,
            }
            self.write_due()?;
        }
        self.write_due()?;
        if self.next_write != self.next_seq - 1 {
            return Err(Error::internal(format!(
                "CSV blocks lost: {} of {} written",
                self.next_write,
                self.next_seq - 1
            )));
        }
        self.out.flush().map_err(|e| io_error(self.path, &e))
    }
}

impl<const R: usize> Observer<R> for CsvRows<'_, R> {
    fn observe(&mut self, t: f64, x: &State<R>, out: &Outputs<R>) -> Result<()> {
        if !self.header_done {
            self.header_done = true;
            let mut h = header(R).into_bytes();
            h.push(b'\n');
            self.out
                .write_all(&h)
                .map_err(|e| io_error(self.path, &e))?;
        }
        push_row(&mut self.block.numbers, t, x, out);
        if self.block.numbers.len() >= BLOCK_ROWS * row_width(R) {
            self.hand_on()?;
        }
        Ok(())
    }
}

/// Runs `body` with a [`CsvRows`] observer whose rows a second thread formats, written
/// to `out` (`path` names it in errors) in order, and returns `body`'s result. The run's
/// own error comes first (a write error stops the run: it is one), then an error
/// writing the rest or flushing; after a run error the rows before it are written.
pub fn record<const R: usize, T>(
    out: &mut dyn Write,
    path: &str,
    body: impl FnOnce(&mut CsvRows<'_, R>) -> Result<T>,
) -> Result<T> {
    record_with(out, path, BLOCKS_IN_FLIGHT, body)
}

/// [`record`] with at most `in_flight` blocks left waiting for the formatting thread
/// (0: the step thread formats every block; the bytes are the same for any value).
pub fn record_with<const R: usize, T>(
    out: &mut dyn Write,
    path: &str,
    in_flight: usize,
    body: impl FnOnce(&mut CsvRows<'_, R>) -> Result<T>,
) -> Result<T> {
    let queue = Queue::default();
    std::thread::scope(|scope| {
        std::thread::Builder::new()
            .name("quadspec-csv".into())
            .spawn_scoped(scope, || formatter(&queue, row_width(R)))
            .map_err(|e| Error::Io {
                path: path.to_string(),
                message: format!("cannot start the CSV formatting thread: {e}"),
            })?;
        // Ends the formatting thread when this scope ends, however it ends.
        struct Close<'a>(&'a Queue);
        impl Drop for Close<'_> {
            fn drop(&mut self) {
                self.0.lock().closed = true;
                self.0.work.notify_all();
            }
        }
        let _close = Close(&queue);
        let mut rows = CsvRows::<R>::new(out, path, &queue, in_flight);
        let result = body(&mut rows);
        let finished = match &result {
            // A write error stopped the run: the output is broken, write no more.
            Err(Error::Io { path: p, .. }) if p == path => Ok(()),
            _ => rows.finish(),
        };
        let value = result?;
        finished.map(|()| value)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `count` rows of four rotors, every number `value`, into the block being filled.
    fn fill(rows: &mut CsvRows<'_, 4>, value: f64, count: usize) {
        let numbers = std::iter::repeat_n(value, count * row_width(4));
        rows.block.numbers.extend(numbers);
    }

    /// The CSV text of `count` such rows for each `(value, count)`, in order.
    fn text_of(runs: &[(f64, usize)]) -> Vec<u8> {
        let width = row_width(4);
        let mut text = Vec::new();
        for &(value, count) in runs {
            format_rows(&vec![value; count * width], width, &mut text);
        }
        text
    }

    #[test]
    fn a_row_ends_with_its_limit_flag_as_1_or_0() {
        // Two rows of three numbers, the last the flag: set on the first, clear on the
        // second. The numbers read back exactly (shortest round-trip digits).
        let values = [0.1, -2.5e-7, 1.0, 3.0, 1e300, 0.0];
        let mut text = Vec::new();
        format_rows(&values, 3, &mut text);
        let text = String::from_utf8(text).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 2, "{text}");
        for (line, row) in lines.iter().zip(values.chunks_exact(3)) {
            let fields: Vec<&str> = line.split(',').collect();
            assert_eq!(fields.len(), 3, "{line}");
            for (f, v) in fields[..2].iter().zip(&row[..2]) {
                assert_eq!(f.parse::<f64>().unwrap(), *v, "{line}");
            }
            assert_eq!(fields[2], if row[2] != 0.0 { "1" } else { "0" }, "{line}");
        }
        assert!(text.ends_with('\n'));
    }

    #[test]
    fn every_number_is_zmijs_text_whatever_its_length() {
        // `put` copies a number's text in pieces chosen by its length: numbers whose
        // texts have every length zmij writes (3 to 24 bytes: "0.0" to a negative
        // 17-digit mantissa with a three-digit exponent), the non-finite ones and
        // both zeros, in rows of three and the flag, are each zmij's text,
        // comma-separated, byte for byte.
        let mut numbers = vec![
            0.0,
            -0.0,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            5e-324,
            -f64::MAX,
            f64::MIN_POSITIVE,
        ];
        let mut x: f64 = -1.234_567_890_123_456_7e-300;
        while x.abs() < 1e300 {
            numbers.extend([x, x.round(), 1.0 / x]);
            x *= -37.0;
        }
        let mut m = 0.0;
        for d in 1..=17 {
            m = m * 10.0 + (d % 10) as f64;
            numbers.extend([m, -m, m / 1e8]);
        }
        let mut buf = zmij::Buffer::new();
        let mut lengths = std::collections::BTreeSet::new();
        let (mut values, mut want) = (Vec::new(), String::new());
        for (k, row) in numbers.chunks(3).enumerate() {
            let flag = k % 2;
            for v in row {
                let t = buf.format(*v);
                lengths.insert(t.len());
                want.push_str(t);
                want.push(',');
            }
            // A short last row is padded with zeros.
            for _ in row.len()..3 {
                want.push_str("0.0,");
            }
            want.push_str(&format!("{flag}\n"));
            values.extend_from_slice(row);
            values.resize(values.len() + 3 - row.len(), 0.0);
            values.push(flag as f64);
        }
        assert_eq!(
            lengths,
            (3..=NUMBER_MAX).collect(),
            "not every length of text is tried"
        );
        let mut text = Vec::new();
        format_rows(&values, 4, &mut text);
        assert_eq!(String::from_utf8(text).unwrap(), want);
    }

    #[test]
    fn the_formatting_thread_formats_the_blocks_handed_to_it() {
        // Eight full blocks handed on with room for all of them on the shelf: the step
        // thread formats none of them, and the formatting thread, given time, takes and
        // formats every one. It needs microseconds a block; the minute's bound is only
        // for a loaded machine.
        const BLOCKS: usize = 8;
        let value = |b: usize| b as f64 + 0.5;
        let mut out = Vec::new();
        let here = record_with::<4, _>(&mut out, "thread", BLOCKS, |rows| {
            for b in 0..BLOCKS {
                fill(rows, value(b), BLOCK_ROWS);
                rows.hand_on()?;
            }
            let start = std::time::Instant::now();
            loop {
                let shelf = rows.queue.lock();
                if shelf.waiting.is_empty() && !shelf.busy {
                    break;
                }
                drop(shelf);
                assert!(
                    start.elapsed() < std::time::Duration::from_secs(60),
                    "the formatting thread has taken no block in a minute"
                );
                std::thread::sleep(std::time::Duration::from_millis(1));
            }
            Ok(rows.formatted_here())
        })
        .unwrap();
        assert_eq!(here, 0);
        let want: Vec<_> = (0..BLOCKS).map(|b| (value(b), BLOCK_ROWS)).collect();
        assert!(
            out == text_of(&want),
            "the blocks are not written whole and in order"
        );
    }

    #[test]
    fn at_most_in_flight_blocks_wait_and_the_step_thread_formats_the_oldest_beyond() {
        // No formatting thread: nothing leaves the shelf but what the step thread takes
        // back. With room for two, the third block handed on sends the oldest back to
        // be formatted here, and so on; at the end every block is written in order.
        const BLOCKS: usize = 5;
        let queue = Queue::default();
        let mut out = Vec::new();
        let mut rows = CsvRows::<4>::new(&mut out, "rows", &queue, 2);
        for k in 1..=BLOCKS {
            fill(&mut rows, k as f64, BLOCK_ROWS);
            rows.hand_on().unwrap();
            assert_eq!(queue.lock().waiting.len(), k.min(2), "after block {k}");
            assert_eq!(
                rows.formatted_here(),
                k.saturating_sub(2),
                "after block {k}"
            );
        }
        rows.finish().unwrap();
        assert_eq!(rows.formatted_here(), BLOCKS);
        let want: Vec<_> = (1..=BLOCKS).map(|k| (k as f64, BLOCK_ROWS)).collect();
        assert!(
            out == text_of(&want),
            "the blocks are not written whole and in order"
        );
    }

    #[test]
    fn after_a_run_error_the_rows_before_it_are_written() {
        // The run stops with an error of its own (here an input file's): the three rows
        // it recorded still reach the CSV, and the run's error is the one returned.
        let mut out = Vec::new();
        let result = record_with::<4, ()>(&mut out, "rows.csv", 0, |rows| {
            fill(rows, 1.5, 3);
            Err(Error::Io {
                path: "input.csv".into(),
                message: "unreadable".into(),
            })
        });
        assert!(matches!(result, Err(Error::Io { ref path, .. }) if path == "input.csv"));
        assert!(
            out == text_of(&[(1.5, 3)]),
            "the rows before the error are lost"
        );
    }

    /// Fails every write, counting the writes and the flushes asked of it.
    #[derive(Default)]
    struct Broken {
        writes: usize,
        flushes: usize,
    }
    impl Write for Broken {
        fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
            self.writes += 1;
            Err(std::io::Error::other("broken pipe"))
        }
        fn flush(&mut self) -> std::io::Result<()> {
            self.flushes += 1;
            Ok(())
        }
    }

    #[test]
    fn after_a_write_error_on_the_csv_nothing_more_is_written() {
        // The first block's write fails and stops the run; the broken output is then
        // left alone: no other write, no flush.
        let mut out = Broken::default();
        let result = record_with::<4, ()>(&mut out, "rows.csv", 0, |rows| {
            for _ in 0..2 {
                fill(rows, 1.5, BLOCK_ROWS);
                rows.hand_on()?;
            }
            Ok(())
        });
        assert!(matches!(result, Err(Error::Io { ref path, .. }) if path == "rows.csv"));
        assert_eq!((out.writes, out.flushes), (1, 0));
    }

    /// Takes every byte and fails to flush, as a full disk or a closed pipe can.
    struct FlushFails;
    impl Write for FlushFails {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            Ok(buf.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Err(std::io::Error::other("device full"))
        }
    }

    #[test]
    fn a_failed_flush_is_an_error_naming_the_output() {
        let w = CsvWriter::new(FlushFails, "out.csv");
        match w.finish() {
            Err(Error::Io { path, message }) => {
                assert_eq!(path, "out.csv");
                assert!(message.contains("device full"), "{message}");
            }
            other => panic!("the flush error is lost: {other:?}"),
        }
    }
}
