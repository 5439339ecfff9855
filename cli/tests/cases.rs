//! `spanrod sweep SCENE --cases FILE`: a case table (one column per scene key,
//! one row per case) solved in warm-start chains of `--chain` cases, and
//! `--shard K/N`, whose CSVs concatenated in order are the unsharded run's
//! bytes.

mod support;
use std::path::{Path, PathBuf};
use support::spanrod;

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("spanrod-cases-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn cantilever() -> String {
    format!(
        "{}/examples/cantilever.toml",
        concat!(env!("CARGO_MANIFEST_DIR"), "/..")
    )
}

/// 23 cases of tip force and weight, not on a grid (so that the chains cross
/// ragged steps), written as `cases.csv` in `d`.
fn table(d: &Path) -> PathBuf {
    let mut s = String::from("ends.pl.z.force,effects.0.per_length.2\n");
    for i in 0..23 {
        let f = -0.5 - 0.25 * i as f64;
        let w = -0.5 + 0.01 * ((i * 7) % 5) as f64;
        s.push_str(&format!("{f},{w}\n"));
    }
    let p = d.join("cases.csv");
    std::fs::write(&p, s).unwrap();
    p
}

fn sweep_csv(cases: &Path, out: &Path, extra: &[&str]) {
    let scene = cantilever();
    let mut args: Vec<&dyn AsRef<std::ffi::OsStr>> =
        vec![&"sweep", &scene, &"--cases", &cases, &"--csv", &out];
    let extra: Vec<String> = extra.iter().map(|s| s.to_string()).collect();
    for e in &extra {
        args.push(e);
    }
    let o = spanrod(&args);
    assert!(
        o.status.success(),
        "{extra:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn shards_concatenate_to_the_unsharded_bytes() {
    let d = dir("shards");
    let cases = table(&d);
    let whole = d.join("whole.csv");
    sweep_csv(&cases, &whole, &["--chain", "4", "--threads", "2"]);
    let whole_bytes = std::fs::read(&whole).unwrap();
    let text = String::from_utf8(whole_bytes.clone()).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 24, "a header and 23 cases");
    assert!(lines[0].starts_with("ends.pl.z.force,effects.0.per_length.2,converged,"));
    assert!(lines[1..].iter().all(|l| l.contains(",true,")), "{text}");
    // 23 cases in chains of 4 are 6 chains; 3, 4 and 7 shards split them
    // unevenly (7 leaves one shard empty).
    for n in [3usize, 4, 7] {
        let mut joined = vec![];
        for k in 1..=n {
            let part = d.join(format!("shard{k}of{n}.csv"));
            let shard = format!("{k}/{n}");
            sweep_csv(
                &cases,
                &part,
                &["--chain", "4", "--shard", &shard, "--threads", "1"],
            );
            joined.extend(std::fs::read(&part).unwrap());
        }
        assert!(
            joined == whole_bytes,
            "{n} shards concatenated differ from the whole run"
        );
    }
}

#[test]
fn the_chain_length_is_what_the_numbers_depend_on() {
    let d = dir("chain");
    let cases = table(&d);
    let (a, b) = (d.join("a.csv"), d.join("b.csv"));
    sweep_csv(&cases, &a, &["--chain", "23", "--threads", "1"]);
    sweep_csv(&cases, &b, &["--chain", "1", "--threads", "2"]);
    let (a, b) = (
        std::fs::read_to_string(&a).unwrap(),
        std::fs::read_to_string(&b).unwrap(),
    );
    let warm = |t: &str| {
        let mut lines = t.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let column = header.iter().position(|h| *h == "warm").unwrap();
        lines
            .filter(|l| l.split(',').nth(column) == Some("true"))
            .count()
    };
    // One chain: every case after the first is warm-started; chains of one:
    // none is.
    assert_eq!(warm(&a), 22, "{a}");
    assert_eq!(warm(&b), 0, "{b}");
}

#[test]
fn a_bad_case_table_is_named_and_nothing_is_written() {
    let d = dir("bad");
    let out = d.join("out.csv");
    for (text, expected) in [
        (
            "ends.pl.z.force\n-1\nabc\n",
            "line 3, ends.pl.z.force: \"abc\" is not a finite number",
        ),
        (
            "ends.pl.z.force,rod.length\n-1\n",
            "line 2: 1 values for the header's 2 keys",
        ),
        ("ends.pl.z.force\n", "no cases"),
        (
            "ends.pl.zz.force\n-1\n",
            "ends.pl.zz: no such key in the scene (at case 1: ends.pl.zz.force = -1)",
        ),
        ("rod.length\n10\n-3\n", "rod.length"),
        (
            "rod.length,rod.length\n10,11\n",
            "the key rod.length is given twice",
        ),
    ] {
        let cases = d.join("cases.csv");
        std::fs::write(&cases, text).unwrap();
        let o = spanrod(&[&"sweep", &cantilever(), &"--cases", &cases, &"--csv", &out]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{text:?}: {err}");
        assert!(err.contains(expected), "{text:?}: {err}");
        assert!(!out.exists(), "{text:?}: a file was written");
    }
}

#[test]
fn shard_and_plot_options_are_checked() {
    let d = dir("opts");
    let cases = table(&d);
    let out = d.join("out.csv");
    for (extra, expected) in [
        (vec!["--shard", "0/3"], "--shard 0/3: expected K/N"),
        (vec!["--shard", "4/3"], "--shard 4/3: expected K/N"),
        (vec!["--shard", "x"], "--shard x: expected K/N"),
        (vec!["--plot", "p.svg"], "--plot needs a grid (--vary)"),
    ] {
        let scene = cantilever();
        let mut args: Vec<&dyn AsRef<std::ffi::OsStr>> =
            vec![&"sweep", &scene, &"--cases", &cases, &"--csv", &out];
        for e in &extra {
            args.push(e);
        }
        let o = spanrod(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{extra:?}: {err}");
        assert!(err.contains(expected), "{extra:?}: {err}");
        assert!(!out.exists());
    }
    // The case table is an input, never overwritten by the CSV.
    let o = spanrod(&[
        &"sweep",
        &cantilever(),
        &"--cases",
        &cases,
        &"--csv",
        &cases,
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("the same file as --cases"));
}
