//! The built-in exercises, one per experiment of the lecture and the whole IMU's. Their JSON files live
//! in `web/exercises/` beside the page, which fetches them; `calib` and the tests read the
//! same files, compiled in here.

/// `(id, JSON text)` of each built-in exercise.
pub const BUILTIN: [(&str, &str); 4] = [
    ("acc-basic", include_str!("../../../../web/exercises/acc-basic.json")),
    ("acc-g", include_str!("../../../../web/exercises/acc-g.json")),
    ("mag-design", include_str!("../../../../web/exercises/mag-design.json")),
    ("gyro-basic", include_str!("../../../../web/exercises/gyro-basic.json")),
];

/// The JSON text of the built-in exercise `id`.
pub fn builtin(id: &str) -> Option<&'static str> {
    BUILTIN.iter().find(|(name, _)| *name == id).map(|(_, text)| *text)
}
