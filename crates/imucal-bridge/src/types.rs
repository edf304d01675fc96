//! The TypeScript declarations a module ships beside it: every type its exports take or
//! return, generated from the Rust types (ts-rs), one `export type` each, sorted by name.
//! Each module keeps its declarations in `src/types.d.ts`, which its own test compares with
//! what the types declare ([`assert_current`]; `UPDATE_TYPES=1 cargo test` rewrites it), and
//! includes that file in the `.d.ts` that wasm-bindgen writes beside the module.

use std::any::TypeId;
use std::collections::{BTreeMap, BTreeSet};

use ts_rs::{Config, TypeVisitor, TS};

/// The declarations of some types and of every type they refer to.
pub struct Declarations {
    config: Config,
    seen: BTreeSet<TypeId>,
    decls: BTreeMap<String, String>,
}

impl std::fmt::Debug for Declarations {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Declarations").field("types", &self.decls.keys()).finish()
    }
}

impl Default for Declarations {
    fn default() -> Self {
        // serde writes 64-bit integers as JSON numbers, and so does the module's serialiser.
        let config = Config::new().with_large_int("number");
        Declarations { config, seen: BTreeSet::new(), decls: BTreeMap::new() }
    }
}

impl Declarations {
    /// `T`'s declaration and its dependencies'.
    pub fn add<T: TS + 'static + ?Sized>(mut self) -> Self {
        self.visit::<T>();
        self
    }

    /// The declarations as one TypeScript text, under `header` (a comment naming the file's
    /// source and how to regenerate it).
    pub fn text(&self, header: &str) -> String {
        let mut out = String::from(header);
        for decl in self.decls.values() {
            out.push('\n');
            out.push_str(decl);
            out.push('\n');
        }
        out
    }
}

impl TypeVisitor for Declarations {
    fn visit<T: TS + 'static + ?Sized>(&mut self) {
        if !self.seen.insert(TypeId::of::<T>()) {
            return;
        }
        // Containers (Vec, Option, maps) have no declaration of their own; their contents do.
        if T::output_path().is_some() {
            let docs = T::docs().unwrap_or_default();
            self.decls.insert(T::ident(&self.config), format!("{docs}export {}", T::decl(&self.config)));
        }
        T::visit_dependencies(self);
        T::visit_generics(self);
    }
}

/// The test each module runs: its committed `src/types.d.ts` is what `declarations` declare,
/// or, with `UPDATE_TYPES` set, becomes it. `manifest_dir` and `package` are the module's
/// `CARGO_MANIFEST_DIR` and `CARGO_PKG_NAME`.
#[allow(clippy::panic)]
pub fn assert_current(manifest_dir: &str, package: &str, declarations: &Declarations) {
    let path = std::path::Path::new(manifest_dir).join("src/types.d.ts");
    let header = format!(
        "// {package}'s types, generated from the Rust types by ts-rs: do not edit.\n\
         // UPDATE_TYPES=1 cargo test -p {package} types writes it again.\n"
    );
    let text = declarations.text(&header);
    if std::env::var_os("UPDATE_TYPES").is_some() {
        if let Err(e) = std::fs::write(&path, text) {
            panic!("{}: {e}", path.display());
        }
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == text,
        "{} is not what the Rust types declare: run `UPDATE_TYPES=1 cargo test -p {package} types` and commit it",
        path.display()
    );
}

/// The module's test of its `src/types.d.ts` ([`assert_current`]): `types_test!(declarations())`
/// at the top level of the module's crate.
#[macro_export]
macro_rules! types_test {
    ($declarations:ident()) => {
        #[cfg(test)]
        mod types_test {
            #[test]
            fn types_d_ts_is_what_the_rust_types_declare() {
                $crate::types::assert_current(
                    env!("CARGO_MANIFEST_DIR"),
                    env!("CARGO_PKG_NAME"),
                    &super::$declarations(),
                );
            }
        }
    };
}
