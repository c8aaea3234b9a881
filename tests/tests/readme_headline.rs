//! The README's reproduction headline ("N of M claims reproduced") is the
//! count a full `cargo xtask reproduce` produces: this test runs every
//! claim of the registry at full length (not `--quick`: quick runs are cut
//! and judge differently) through the xtask library and compares. Baselines
//! and extras are not counted in the headline, so they are not run here.

use xtask::Kind;

/// `N of M claims reproduced` as written in `text`, or `None`.
fn headline(text: &str) -> Option<(usize, usize)> {
    let end = text.find(" claims reproduced")?;
    let words: Vec<&str> = text[..end]
        .rsplit(|c: char| c.is_whitespace() || c == '*')
        .take(3)
        .collect();
    // reversed: [M, "of", N]
    match words.as_slice() {
        [m, "of", n] => Some((n.parse().ok()?, m.parse().ok()?)),
        _ => None,
    }
}

#[test]
fn headline_parser_reads_the_count() {
    assert_eq!(headline("x **11 of 16 claims reproduced** y"), Some((11, 16)));
    assert_eq!(headline("no count here"), None);
    assert_eq!(headline("eleven of 16 claims reproduced"), None);
}

#[test]
fn readme_headline_is_the_count_of_a_full_reproduce() {
    let root = xtask::workspace_root();
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let stated = headline(&readme).expect("README states \"N of M claims reproduced\"");
    assert!(
        readme.contains("(docs/reproduce.md)"),
        "the README links the reproduction report"
    );

    let out = std::env::temp_dir().join(format!("armctl-readme-headline-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let mut opts = xtask::Options::new();
    opts.out_dir = out.clone();
    opts.progress = false;
    opts.only = xtask::experiments::registry()
        .into_iter()
        .filter(|e| e.kind == Kind::Claim)
        .map(|e| e.id.to_string())
        .collect();
    let summary = xtask::reproduce(&opts).expect("reproduce runs");
    let _ = std::fs::remove_dir_all(&out);
    assert!(
        summary.run_failures().is_empty(),
        "could not run: {:?}",
        summary.run_failures()
    );
    assert_eq!(
        stated,
        summary.claims_met(),
        "README says {} of {} claims reproduced; a full run gives (met, claims) = {:?}, not met: {:?}",
        stated.0,
        stated.1,
        summary.claims_met(),
        summary.claims_not_met()
    );
    let doc = std::fs::read_to_string(root.join("docs").join("reproduce.md")).unwrap();
    assert_eq!(
        headline(&doc),
        Some(stated),
        "docs/reproduce.md states the same count"
    );
}
