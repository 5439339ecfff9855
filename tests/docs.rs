//! The documentation against the repository and the code:
//!
//! - the reference pages hold no run log (dates, commit hashes, load averages,
//!   "this session"): history belongs in `CHANGELOG.md`;
//! - every repository path a page or a source comment names exists, and no
//!   file names the design notes that are not part of the repository;
//! - `docs/scene.md` documents exactly the keys the scene reader accepts, table
//!   by table (the reader is asked, with an unknown key in each table).
//! - `docs/discretisation.md` names every kernel with its parameter list, in
//!   the order of the term tables.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(rel: &str) -> String {
    std::fs::read_to_string(root().join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

/// The reference pages: what is true now, and how to reproduce it.
const REFERENCE_PAGES: [&str; 11] = [
    "docs/theory.md",
    "docs/contact.md",
    "docs/discretisation.md",
    "docs/scene.md",
    "docs/solver.md",
    "docs/verification.md",
    "docs/landing-string.md",
    "docs/guide.md",
    "docs/python.md",
    "benches/README.md",
    "README.md",
];

/// Maximal runs of ASCII alphanumerics, with their byte offsets.
fn words(text: &str) -> Vec<(usize, &str)> {
    let mut out = vec![];
    let mut start = None;
    for (i, c) in text.char_indices() {
        if c.is_ascii_alphanumeric() {
            start.get_or_insert(i);
        } else if let Some(s) = start.take() {
            out.push((s, &text[s..i]));
        }
    }
    if let Some(s) = start {
        out.push((s, &text[s..]));
    }
    out
}

/// A date such as 2026-11-03 at byte `i` of `text`.
fn date_at(text: &[u8], i: usize) -> bool {
    let digits =
        |a: usize, n: usize| (a..a + n).all(|k| text.get(k).is_some_and(u8::is_ascii_digit));
    digits(i, 4)
        && text.get(i + 4) == Some(&b'-')
        && digits(i + 5, 2)
        && text.get(i + 7) == Some(&b'-')
        && digits(i + 8, 2)
        && (i == 0 || !text[i - 1].is_ascii_digit())
}

/// A token that reads as an abbreviated commit hash: 7 to 40 lowercase hex
/// digits with at least one digit and one letter.
fn hash_like(w: &str) -> bool {
    (7..=40).contains(&w.len())
        && w.bytes()
            .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b))
        && w.bytes().any(|b| b.is_ascii_digit())
        && w.bytes().any(|b| b.is_ascii_lowercase())
}

/// Lines of `text` that look like a run log or a development diary.
fn journal_lines(text: &str) -> Vec<(usize, String)> {
    let phrases = [
        "this session",
        "previous session",
        "last session",
        "earlier session",
        "load average",
        "this change",
        "until this change",
        " utc",
    ];
    let mut out = vec![];
    for (n, line) in text.lines().enumerate() {
        let lower = line.to_lowercase();
        let bytes = line.as_bytes();
        let mut why = vec![];
        if (0..bytes.len()).any(|i| date_at(bytes, i)) {
            why.push("a date".to_string());
        }
        for p in phrases {
            if lower.contains(p) {
                why.push(format!("\"{}\"", p.trim()));
            }
        }
        for (at, w) in words(line) {
            // The digits of a number (`1.00000e0`) are not a hash.
            let fraction = at > 0 && bytes[at - 1] == b'.';
            let exponent = w.split_once('e').is_some_and(|(a, b)| {
                !a.is_empty()
                    && a.bytes().all(|c| c.is_ascii_digit())
                    && b.bytes().all(|c| c.is_ascii_digit())
            });
            if hash_like(w) && !fraction && !exponent {
                why.push(format!("commit-like token {w}"));
            }
        }
        if !why.is_empty() {
            out.push((n + 1, format!("{} ({})", line.trim(), why.join(", "))));
        }
    }
    out
}

#[test]
fn the_journal_detector_sees_a_run_log() {
    let log = "Regenerated on 2026-12-14 (10:24 UTC) with the binary of main at df4bee8,\n\
               at load average 0.8; this session's change.\n\
               Order 2 on the circle, 1.2e-6 m at n = 40 (tolerance 1e-10), [ 6.12660e0, 3.06330e1].";
    let found = journal_lines(log);
    assert_eq!(found.len(), 2, "{found:?}");
    assert!(found[0].1.contains("a date") && found[0].1.contains("df4bee8"));
    assert!(found[1].1.contains("load average") && found[1].1.contains("this session"));
}

#[test]
fn reference_pages_hold_no_run_log() {
    let mut bad = vec![];
    for page in REFERENCE_PAGES {
        let Ok(text) = std::fs::read_to_string(root().join(page)) else {
            bad.push(format!("{page}: missing"));
            continue;
        };
        for (n, line) in journal_lines(&text) {
            bad.push(format!("{page}:{n}: {line}"));
        }
    }
    assert!(
        bad.is_empty(),
        "{} journal lines in reference pages (history goes to CHANGELOG.md):\n{}",
        bad.len(),
        bad.join("\n")
    );
}

/// The directories and files of the repository a page may name.
const TOP: [&str; 14] = [
    "docs",
    "src",
    "rodcore",
    "rodgen",
    "tests",
    "benches",
    "examples",
    "fuzz",
    "assets",
    "build.rs",
    "Cargo.toml",
    "Cargo.lock",
    "README.md",
    "CHANGELOG.md",
];

/// Repository paths named in `text`: words whose first component is a
/// top-level entry of the repository, every word that ends in `.md`, and (in
/// markdown) link targets, resolved against `dir`.
fn named_paths(text: &str, dir: &Path, markdown: bool) -> Vec<String> {
    let mut out = vec![];
    let trim = |w: &str| {
        w.trim_matches(|c: char| {
            matches!(
                c,
                '`' | ','
                    | ';'
                    | ':'
                    | '('
                    | ')'
                    | '"'
                    | '\''
                    | '['
                    | ']'
                    | '<'
                    | '>'
                    | '.'
                    | '!'
                    | '?'
            )
        })
        .to_string()
    };
    let mut candidates: Vec<String> = vec![];
    // Inline code and fenced blocks alike: every whitespace-separated word.
    for w in text.split_whitespace() {
        let w = trim(w);
        let w = w.split('#').next().unwrap_or("").to_string();
        let w = w.split('=').next_back().unwrap_or("").to_string();
        candidates.push(w);
    }
    for c in candidates {
        if c.is_empty() || c.contains("://") || c.contains('*') || c.contains('{') {
            continue;
        }
        let first = c.split('/').next().unwrap_or("");
        let in_repository = TOP.contains(&first) && (c.contains('/') || first.contains('.'));
        let a_page = c.ends_with(".md") && !c.contains('/');
        if in_repository || a_page {
            out.push(c);
        }
    }
    // Markdown links relative to the page (not rustdoc's intra-doc links).
    let mut rest = if markdown { text } else { "" };
    while let Some(i) = rest.find("](") {
        let after = &rest[i + 2..];
        let Some(j) = after.find(')') else { break };
        let target = after[..j].split('#').next().unwrap_or("");
        if !target.is_empty() && !target.contains("://") && !target.contains("::") {
            let p = dir.join(target);
            let rel = p
                .strip_prefix(root())
                .map(|r| r.to_string_lossy().into_owned())
                .unwrap_or_else(|_| p.to_string_lossy().into_owned());
            out.push(rel);
        }
        rest = &after[j..];
    }
    out
}

/// Every markdown page of the repository's documentation, and every Rust
/// source and scene file, with its path relative to the root.
fn documented_files() -> Vec<String> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for e in entries.flatten() {
            let p = e.path();
            let name = e.file_name().to_string_lossy().into_owned();
            if name == "target" || name == "corpus" || name.starts_with('.') {
                continue;
            }
            if p.is_dir() {
                walk(&p, out);
            } else if ["md", "rs", "toml", "py", "sh"]
                .iter()
                .any(|ext| name.ends_with(&format!(".{ext}")))
            {
                out.push(p);
            }
        }
    }
    let mut files = vec![];
    for top in [
        "docs", "src", "rodcore", "rodgen", "tests", "benches", "examples", "fuzz",
    ] {
        walk(&root().join(top), &mut files);
    }
    for f in ["README.md", "CHANGELOG.md", "build.rs"] {
        files.push(root().join(f));
    }
    let mut out: Vec<String> = files
        .into_iter()
        .filter(|p| p.exists())
        .map(|p| {
            p.strip_prefix(root())
                .unwrap()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    out.sort();
    out
}

#[test]
fn named_paths_exist() {
    let mut missing = BTreeSet::new();
    for file in documented_files() {
        if file == "tests/docs.rs" {
            continue;
        }
        let text = read(&file);
        let dir = root().join(&file).parent().unwrap().to_path_buf();
        for p in named_paths(&text, &dir, file.ends_with(".md")) {
            let exists = root().join(&p).exists() || dir.join(&p).exists();
            if !exists {
                missing.insert(format!("{file}: {p}"));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "{} references to files that are not in the repository:\n{}",
        missing.len(),
        missing.into_iter().collect::<Vec<_>>().join("\n")
    );
}

#[test]
fn the_path_finder_sees_a_missing_file() {
    let text = "See `docs/nowhere.md` and [the model](NOTES.md), `src/scene/mod.rs`, \
                and N/m or m/s.";
    let found = named_paths(text, &root().join("docs"), true);
    assert!(found.contains(&"docs/nowhere.md".to_string()), "{found:?}");
    assert!(found.contains(&"docs/NOTES.md".to_string()), "{found:?}");
    assert!(found.contains(&"src/scene/mod.rs".to_string()), "{found:?}");
    assert!(!found.iter().any(|p| p.contains("N/m") || p.contains("m/s")));
}

// ---------------------------------------------------------------------------
// docs/scene.md against the scene reader.

/// A scene that uses every table the reader has, and is valid. Each probe adds
/// one unknown key to one table of it.
const FULL: &str = r#"
[rod]
length = 100.0
elements = 10
[section]
outer_diameter = 0.2
inner_diameter = 0.1
youngs_modulus = 2.0e11
poisson_ratio = 0.3
density = 7850.0
[fluids]
sea_density = 1025.0
[solver]
tolerance = 1e-10
[seabed]
z = -1000.0
[ends.p0]
preset = "clamped"
position = [0.0, 0.0, 0.0]
tangent = [0.0, 0.0, -1.0]
x = { position = 0.0 }
[ends.pl]
preset = "free"
[[effects]]
kind = "weight"
[[effects]]
kind = "hydro"
water_depth = 200.0
current_table = { depth = [0.0, 200.0], speed = [0.5, 0.1] }
[[effects]]
kind = "intrinsic_curvature"
curvature = [0.0, 0.0, 0.0]
[[effects]]
kind = "extensible"
[[effects]]
kind = "distributed_moment"
per_length = [0.0, 0.0, 0.0]
[[effects]]
kind = "point_force"
s = 50.0
force = [0.0, 0.0, 0.0]
[[effects]]
kind = "point_moment"
s = 50.0
moment = [0.0, 0.0, 0.0]
"#;

/// [`FULL`] with one `[[effects]]` table for each declared effect
/// (`rodcore::kernel::EffectSpec`), after FULL's seven, with valid values.
fn full() -> String {
    let mut text = FULL.to_string();
    for (_, spec) in rodcore::kernel::EffectSpec::all() {
        text.push_str(&format!("[[effects]]\nkind = \"{}\"\n", spec.kind));
        for key in spec.keys {
            let value = match key.rule {
                rodcore::kernel::KeyRule::UnitVector => "[0.0, 0.0, 1.0]".to_string(),
                _ if key.len == 1 => format!("{:?}", key.sample[1]),
                _ => format!("[{0:?}, {0:?}, {0:?}]", key.sample[1]),
            };
            text.push_str(&format!("{} = {value}\n", key.name));
        }
    }
    text
}

/// [`FULL`] with its seabed a bathymetry grid (which cannot stand beside
/// the plane's `z`).
fn grid() -> String {
    full().replacen(
        "[seabed]\nz = -1000.0\n",
        "[seabed]\nbathymetry = { x = [-10.0, 10.0], y = [-10.0, 10.0], z = [[-1000.0, -1000.0], [-1000.0, -1000.0]] }\n",
        1,
    )
}

/// The full scene with a `[wellbore]` in place of its seabed.
fn well() -> String {
    full().replacen(
        "[seabed]\nz = -1000.0\n",
        "[wellbore]\nstations = [[0.0, 0.0, 0.0], [100.0, 10.0, 0.0]]\nhole_diameter = 0.3\npipe_diameter = 0.1\ntop = [0.0, 0.0, 0.0]\n",
        1,
    )
}

/// The table ids of the declared effects, `effects.<kind>`, in FULL's order.
fn declared_ids() -> Vec<String> {
    rodcore::kernel::EffectSpec::all()
        .map(|(_, spec)| format!("effects.{}", spec.kind))
        .collect()
}

/// A valid scene built from segments.
const SEGMENTS: &str = r#"
[rod]
elements = 10
[[segments]]
length = 50.0
section = { bending_stiffness = 100.0, torsional_stiffness = 80.0 }
[[segments]]
length = 50.0
section = { bending_stiffness = 200.0, torsional_stiffness = 80.0 }
[ends.p0]
preset = "clamped"
[ends.pl]
preset = "free"
"#;

/// The documented tables of scene.md: the id after `<!-- keys: ` and the keys
/// in the first column (in backticks) of the table that follows.
fn documented_keys(text: &str) -> Vec<(String, BTreeSet<String>)> {
    let mut out = vec![];
    let lines: Vec<&str> = text.lines().collect();
    let mut i = 0;
    while i < lines.len() {
        if let Some(rest) = lines[i].trim().strip_prefix("<!-- keys: ") {
            let id = rest.trim_end_matches("-->").trim().to_string();
            let mut keys = BTreeSet::new();
            i += 1;
            while i < lines.len() && !lines[i].trim_start().starts_with('|') {
                i += 1;
            }
            let mut row = 0;
            while i < lines.len() && lines[i].trim_start().starts_with('|') {
                row += 1;
                let first = lines[i].trim().trim_start_matches('|');
                let cell = first.split('|').next().unwrap_or("");
                if row > 2 {
                    // `\|` is a pipe inside a cell.
                    let cells = first
                        .replace("\\|", "")
                        .trim_end_matches('|')
                        .split('|')
                        .count();
                    assert_eq!(
                        cells, 5,
                        "docs/scene.md, table `{id}`: a key row needs key, type, unit, default and rule: {}",
                        lines[i]
                    );
                    for part in cell.split('`').skip(1).step_by(2) {
                        keys.insert(part.to_string());
                    }
                }
                i += 1;
            }
            out.push((id, keys));
        } else {
            i += 1;
        }
    }
    out
}

/// The table of `scene` that `id` names, as a path of keys and array indices.
fn probe_path(id: &str) -> (&'static str, Vec<String>) {
    let effect = |k: usize| ("full", vec!["effects".to_string(), k.to_string()]);
    let full = |p: &[&str]| ("full", p.iter().map(|s| s.to_string()).collect());
    match id {
        "top" => full(&[]),
        "rod" => full(&["rod"]),
        "section" => full(&["section"]),
        "segments" => ("segments", vec!["segments".into(), "0".into()]),
        "fluids" => full(&["fluids"]),
        "solver" => full(&["solver"]),
        "seabed" => full(&["seabed"]),
        "seabed.bathymetry" => ("grid", vec!["seabed".into(), "bathymetry".into()]),
        "wellbore" => ("well", vec!["wellbore".into()]),
        "ends" => full(&["ends"]),
        "end" => full(&["ends", "pl"]),
        "direction" => full(&["ends", "p0", "x"]),
        "effects.weight" => effect(0),
        "effects.hydro" => effect(1),
        "effects.hydro.current_table" => (
            "full",
            vec!["effects".into(), "1".into(), "current_table".into()],
        ),
        "effects.intrinsic_curvature" => effect(2),
        "effects.extensible" => effect(3),
        "effects.distributed_moment" => effect(4),
        "effects.point_force" => effect(5),
        "effects.point_moment" => effect(6),
        other => match declared_ids().iter().position(|id| id == other) {
            Some(k) => effect(7 + k),
            None => panic!("docs/scene.md documents a table `{other}` the test does not know"),
        },
    }
}

/// The keys the reader allows in the table at `path` of `scene`: it is given an
/// unknown key there and its message lists them.
fn allowed_keys(scene: &str, path: &[String]) -> BTreeSet<String> {
    let mut value: toml::Value = toml::from_str(scene).unwrap();
    let mut t = &mut value;
    for k in path {
        t = match t {
            toml::Value::Table(m) => m.get_mut(k).unwrap(),
            toml::Value::Array(a) => &mut a[k.parse::<usize>().unwrap()],
            _ => panic!("{path:?}"),
        };
    }
    t.as_table_mut()
        .unwrap()
        .insert("zz_unknown".into(), toml::Value::Integer(1));
    let err = spanrod::scene::Scene::from_value(value).expect_err("an unknown key");
    let expected_key = if path.is_empty() {
        "zz_unknown".to_string()
    } else {
        format!("{}.zz_unknown", path.join("."))
    };
    assert_eq!(err.key, expected_key, "{err}");
    let list = err
        .message
        .strip_prefix("unknown key (expected one of ")
        .and_then(|m| m.strip_suffix(')'))
        .unwrap_or_else(|| panic!("not an unknown-key message: {err}"));
    list.split(", ").map(str::to_string).collect()
}

#[test]
fn the_probe_scenes_are_valid() {
    assert!(grid().contains("bathymetry"));
    for s in [full(), grid(), SEGMENTS.to_string()] {
        let scene = spanrod::scene::Scene::from_toml_str(&s).unwrap();
        scene.model().unwrap();
    }
}

#[test]
fn scene_md_documents_exactly_the_keys_the_reader_accepts() {
    let doc = documented_keys(&read("docs/scene.md"));
    let ids: BTreeSet<&str> = doc.iter().map(|(id, _)| id.as_str()).collect();
    let every = [
        "top",
        "rod",
        "section",
        "segments",
        "fluids",
        "solver",
        "seabed",
        "seabed.bathymetry",
        "wellbore",
        "ends",
        "end",
        "direction",
        "effects.weight",
        "effects.hydro",
        "effects.hydro.current_table",
        "effects.intrinsic_curvature",
        "effects.extensible",
        "effects.distributed_moment",
        "effects.point_force",
        "effects.point_moment",
    ];
    let declared = declared_ids();
    let missing: Vec<&str> = every
        .iter()
        .copied()
        .chain(declared.iter().map(String::as_str))
        .filter(|id| !ids.contains(id))
        .collect();
    assert!(
        missing.is_empty(),
        "docs/scene.md has no key table for {missing:?}"
    );
    let mut bad = vec![];
    for (id, documented) in &doc {
        let (base, path) = probe_path(id);
        let scene = match base {
            "full" => full(),
            "grid" => grid(),
            "well" => well(),
            _ => SEGMENTS.to_string(),
        };
        let allowed = allowed_keys(&scene, &path);
        // An effect's `kind` is the table's name, documented in its heading.
        let mut documented = documented.clone();
        if id.starts_with("effects.") && !id.ends_with("current_table") {
            documented.insert("kind".into());
        }
        let undocumented: Vec<_> = allowed.difference(&documented).collect();
        let unknown: Vec<_> = documented.difference(&allowed).collect();
        if !undocumented.is_empty() || !unknown.is_empty() {
            bad.push(format!(
                "{id}: accepted but not documented {undocumented:?}; documented but refused {unknown:?}"
            ));
        }
    }
    assert!(
        bad.is_empty(),
        "docs/scene.md against the reader:\n{}",
        bad.join("\n")
    );
}

#[test]
fn the_key_table_parser_reads_a_table() {
    let text = "<!-- keys: rod -->\n\n| key | type | unit | default | rule |\n|---|---|---|---|---|\n\
                | `length` | real | m | - | > 0 |\n| `elements`, `element_length` | int | - | - | - |\n";
    let doc = documented_keys(text);
    assert_eq!(doc.len(), 1);
    assert_eq!(doc[0].0, "rod");
    let keys: Vec<&str> = doc[0].1.iter().map(String::as_str).collect();
    assert_eq!(keys, ["element_length", "elements", "length"]);
}

/// The rows of every markdown table whose cell count differs from the header's
/// (a `|` inside a code span splits a cell unless it is written `\|`).
fn broken_table_rows(text: &str) -> Vec<(usize, String)> {
    let mut out = vec![];
    let mut header = None;
    let mut fence = false;
    for (n, line) in text.lines().enumerate() {
        let t = line.trim();
        if t.starts_with("```") {
            fence = !fence;
        }
        if fence || !t.starts_with('|') {
            header = None;
            continue;
        }
        let cells = t.replace("\\|", "").trim_matches('|').split('|').count();
        match header {
            None => header = Some(cells),
            Some(h) if h != cells => out.push((n + 1, t.to_string())),
            Some(_) => {}
        }
    }
    out
}

#[test]
fn tables_have_as_many_cells_as_their_header() {
    assert_eq!(
        broken_table_rows("| a | b |\n|---|---|\n| `x|y` | z |\n| `x\\|y` | z |\n").len(),
        1
    );
    let mut bad = vec![];
    for file in documented_files().iter().filter(|f| f.ends_with(".md")) {
        for (n, row) in broken_table_rows(&read(file)) {
            bad.push(format!("{file}:{n}: {row}"));
        }
    }
    assert!(
        bad.is_empty(),
        "table rows with a wrong cell count:\n{}",
        bad.join("\n")
    );
}

/// The contract page names every kernel and its parameters as the term tables
/// (generated from the model's declarations) have them: `[h, A, B, C]` beside
/// `base`, and so on.
#[test]
fn the_contract_page_lists_every_kernels_parameters() {
    use rodcore::kernel::{ElementTerm, EndRow};
    let page = read("docs/discretisation.md");
    let kernels = ElementTerm::ALL
        .iter()
        .map(|t| (t.name(), t.param_names()))
        .chain(EndRow::ALL.iter().map(|r| (r.name(), r.param_names())));
    let mut missing = Vec::new();
    for (name, params) in kernels {
        let list = format!("[{}]", params.join(", "));
        if !page.contains(&format!("`{name}`")) || !page.contains(&list) {
            missing.push(format!("{name}: {list}"));
        }
    }
    assert!(
        missing.is_empty(),
        "docs/discretisation.md does not list these kernels with these parameters:\n{}",
        missing.join("\n")
    );
}
