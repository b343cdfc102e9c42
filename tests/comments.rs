//! Code comments explain the code as it is: no dates, experiment
//! percentages or `results/` paths. The history of a choice lives in
//! `docs/experiments/`, and a run's numbers in its `results/` folder.

use std::path::{Path, PathBuf};

/// What is wrong with one line, if it is a comment that carries history.
fn history_in(line: &str) -> Option<&'static str> {
    let text = line.trim_start();
    if !text.starts_with("//") {
        return None;
    }
    let bytes = text.as_bytes();
    let digit = |i: usize| bytes.get(i).is_some_and(u8::is_ascii_digit);
    for i in 0..bytes.len() {
        // A date, YYYY-MM-DD.
        if (0..4).all(|k| digit(i + k))
            && bytes.get(i + 4) == Some(&b'-')
            && digit(i + 5)
            && digit(i + 6)
            && bytes.get(i + 7) == Some(&b'-')
            && digit(i + 8)
            && digit(i + 9)
        {
            return Some("a date");
        }
        // A measured share, 12% or 0.5%.
        if bytes[i] == b'%' && i > 0 && digit(i - 1) {
            return Some("a percentage");
        }
    }
    if text.contains("results/") {
        return Some("a results/ path");
    }
    None
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn the_checker_finds_history_in_comments_and_nothing_in_code() {
    assert_eq!(history_in("/// Since 2026-12-23 it draws"), Some("a date"));
    assert_eq!(
        history_in("    // solved 60.4% against 56.3%"),
        Some("a percentage")
    );
    assert_eq!(history_in("//! see results/2026-12-23-x"), Some("a date"));
    assert_eq!(
        history_in("// the runs in results/x"),
        Some("a results/ path")
    );
    assert_eq!(history_in("/// a mix of 0.1, kept in [0, 1]"), None);
    assert_eq!(history_in(r#"let s = format!("{:.1}%", x);"#), None);
    assert_eq!(
        history_in(r#"    "2026-12-24" // a string, not a comment"#),
        None
    );
}

#[test]
fn comments_under_crates_and_src_carry_no_history() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in ["crates", "src", "python/src"] {
        rust_files(&root.join(dir), &mut files);
    }
    // The walk saw the code: an empty list cannot pass.
    assert!(files.len() > 50, "{} files", files.len());
    let mut found = Vec::new();
    for file in &files {
        let text = std::fs::read_to_string(file).unwrap();
        for (i, line) in text.lines().enumerate() {
            if let Some(what) = history_in(line) {
                let at = file.strip_prefix(root).unwrap_or(file).display();
                found.push(format!("{at}:{}: {what}: {}", i + 1, line.trim()));
            }
        }
    }
    assert!(
        found.is_empty(),
        "comments with history (move it to docs/experiments/):\n{}",
        found.join("\n")
    );
}
