//! Access to the course's real recordings in `../shared/course-data` (beside the checkout).
//! They are never copied into the repository. When the folder is absent a test says so on
//! stderr; under CI (`CI` set) that is a failure, since CI always has the folder.
#![allow(dead_code)]

use std::path::PathBuf;

/// The course-data folder: `$COURSE_DATA`, else `../shared/course-data` beside the checkout.
pub fn course_data_dir() -> PathBuf {
    if let Some(dir) = std::env::var_os("COURSE_DATA") {
        return PathBuf::from(dir);
    }
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/course-data")
}

/// The bytes of a course file, or `None` (loudly) when the folder is absent.
pub fn course_file(name: &str) -> Option<Vec<u8>> {
    let path = course_data_dir().join(name);
    match std::fs::read(&path) {
        Ok(bytes) => Some(bytes),
        Err(e) => {
            let msg = format!("COURSE DATA MISSING: {} ({e}); this test checked nothing", path.display());
            if std::env::var_os("CI").is_some() {
                panic!("{msg}");
            }
            eprintln!("\n*** {msg} ***\n");
            None
        }
    }
}
