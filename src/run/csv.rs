//! The trajectory as CSV: named columns with units in the header, one row per sample.
//!
//! Every number is written in its shortest round-trip form (zmij, the formatter
//! serde_json uses: `1e-7` rather than `0.0000001`), so that `replay` reads back exactly
//! the values that were flown; the last column, `limit_active`, is `0` or `1`.
//!
//! [`CsvWriter`] formats on the caller's thread. [`record`], used by
//! [`super::run_any`], moves the formatting to a second thread: the step loop copies
//! each sample's numbers into a block of [`BLOCK_ROWS`] rows and hands full blocks over
//! a bounded channel ([`BLOCKS_IN_FLIGHT`] blocks) to the writer thread, which formats
//! and writes them in order. When the channel is full (the writer is behind), the step
//! thread formats that block itself and passes the text on instead of waiting, so that
//! the two cores share the formatting. Both threads format with the same function
//! ([`format_rows`]), so the bytes do not depend on who formatted a row. A write error
//! stops the run at the next block with that error; the rows before a run error
//! (divergence) are all written, each whole.

use super::Observer;
use crate::closed_loop::Outputs;
use crate::dynamics::State;
use crate::error::{Error, Result};
use std::io::Write;
use std::sync::mpsc::{Receiver, SyncSender, TryRecvError, TrySendError, sync_channel};

/// Rows per block handed to the writer thread: 256 rows of 4 rotors are 58 kB of
/// numbers, which stays in a core's L2 cache, and the channel is used about 40 times
/// in a 10 s run at 1 ms.
pub const BLOCK_ROWS: usize = 256;

/// Blocks the channel to the writer thread holds before the step thread formats a
/// block itself: enough to absorb a hiccup of either thread, bounded memory.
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

/// What travels to the writer thread, in order.
enum Block {
    /// Whole rows of numbers, to format.
    Numbers(Vec<f64>),
    /// Text formatted already (the header, or rows the step thread formatted).
    Text(Vec<u8>),
}

/// The writer thread's account of its work: its first write error, if any.
struct WriterEnd {
    error: Option<Error>,
}

/// The writer thread: formats and writes blocks in arrival order, hands each emptied
/// block back, stops at the first write error.
fn writer(
    out: &mut (dyn Write + Send),
    path: &str,
    width: usize,
    blocks: Receiver<Block>,
    spent: SyncSender<Block>,
) -> WriterEnd {
    let mut text = Vec::with_capacity(BLOCK_ROWS * width * 24);
    for block in blocks {
        let result = match &block {
            Block::Numbers(values) => {
                text.clear();
                format_rows(values, width, &mut text);
                out.write_all(&text)
            }
            Block::Text(t) => out.write_all(t),
        };
        if let Err(e) = result {
            return WriterEnd {
                error: Some(io_error(path, &e)),
            };
        }
        // The step thread may have finished already: then the block is dropped.
        let _ = spent.try_send(block);
    }
    WriterEnd {
        error: out.flush().err().map(|e| io_error(path, &e)),
    }
}

/// The step thread's end of the CSV: an [`Observer`] that fills blocks and hands them
/// to the writer thread (see the module docs).
pub struct CsvRows<const R: usize> {
    blocks: SyncSender<Block>,
    spent: Receiver<Block>,
    numbers: Vec<f64>,
    text: Vec<u8>,
    header_done: bool,
    /// True once the writer thread has stopped (a write error).
    stopped: bool,
}

impl<const R: usize> CsvRows<R> {
    fn fresh_numbers(&mut self) -> Vec<f64> {
        loop {
            match self.spent.try_recv() {
                Ok(Block::Numbers(mut v)) => {
                    v.clear();
                    return v;
                }
                Ok(Block::Text(t)) => {
                    if self.text.capacity() < t.capacity() {
                        self.text = t;
                    }
                }
                Err(TryRecvError::Empty | TryRecvError::Disconnected) => {
                    return Vec::with_capacity(BLOCK_ROWS * row_width(R));
                }
            }
        }
    }

    /// Hands the current block on: to the writer thread, or, when its channel is full,
    /// formatted here first. Err when the writer thread has stopped.
    fn hand_on(&mut self) -> std::result::Result<(), ()> {
        let block = std::mem::take(&mut self.numbers);
        match self.blocks.try_send(Block::Numbers(block)) {
            Ok(()) => {
                self.numbers = self.fresh_numbers();
                Ok(())
            }
            Err(TrySendError::Full(Block::Numbers(mut values))) => {
                let mut text = std::mem::take(&mut self.text);
                text.clear();
                format_rows(&values, row_width(R), &mut text);
                values.clear();
                self.numbers = values;
                self.blocks.send(Block::Text(text)).map_err(drop)?;
                self.text = Vec::with_capacity(BLOCK_ROWS * row_width(R) * 24);
                Ok(())
            }
            Err(TrySendError::Full(Block::Text(_)) | TrySendError::Disconnected(_)) => Err(()),
        }
    }

    /// Sends the rows of the last, partial block.
    fn finish(&mut self) {
        if !self.stopped && !self.numbers.is_empty() && self.hand_on().is_err() {
            self.stopped = true;
        }
    }
}

impl<const R: usize> Observer<R> for CsvRows<R> {
    fn observe(&mut self, t: f64, x: &State<R>, out: &Outputs<R>) -> Result<()> {
        let stopped = || Error::internal("the CSV writer thread stopped without an error");
        if self.stopped {
            return Err(stopped());
        }
        if !self.header_done {
            let mut h = header(R).into_bytes();
            h.push(b'\n');
            self.header_done = true;
            if self.blocks.send(Block::Text(h)).is_err() {
                self.stopped = true;
                return Err(stopped());
            }
        }
        push_row(&mut self.numbers, t, x, out);
        if self.numbers.len() >= BLOCK_ROWS * row_width(R) && self.hand_on().is_err() {
            self.stopped = true;
            return Err(stopped());
        }
        Ok(())
    }
}

/// Runs `body` with a [`CsvRows`] observer whose rows a second thread formats and
/// writes to `out` (`path` names it in errors), and returns `body`'s result. Errors:
/// a write error that stopped the run comes first; then the run's own error (the rows
/// before it are written); then an error flushing the output.
pub fn record<const R: usize, T>(
    out: &mut (dyn Write + Send),
    path: &str,
    body: impl FnOnce(&mut CsvRows<R>) -> Result<T>,
) -> Result<T> {
    let (block_tx, block_rx) = sync_channel(BLOCKS_IN_FLIGHT);
    let (spent_tx, spent_rx) = sync_channel(BLOCKS_IN_FLIGHT + 2);
    std::thread::scope(|scope| {
        let handle = std::thread::Builder::new()
            .name("quadspec-csv".into())
            .spawn_scoped(scope, move || {
                writer(out, path, row_width(R), block_rx, spent_tx)
            })
            .map_err(|e| Error::Io {
                path: path.to_string(),
                message: format!("cannot start the CSV writer thread: {e}"),
            })?;
        let mut rows = CsvRows::<R> {
            blocks: block_tx,
            spent: spent_rx,
            numbers: Vec::with_capacity(BLOCK_ROWS * row_width(R)),
            text: Vec::with_capacity(BLOCK_ROWS * row_width(R) * 24),
            header_done: false,
            stopped: false,
        };
        let result = body(&mut rows);
        rows.finish();
        let stopped = rows.stopped;
        // Closing the channel ends the writer's loop.
        drop(rows);
        let end = handle
            .join()
            .map_err(|_| Error::internal("the CSV writer thread panicked"))?;
        match (end.error, result) {
            (Some(e), _) if stopped => Err(e),
            (None, _) if stopped => Err(Error::internal(
                "the CSV writer thread stopped without an error",
            )),
            (_, Err(e)) => Err(e),
            (Some(e), Ok(_)) => Err(e),
            (None, Ok(v)) => Ok(v),
        }
    })
}
