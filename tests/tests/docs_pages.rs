//! The chapter pages are complete: each says which slide it follows (German title and
//! English), has the idea, the formulas, where the code lives, a picture, the keys, what to
//! try and its exercises (every workshop exercise id of the chapter with its check command);
//! every relative link in the docs and the README points at a file that exists; the README
//! links the chapter pages in order and the workshop guide.

use std::path::{Path, PathBuf};

/// The German title of the slide each chapter follows (from the talk's outline).
const SLIDES: [(u8, &str); 13] = [
    (1, "Grundlagen in 2D"),
    (2, "Schritt nach 3D"),
    (3, "Beleuchtungsmodelle"),
    (4, "Licht & Schatten"),
    (5, "Spieglein, Spieglein an der Wand"),
    (6, "Boolsche Operationen"),
    (7, "Von der Ebene zur Landschaft"),
    // Part 2 follows the talk's closing slide, "Aussicht auf Teil 2" (outlook on part 2).
    (8, "Aussicht auf Teil 2"),
    (9, "Aussicht auf Teil 2"),
    (10, "Aussicht auf Teil 2"),
    (11, "Aussicht auf Teil 2"),
    (12, "Aussicht auf Teil 2"),
    (13, "Aussicht auf Teil 2"),
];

const SECTIONS: [&str; 6] = [
    "## The idea",
    "## The formulas",
    "## Where the code lives",
    "## Keys and flags",
    "## What to try",
    "## Exercises",
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The page `docs/NN-*.md` of chapter `n`, and its text.
fn chapter_page(n: u8) -> (PathBuf, String) {
    let prefix = format!("{n:02}-");
    let mut pages: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .expect("docs/")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            let name = p.file_name().unwrap().to_string_lossy();
            name.starts_with(&prefix) && name.ends_with(".md")
        })
        .collect();
    assert_eq!(
        pages.len(),
        1,
        "chapter {n}: want one docs/{prefix}*.md, found {pages:?}"
    );
    let page = pages.pop().unwrap();
    let text = std::fs::read_to_string(&page).expect("read page");
    (page, text)
}

/// The text of section `heading` (up to the next `## `).
fn section<'a>(text: &'a str, heading: &str) -> &'a str {
    let start = text
        .find(&format!("\n{heading}\n"))
        .map(|i| i + heading.len() + 2);
    let Some(start) = start else { return "" };
    let end = text[start..]
        .find("\n## ")
        .map_or(text.len(), |i| start + i);
    &text[start..end]
}

/// Targets of markdown links and images `](target)` that are files (no scheme, no bare anchor).
fn links(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find("](") {
        rest = &rest[i + 2..];
        let Some(end) = rest.find(')') else { break };
        let target = rest[..end].split('#').next().unwrap_or("").trim();
        if !target.is_empty() && !target.contains("://") && !target.starts_with("mailto:") {
            out.push(target.to_string());
        }
        rest = &rest[end..];
    }
    out
}

/// Targets of markdown images `![alt](target)`.
fn images(text: &str) -> Vec<String> {
    text.split("![")
        .skip(1)
        .filter_map(|rest| {
            let start = rest.find("](")? + 2;
            let end = start + rest[start..].find(')')?;
            Some(rest[start..end].to_string())
        })
        .collect()
}

#[test]
fn every_chapter_page_has_its_sections_slide_and_picture() {
    let mut problems = Vec::new();
    for (n, german) in SLIDES {
        let (page, text) = chapter_page(n);
        let name = page.file_name().unwrap().to_string_lossy().into_owned();
        let intro = &text[..text.find("\n## ").unwrap_or(text.len())];
        // `**"Grundlagen in 2D"** (the basics in 2D)`: the German title, then the English.
        let slide = format!("**\"{german}\"** (");
        if !intro.contains(&slide) {
            problems.push(format!(
                "{name}: the introduction does not name its slide as {slide}English)"
            ));
        }
        for heading in SECTIONS {
            if section(&text, heading).trim().is_empty() {
                problems.push(format!("{name}: no section `{heading}` (or it is empty)"));
            }
        }
        let picture = format!("images/ch{n:02}-");
        if !images(&text)
            .iter()
            .any(|t| t.starts_with(&picture) && t.ends_with(".png"))
        {
            problems.push(format!(
                "{name}: no picture ![...](images/ch{n:02}-....png)"
            ));
        }
        let code = section(&text, "## Where the code lives");
        if !(code.contains(".rs`") && (code.contains("crates/") || code.contains("chapters/"))) {
            problems.push(format!(
                "{name}: `Where the code lives` names no source file"
            ));
        }
        // Every source path the page names exists.
        for word in text.split('`') {
            let is_path = (word.starts_with("crates/")
                || word.starts_with("chapters/")
                || word.starts_with("tests/"))
                && word.ends_with(".rs")
                && !word.contains(' ');
            if is_path && !root().join(word).is_file() {
                problems.push(format!("{name}: names `{word}`, which does not exist"));
            }
        }
    }
    assert!(
        problems.is_empty(),
        "chapter pages:\n{}",
        problems.join("\n")
    );
}

#[test]
fn every_exercise_id_is_on_its_chapter_page_with_its_check_command() {
    let list =
        std::fs::read_to_string(root().join("docs/exercises.md")).expect("docs/exercises.md");
    let mut problems = Vec::new();
    for e in exercises::EXERCISES {
        let (page, text) = chapter_page(e.chapter);
        let name = page.file_name().unwrap().to_string_lossy().into_owned();
        let exercises_section = section(&text, "## Exercises");
        let id = format!("`{}`", e.id);
        let command = format!("cargo run --release -p exercises -- check {}", e.id);
        if !exercises_section.contains(&id) {
            problems.push(format!("{name}: its Exercises section does not list {id}"));
        }
        if !exercises_section.contains(&command) {
            problems.push(format!("{name}: its Exercises section lacks `{command}`"));
        }
        if !exercises_section.contains(e.file) {
            problems.push(format!(
                "{name}: its Exercises section does not name {}",
                e.file
            ));
        }
        if !list.contains(&id) || !list.contains(e.test_name) {
            problems.push(format!(
                "docs/exercises.md does not list {id} ({})",
                e.test_name
            ));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn every_linked_file_in_the_docs_and_the_readme_exists() {
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .expect("docs/")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    files.push(root().join("README.md"));
    let mut missing = Vec::new();
    let mut images = 0;
    for file in &files {
        let text = std::fs::read_to_string(file).expect("read");
        let dir = file.parent().unwrap();
        for target in links(&text) {
            images += usize::from(target.ends_with(".png"));
            if !dir.join(&target).exists() {
                missing.push(format!(
                    "{}: {target}",
                    file.strip_prefix(root()).unwrap_or(file).display()
                ));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "links to files that do not exist:\n{}",
        missing.join("\n")
    );
    assert!(images >= 7, "only {images} picture links in the docs");
}

#[test]
fn the_readme_links_the_chapter_pages_in_order_and_the_workshop_guide() {
    let readme = std::fs::read_to_string(root().join("README.md")).expect("README.md");
    let mut last = 0;
    for (n, _) in SLIDES {
        let (page, _) = chapter_page(n);
        let link = format!("](docs/{})", page.file_name().unwrap().to_string_lossy());
        let at = readme
            .find(&link)
            .unwrap_or_else(|| panic!("README.md does not link {link}"));
        assert!(
            at > last,
            "README.md links chapter {n} before chapter {}",
            n - 1
        );
        last = at;
    }
    for page in ["docs/workshop.md", "docs/exercises.md"] {
        assert!(
            readme.contains(&format!("]({page})")),
            "README.md does not link {page}"
        );
    }
}
