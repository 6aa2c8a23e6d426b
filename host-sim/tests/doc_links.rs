//! Every relative link of the project's Markdown documentation resolves:
//! README.md, ARCHITECTURE.md, CHANGELOG.md, docs/*.md and the crate
//! READMEs of `ffi/` and `firmware-example/`. A link's file must exist, and
//! its anchor (`page.md#section`, or `#section` on the same page) must be
//! the slug of a heading of that page, as the repository host makes them:
//! lower case, punctuation other than `-` and `_` dropped, spaces to `-`,
//! a repeated heading suffixed `-1`, `-2`, ...
//!
//! Links inside fenced code blocks and inline code are not links. Absolute
//! URLs (`scheme://...`, `mailto:`) are not checked.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The documents whose links are checked, as paths from the root.
fn documents() -> Vec<PathBuf> {
    let mut docs: Vec<PathBuf> = [
        "README.md",
        "ARCHITECTURE.md",
        "CHANGELOG.md",
        "ffi/README.md",
        "firmware-example/README.md",
    ]
    .iter()
    .map(PathBuf::from)
    .collect();
    let mut pages: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .unwrap()
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.extension().is_some_and(|ext| ext == "md"))
        .map(|path| Path::new("docs").join(path.file_name().unwrap()))
        .collect();
    pages.sort();
    docs.extend(pages);
    docs
}

/// The lines of `text` outside fenced code blocks, with their numbers
/// (from 1) and inline code spans blanked out.
fn prose_lines(text: &str) -> Vec<(usize, String)> {
    let mut fenced = false;
    let mut lines = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        let mut prose = String::with_capacity(line.len());
        let mut in_code = false;
        for c in line.chars() {
            if c == '`' {
                in_code = !in_code;
                prose.push(' ');
            } else {
                prose.push(if in_code { ' ' } else { c });
            }
        }
        lines.push((i + 1, prose));
    }
    lines
}

/// The link targets of one prose line: inline `[text](target "title")`
/// and reference definitions `[label]: target`.
fn link_targets(line: &str) -> Vec<String> {
    let mut targets = Vec::new();
    let trimmed = line.trim_start();
    if trimmed.starts_with('[')
        && let Some(close) = trimmed.find("]:")
        && let Some(target) = trimmed[close + 2..].split_whitespace().next()
    {
        targets.push(target.to_string());
    }
    let mut rest = line;
    while let Some(at) = rest.find("](") {
        let after = &rest[at + 2..];
        let Some(end) = after.find(')') else { break };
        if let Some(target) = after[..end].split_whitespace().next() {
            targets.push(target.trim_matches(['<', '>']).to_string());
        }
        rest = &after[end..];
    }
    targets
}

/// The slug the repository host gives a heading's text.
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            '-' | '_' => Some(c),
            c if c.is_alphanumeric() => Some(c),
            _ => None,
        })
        .collect()
}

/// Every anchor of a Markdown text: its headings' slugs, repeats numbered.
fn anchors(text: &str) -> HashSet<String> {
    let mut seen = HashSet::new();
    let mut fenced = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced || !line.starts_with('#') {
            continue;
        }
        let title = line.trim_start_matches('#');
        if !title.starts_with(' ') {
            continue;
        }
        let base = slug(title);
        let mut anchor = base.clone();
        let mut n = 0;
        while seen.contains(&anchor) {
            n += 1;
            anchor = format!("{base}-{n}");
        }
        seen.insert(anchor);
    }
    seen
}

/// The broken links of the document at `doc` (relative to `base`), each as
/// `doc:line: target: why`.
fn broken_links(base: &Path, doc: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(base.join(doc))
        .unwrap_or_else(|e| panic!("{}: {e}", doc.display()));
    let folder = doc.parent().unwrap_or(Path::new(""));
    let mut broken = Vec::new();
    for (number, line) in prose_lines(&text) {
        for target in link_targets(&line) {
            if target.contains("://") || target.starts_with("mailto:") {
                continue;
            }
            let (path, anchor) = match target.split_once('#') {
                Some((path, anchor)) => (path, Some(anchor)),
                None => (target.as_str(), None),
            };
            let file = if path.is_empty() {
                doc.to_path_buf()
            } else {
                folder.join(path)
            };
            let why = if !base.join(&file).exists() {
                Some(format!("no file {}", file.display()))
            } else if let Some(anchor) = anchor {
                let is_markdown = file.extension().is_some_and(|ext| ext == "md");
                let page = std::fs::read_to_string(base.join(&file)).unwrap_or_default();
                (is_markdown && !anchors(&page).contains(anchor))
                    .then(|| format!("no heading #{anchor} in {}", file.display()))
            } else {
                None
            };
            if let Some(why) = why {
                broken.push(format!("{}:{number}: {target}: {why}", doc.display()));
            }
        }
    }
    broken
}

#[test]
fn every_relative_link_of_the_documentation_resolves() {
    let root = root();
    let mut broken = Vec::new();
    let mut checked = 0;
    for doc in documents() {
        assert!(root.join(&doc).exists(), "{} is missing", doc.display());
        broken.extend(broken_links(&root, &doc));
        checked += 1;
    }
    println!("{checked} documents checked");
    assert!(broken.is_empty(), "broken links:\n{}", broken.join("\n"));
}

#[test]
fn a_missing_file_or_heading_is_reported_with_its_line() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::create_dir(tmp.path().join("docs")).unwrap();
    std::fs::write(
        tmp.path().join("docs/page.md"),
        "# The page\n\n## Soak: 10^10 samples, `step`\n\n## Soak: 10^10 samples, `step`\n",
    )
    .unwrap();
    std::fs::write(
        tmp.path().join("README.md"),
        "# Top\n\
         [ok](docs/page.md) and [ok](docs/page.md#soak-1010-samples-step-1)\n\
         [gone](docs/absent.md)\n\
         [bad anchor](docs/page.md#soak)\n\
         [self](#top) [self bad](#bottom) [web](https://example.org/x.md)\n\
         `[code](nowhere.md)`\n\
         ```\n[fenced](nowhere.md)\n```\n\
         [ref]: docs/also-absent.md\n",
    )
    .unwrap();
    let broken = broken_links(tmp.path(), Path::new("README.md"));
    assert_eq!(
        broken,
        [
            "README.md:3: docs/absent.md: no file docs/absent.md",
            "README.md:4: docs/page.md#soak: no heading #soak in docs/page.md",
            "README.md:5: #bottom: no heading #bottom in README.md",
            "README.md:10: docs/also-absent.md: no file docs/also-absent.md",
        ]
    );
}

#[test]
fn slugs_follow_the_hosts_rule() {
    assert_eq!(
        slug(" `rttf-sim fit`, `sensitivity`, `scale`: from a real test to the models"),
        "rttf-sim-fit-sensitivity-scale-from-a-real-test-to-the-models"
    );
    assert_eq!(
        slug(" The host's evaluation path, and where its time goes"),
        "the-hosts-evaluation-path-and-where-its-time-goes"
    );
    assert_eq!(slug(" rttf — airbag"), "rttf--airbag");
}
