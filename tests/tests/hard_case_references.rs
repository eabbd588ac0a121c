//! The citations `hard-cases ID` in the workspace's sources resolve: every cited id has its
//! section (anchor and heading) in `docs/hard-cases.md`, and every test file the document names
//! as covering a case exists. Pure Rust: reads the repository's files.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

/// The workspace root (this crate lives in `tests/`).
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        let name = e.file_name();
        if p.is_dir() {
            if name != "target" && name != "corpus" && !name.to_string_lossy().starts_with('.') {
                sources(&p, out);
            }
        } else if p
            .extension()
            .is_some_and(|x| x == "rs" || x == "py" || x == "sh")
        {
            out.push(p);
        }
    }
}

/// The ids after "hard-cases " in `text`: an upper-case word, a dash, digits (`CORNER-3`).
fn cited_ids(text: &str) -> Vec<String> {
    let mut ids = Vec::new();
    for (i, _) in text.match_indices("hard-cases ") {
        let rest = &text[i + "hard-cases ".len()..];
        let word: String = rest
            .chars()
            .take_while(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || *c == '-')
            .collect();
        let word = word.trim_end_matches('-');
        if let Some((head, tail)) = word.split_once('-')
            && !head.is_empty()
            && !tail.is_empty()
            && tail.chars().all(|c| c.is_ascii_digit())
        {
            ids.push(word.to_owned());
        }
    }
    ids
}

#[test]
fn every_cited_case_has_its_section() {
    let root = root();
    let doc = fs::read_to_string(root.join("docs/hard-cases.md")).expect("docs/hard-cases.md");
    let mut files = Vec::new();
    for dir in ["core", "host", "firmware-sim", "tests", "calib-data"] {
        sources(&root.join(dir), &mut files);
    }
    assert!(files.len() > 100, "found only {} source files", files.len());
    let mut cited = BTreeSet::new();
    for f in &files {
        let text = fs::read_to_string(f).unwrap_or_default();
        cited.extend(cited_ids(&text));
    }
    assert!(
        cited.len() > 30,
        "only {} cited ids: did the citation form change?",
        cited.len()
    );
    let missing: Vec<&String> = cited
        .iter()
        .filter(|id| {
            let anchor = format!("<a id=\"{}\"></a>", id.to_lowercase());
            let heading = format!("### {id} ");
            !(doc.contains(&anchor) && doc.contains(&heading))
        })
        .collect();
    assert!(
        missing.is_empty(),
        "cited but not in docs/hard-cases.md: {missing:?}"
    );
}

#[test]
fn every_test_file_the_document_names_exists() {
    let root = root();
    let doc = fs::read_to_string(root.join("docs/hard-cases.md")).expect("docs/hard-cases.md");
    let mut named = BTreeSet::new();
    for piece in doc.split('`') {
        let is_path = piece.ends_with(".rs")
            && (piece.starts_with("core/")
                || piece.starts_with("host/")
                || piece.starts_with("tests/")
                || piece.starts_with("firmware-sim/"))
            && !piece.contains(['<', '*', ' ']);
        if is_path {
            named.insert(piece.to_owned());
        }
    }
    assert!(
        named.len() > 20,
        "the document names only {} files",
        named.len()
    );
    let missing: Vec<&String> = named.iter().filter(|p| !root.join(p).is_file()).collect();
    assert!(
        missing.is_empty(),
        "docs/hard-cases.md names files that do not exist: {missing:?}"
    );
}
