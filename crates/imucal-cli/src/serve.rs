//! `calib simulate --board-serve`: the simulated board ([`SimBoard`]) on stdin and stdout,
//! for a stand-in serial port (the page's end-to-end tests pipe the page's writes in and the
//! board's bytes out).
//!
//! The clock: the board's time is the wall-clock time since the start times `speed`; every
//! 5 ms the bytes received are pushed to the board and what it sent up to its time is
//! written and flushed. The process ends when stdin closes, stdout is closed, or the board's
//! cable is pulled (`--pull-after-sets`): then stdout closes, as a pulled USB cable ends the
//! port's stream.

use std::io::{Read, Write};
use std::path::Path;
use std::sync::mpsc::{self, TryRecvError};
use std::time::{Duration, Instant};

use imucal::io::params::{self, ParamSet};
use imucal::simulate::SimBoard;

use crate::Failure;

fn save(board: &SimBoard, path: Option<&Path>) -> Result<(), Failure> {
    let Some(path) = path else { return Ok(()) };
    let mut set = ParamSet::new();
    for (name, value, t) in board.params() {
        set.insert_typed(name, *value, t.code());
    }
    // Written beside and renamed, so a reader never sees half a file.
    let tmp = path.with_extension("params.tmp");
    crate::write(&tmp, params::write(&set).as_bytes())?;
    std::fs::rename(&tmp, path).map_err(|e| crate::io_failure(path, e, true))
}

/// Runs `board` until stdin or stdout closes or its cable is pulled.
pub fn board(mut board: SimBoard, speed: f64, params_out: Option<&Path>) -> Result<(), Failure> {
    let speed = if speed.is_finite() && speed > 0.0 { speed } else { 1.0 };
    let (tx, rx) = mpsc::channel::<Vec<u8>>();
    std::thread::spawn(move || {
        let mut stdin = std::io::stdin().lock();
        let mut buf = [0u8; 4096];
        loop {
            match stdin.read(&mut buf) {
                Ok(0) | Err(_) => break,
                Ok(n) => {
                    if tx.send(buf.get(..n).unwrap_or_default().to_vec()).is_err() {
                        break;
                    }
                }
            }
        }
    });
    save(&board, params_out)?;
    let start = Instant::now();
    let mut stdout = std::io::stdout().lock();
    let mut sets = 0;
    loop {
        loop {
            match rx.try_recv() {
                Ok(bytes) => board.push(&bytes),
                Err(TryRecvError::Empty) => break,
                Err(TryRecvError::Disconnected) => return Ok(()),
            }
        }
        if board.sets() != sets {
            sets = board.sets();
            save(&board, params_out)?;
        }
        if board.is_pulled() {
            return Ok(());
        }
        let now_us = (start.elapsed().as_secs_f64() * speed * 1e6) as u64;
        let bytes = board.run_until(now_us);
        if !bytes.is_empty() && stdout.write_all(&bytes).and_then(|()| stdout.flush()).is_err() {
            return Ok(());
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}
