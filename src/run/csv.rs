//! The trajectory as CSV: named columns with units in the header, one row per sample.
//!
//! Every number is written in its shortest round-trip form (zmij, the formatter
//! serde_json uses: `1e-7` rather than `0.0000001`), so that `replay` reads back exactly
//! the values that were flown; the last column, `limit_active`, is `0` or `1`.
//!
//! [`CsvWriter`] formats on the caller's thread. [`record`], used by
//! [`super::run_any`], moves the formatting to a second thread: the step loop copies
//! each sample's numbers into a block of [`BLOCK_ROWS`] rows and hands full blocks over
//! a bounded channel to the formatting thread, which sends them back as text; the step
//! thread writes the text in file order (block by block, so the writer need not be
//! `Send`). When [`BLOCKS_IN_FLIGHT`] blocks are out (the formatting thread is behind),
//! the step thread formats the next block itself instead of waiting, so that the two
//! cores share the formatting; a small reorder queue keeps the blocks in order. Both
//! threads format with the same function ([`format_rows`]), so the bytes do not depend
//! on who formatted a row. A write error stops the run with that error; after any other
//! run error (a divergence) the rows before it are all written, each whole.

use super::Observer;
use crate::closed_loop::Outputs;
use crate::dynamics::State;
use crate::error::{Error, Result};
use std::collections::VecDeque;
use std::io::Write;
use std::sync::mpsc::{Receiver, SyncSender, TryRecvError, TrySendError, sync_channel};

/// Rows per block handed to the formatting thread: 256 rows of 4 rotors are 58 kB of
/// numbers, which stays in a core's L2 cache, and the channel is used about 40 times
/// in a 10 s run at 1 ms.
pub const BLOCK_ROWS: usize = 256;

/// Most blocks out at the formatting thread; with this many out, the step thread formats
/// the next block itself. Four absorb a hiccup of either thread and bound the memory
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

/// Formats whole rows of `width` numbers each (the last the `limit_active` flag) into
/// `text`, one line per row.
pub fn format_rows(values: &[f64], width: usize, text: &mut Vec<u8>) {
    let mut buf = zmij::Buffer::new();
    for row in values.chunks_exact(width) {
        let (flag, numbers) = row.split_last().unwrap_or((&0.0, &[]));
        for (i, v) in numbers.iter().enumerate() {
            if i > 0 {
                text.push(b',');
            }
            text.extend_from_slice(buf.format(*v).as_bytes());
        }
        text.extend_from_slice(if *flag != 0.0 { b",1\n" } else { b",0\n" });
    }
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
/// text; both buffers travel back to be reused.
struct Block {
    seq: u64,
    numbers: Vec<f64>,
    text: Vec<u8>,
}

/// The formatting thread: formats each block it receives and sends it back, in order.
fn formatter(width: usize, work: Receiver<Block>, done: SyncSender<Block>) {
    for mut block in work {
        block.text.clear();
        format_rows(&block.numbers, width, &mut block.text);
        if done.send(block).is_err() {
            return;
        }
    }
}

/// The step thread's end of the CSV: an [`Observer`] that fills blocks of rows, hands
/// them to the formatting thread (or formats one itself when [`BLOCKS_IN_FLIGHT`] are
/// out), and writes the formatted blocks to the output in file order.
pub struct CsvRows<'w, const R: usize> {
    out: &'w mut dyn Write,
    path: &'w str,
    work: SyncSender<Block>,
    done: Receiver<Block>,
    /// The block being filled.
    block: Block,
    /// Emptied blocks, to reuse.
    spare: Vec<Block>,
    /// Blocks this thread formatted, waiting for their turn (in file order).
    ready: VecDeque<Block>,
    /// Blocks at the formatting thread, and the most there may be.
    out_there: usize,
    in_flight: usize,
    /// Blocks this thread formatted itself.
    formatted_here: usize,
    next_seq: u64,
    next_write: u64,
    header_done: bool,
}

impl<const R: usize> CsvRows<'_, R> {
    fn fresh(&mut self) -> Block {
        let mut b = self.spare.pop().unwrap_or_else(|| Block {
            seq: 0,
            numbers: Vec::with_capacity(BLOCK_ROWS * row_width(R)),
            text: Vec::new(),
        });
        b.numbers.clear();
        b.seq = self.next_seq;
        self.next_seq += 1;
        b
    }

    fn write(&mut self, block: Block) -> Result<()> {
        self.next_write += 1;
        let result = self
            .out
            .write_all(&block.text)
            .map_err(|e| io_error(self.path, &e));
        self.spare.push(block);
        result
    }

    /// Writes every formatted block whose turn it is; with `wait`, until all are
    /// written.
    fn pump(&mut self, wait: bool) -> Result<()> {
        loop {
            if self.ready.front().is_some_and(|b| b.seq == self.next_write) {
                let block = self.ready.pop_front().unwrap_or_else(|| unreachable!());
                self.write(block)?;
                continue;
            }
            if self.out_there == 0 {
                return Ok(());
            }
            let block = if wait {
                self.done.recv().map_err(|_| stopped())?
            } else {
                match self.done.try_recv() {
                    Ok(b) => b,
                    Err(TryRecvError::Empty) => return Ok(()),
                    Err(TryRecvError::Disconnected) => return Err(stopped()),
                }
            };
            self.out_there -= 1;
            if block.seq != self.next_write {
                return Err(Error::internal(format!(
                    "CSV block {} came back when block {} was due",
                    block.seq, self.next_write
                )));
            }
            self.write(block)?;
        }
    }

    /// Hands the full block on: to the formatting thread, or formatted here when
    /// [`BLOCKS_IN_FLIGHT`] are out already; then writes what is due.
    fn hand_on(&mut self) -> Result<()> {
        let next = self.fresh();
        let mut block = std::mem::replace(&mut self.block, next);
        if self.out_there < self.in_flight {
            match self.work.try_send(block) {
                Ok(()) => self.out_there += 1,
                Err(TrySendError::Full(_) | TrySendError::Disconnected(_)) => {
                    return Err(stopped());
                }
            }
        } else {
            block.text.clear();
            format_rows(&block.numbers, row_width(R), &mut block.text);
            self.ready.push_back(block);
            self.formatted_here += 1;
        }
        self.pump(false)
    }

    /// The number of blocks the step thread formatted itself so far.
    pub fn formatted_here(&self) -> usize {
        self.formatted_here
    }

    /// Writes the last, partial block and everything still out, then flushes.
    fn finish(&mut self) -> Result<()> {
        if !self.block.numbers.is_empty() {
            self.hand_on()?;
        }
        self.pump(true)?;
        self.out.flush().map_err(|e| io_error(self.path, &e))
    }
}

fn stopped() -> Error {
    Error::internal("the CSV formatting thread stopped")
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

/// [`record`] with at most `in_flight` blocks out at the formatting thread (0: the step
/// thread formats every block; the bytes are the same for any value).
pub fn record_with<const R: usize, T>(
    out: &mut dyn Write,
    path: &str,
    in_flight: usize,
    body: impl FnOnce(&mut CsvRows<'_, R>) -> Result<T>,
) -> Result<T> {
    let (work_tx, work_rx) = sync_channel(in_flight.max(1));
    let (done_tx, done_rx) = sync_channel(in_flight.max(1));
    std::thread::scope(|scope| {
        std::thread::Builder::new()
            .name("quadspec-csv".into())
            .spawn_scoped(scope, move || formatter(row_width(R), work_rx, done_tx))
            .map_err(|e| Error::Io {
                path: path.to_string(),
                message: format!("cannot start the CSV formatting thread: {e}"),
            })?;
        let mut rows = CsvRows::<R> {
            out,
            path,
            work: work_tx,
            done: done_rx,
            block: Block {
                seq: 0,
                numbers: Vec::with_capacity(BLOCK_ROWS * row_width(R)),
                text: Vec::new(),
            },
            spare: Vec::new(),
            ready: VecDeque::new(),
            out_there: 0,
            in_flight,
            formatted_here: 0,
            next_seq: 1,
            next_write: 0,
            header_done: false,
        };
        let result = body(&mut rows);
        let finished = match &result {
            // A write error stopped the run: the output is broken, write no more.
            Err(Error::Io { path: p, .. }) if p == path => Ok(()),
            _ => rows.finish(),
        };
        // Dropping `rows` closes the work channel: the formatting thread ends, and the
        // scope joins it.
        drop(rows);
        let value = result?;
        finished.map(|()| value)
    })
}
