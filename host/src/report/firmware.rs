//! The firmware's instruction counts, read from `calib-data/firmware/costs.json` (written by
//! `cargo run -p obscura-tests --bin firmware-report` under QEMU; the report does not re-run
//! QEMU).

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;

/// Instructions per call: operation → chip → backend → count.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FirmwareCosts {
    table: BTreeMap<String, BTreeMap<String, BTreeMap<String, f64>>>,
    /// Where the numbers came from (the file's provenance command), or why there are none.
    pub source: String,
}

#[derive(Deserialize)]
struct File {
    operations: Vec<Operation>,
    provenance: Option<serde_json::Value>,
}

#[derive(Deserialize)]
struct Operation {
    op: String,
    instructions: BTreeMap<String, BTreeMap<String, f64>>,
}

impl FirmwareCosts {
    /// Reads `path`. A missing or unreadable file is not an error of the report: the table
    /// is empty and [`FirmwareCosts::source`] says why.
    #[must_use]
    pub fn load(path: &Path) -> Self {
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) => {
                return Self {
                    table: BTreeMap::new(),
                    source: format!("{} not read ({e})", path.display()),
                };
            }
        };
        match serde_json::from_str::<File>(&text) {
            Ok(f) => Self {
                table: f
                    .operations
                    .into_iter()
                    .map(|o| (o.op, o.instructions))
                    .collect(),
                source: format!(
                    "{} ({})",
                    path.display(),
                    f.provenance
                        .as_ref()
                        .and_then(|p| p.get("command"))
                        .and_then(|c| c.as_str())
                        .unwrap_or("no provenance")
                ),
            },
            Err(e) => Self {
                table: BTreeMap::new(),
                source: format!("{}: not a costs file ({e})", path.display()),
            },
        }
    }

    /// Instructions per call of `op` on `chip` (`M4F`, `M3`) with `backend` (`f32/libm`, …).
    #[must_use]
    pub fn instructions(&self, op: &str, chip: &str, backend: &str) -> Option<f64> {
        self.table.get(op)?.get(chip)?.get(backend).copied()
    }

    /// Whether any count was read.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.table.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_bundled_costs_file() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../calib-data/firmware/costs.json");
        let c = FirmwareCosts::load(&path);
        assert!(!c.is_empty(), "{}", c.source);
        // The M4F's FPU square root is a handful of instructions, libm's f64 one is not.
        let fpu = c.instructions("sqrt", "M4F", "f32/fpu").unwrap_or(f64::NAN);
        let f64_libm = c
            .instructions("sqrt", "M4F", "f64/libm")
            .unwrap_or(f64::NAN);
        assert!(fpu < f64_libm, "{fpu} {f64_libm}");
        assert!(
            c.instructions("project_opencv5", "M3", "f32/libm")
                .is_some()
        );
    }

    #[test]
    fn a_missing_file_gives_an_empty_table_with_the_reason() {
        let c = FirmwareCosts::load(Path::new("/nonexistent/costs.json"));
        assert!(c.is_empty());
        assert!(c.source.contains("not read"));
    }
}
