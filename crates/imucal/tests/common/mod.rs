//! What the integration tests need from outside the crate, the same natively and in wasm32:
//! the committed fixtures, the course's real recordings, two environment variables and a
//! clock. Natively through `std`; in wasm32 under `wasm-bindgen-test` in Node through Node's
//! `fs`, `process.env` and `performance` (`std::fs`, `std::env` and `std::time::Instant` are
//! unsupported on wasm32-unknown-unknown). The paths are absolute, fixed at compile time, so
//! Node finds the same files.
//!
//! The course's recordings in `../shared/course-data` (beside the checkout) are never copied
//! into the repository. When the folder is absent a test says so on stderr; under CI (`CI`
//! set) that is a failure, since CI always has the folder.
#![allow(dead_code)]

pub mod mavlink;

use std::path::{Path, PathBuf};
use std::time::Duration;

#[cfg(target_arch = "wasm32")]
mod node {
    use wasm_bindgen::prelude::*;

    #[wasm_bindgen(module = "fs")]
    extern "C" {
        #[wasm_bindgen(js_name = readFileSync, catch)]
        pub fn read_file_sync(path: &str) -> Result<Vec<u8>, JsValue>;
        #[wasm_bindgen(js_name = readdirSync, catch)]
        pub fn readdir_sync(path: &str) -> Result<Vec<String>, JsValue>;

        /// What Node's `fs` throws.
        pub type NodeError;
        #[wasm_bindgen(method, getter, structural)]
        pub fn message(this: &NodeError) -> Option<String>;
    }

    /// The message of what Node threw ("ENOENT: no such file or directory, open '…'").
    pub fn message(thrown: JsValue) -> String {
        thrown.unchecked_into::<NodeError>().message().unwrap_or_else(|| "Node's fs failed".into())
    }

    #[wasm_bindgen(module = "process")]
    extern "C" {
        pub type Env;
        #[wasm_bindgen(thread_local_v2, js_name = env)]
        pub static ENV: Env;
        #[wasm_bindgen(method, structural, indexing_getter)]
        pub fn get(this: &Env, name: &str) -> Option<String>;

        pub type Stderr;
        #[wasm_bindgen(thread_local_v2, js_name = stderr)]
        pub static STDERR: Stderr;
        #[wasm_bindgen(method)]
        pub fn write(this: &Stderr, text: &str) -> bool;
    }

    #[wasm_bindgen]
    extern "C" {
        /// Milliseconds, monotonic.
        #[wasm_bindgen(js_namespace = performance)]
        pub fn now() -> f64;
    }
}

/// A line straight on the process's stderr, shown even when the test passes: neither
/// libtest's capture of `eprintln!` nor wasm-bindgen-test's of `console` hides it (and in
/// wasm32 `eprintln!` prints nothing at all).
pub fn warn(message: &str) {
    #[cfg(target_arch = "wasm32")]
    node::STDERR.with(|stderr| stderr.write(&format!("{message}\n")));
    #[cfg(not(target_arch = "wasm32"))]
    {
        use std::io::Write;
        let _ = writeln!(std::io::stderr(), "{message}");
    }
}

/// An environment variable of the test run (`process.env` in Node).
pub fn env(name: &str) -> Option<String> {
    #[cfg(target_arch = "wasm32")]
    {
        node::ENV.with(|env| env.get(name))
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        std::env::var(name).ok()
    }
}

/// The bytes of a file; every file a test reads goes through here.
pub fn read(path: &Path) -> Result<Vec<u8>, String> {
    #[cfg(target_arch = "wasm32")]
    {
        let path = path.to_str().ok_or("path is not UTF-8")?;
        node::read_file_sync(path).map_err(node::message)
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        std::fs::read(path).map_err(|e| e.to_string())
    }
}

/// The names in a folder, sorted.
pub fn names_in(dir: &Path) -> Vec<String> {
    #[cfg(target_arch = "wasm32")]
    let names = {
        let path = dir.to_str().expect("fixture path is UTF-8");
        node::readdir_sync(path).unwrap_or_else(|e| panic!("{}: {}", dir.display(), node::message(e)))
    };
    #[cfg(not(target_arch = "wasm32"))]
    let names: Vec<String> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .collect();
    let mut names = names;
    names.sort();
    names
}

/// `tests/fixtures`, the committed fixtures.
pub fn fixtures_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures")
}

/// The bytes of `tests/fixtures/<name>` (`name` may hold a sub-folder); a missing fixture
/// fails the test.
pub fn fixture(name: &str) -> Vec<u8> {
    let path = fixtures_dir().join(name);
    read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// What `calib fit mag` makes of a log's magnetometer (its default topic and instance, the
/// field normalised, g = 1): the file as loaded and the outcome.
pub fn mag_norm_fit(bytes: &[u8]) -> (imucal::io::input::Loaded, imucal::experiment::Outcome) {
    use imucal::io::ulog::{Sensor, TopicChoice};
    let choice = TopicChoice { sensor: Sensor::Mag, ..TopicChoice::default() };
    let loaded = imucal::io::input::load_with(bytes, &choice).expect("the magnetometer");
    let request = imucal::experiment::Request { g: 1.0, ..Default::default() };
    let outcome = imucal::experiment::calibrate_mag_file(&loaded, &request, &mut |_| {
        std::ops::ControlFlow::Continue(())
    })
    .expect("answered");
    (loaded, outcome)
}

/// The course-data folder: `$COURSE_DATA`, else `../shared/course-data` beside the checkout.
pub fn course_data_dir() -> PathBuf {
    if let Some(dir) = env("COURSE_DATA") {
        return PathBuf::from(dir);
    }
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/course-data")
}

/// The bytes of a course file, or `None` (loudly) when the folder is absent.
pub fn course_file(name: &str) -> Option<Vec<u8>> {
    let path = course_data_dir().join(name);
    match read(&path) {
        Ok(bytes) => Some(bytes),
        Err(e) => {
            let msg = format!("COURSE DATA MISSING: {} ({e}); this test checked nothing", path.display());
            if env("CI").is_some() {
                panic!("{msg}");
            }
            warn(&format!("\n*** {msg} ***\n"));
            None
        }
    }
}

/// A monotonic clock for time limits (`performance.now()` in Node).
#[derive(Debug, Clone, Copy)]
pub struct Stopwatch {
    #[cfg(target_arch = "wasm32")]
    start_ms: f64,
    #[cfg(not(target_arch = "wasm32"))]
    start: std::time::Instant,
}

impl Stopwatch {
    pub fn start() -> Self {
        Stopwatch {
            #[cfg(target_arch = "wasm32")]
            start_ms: node::now(),
            #[cfg(not(target_arch = "wasm32"))]
            start: std::time::Instant::now(),
        }
    }

    pub fn elapsed(&self) -> Duration {
        #[cfg(target_arch = "wasm32")]
        {
            Duration::from_secs_f64((node::now() - self.start_ms).max(0.0) / 1000.0)
        }
        #[cfg(not(target_arch = "wasm32"))]
        {
            self.start.elapsed()
        }
    }
}
