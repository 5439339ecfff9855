//! Plot files: `spanrod solve --plots DIR` writes every plot as SVG and PNG,
//! `spanrod sweep --plot FILE` writes the format of the extension, and a bad
//! extension fails before anything is solved or written. PNG files are checked
//! by their signature and their IHDR chunk, read by hand.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn example(name: &str) -> String {
    format!(
        "{}/examples/{name}.toml",
        concat!(env!("CARGO_MANIFEST_DIR"), "/..")
    )
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("spanrod-plots-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn spanrod(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_spanrod"))
        .args(args)
        .output()
        .unwrap()
}

const SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n'];

/// The pixel size of a PNG file, after checking its signature, that IHDR comes
/// first (8-bit RGB), that at least one IDAT follows and that IEND ends it.
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(bytes.len() > 33, "{}: too short", path.display());
    assert_eq!(bytes[..8], SIGNATURE, "{}: not a PNG", path.display());
    let be =
        |at: usize| u32::from_be_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]);
    let mut chunks = vec![];
    let mut at = 8;
    while at + 12 <= bytes.len() {
        let len = be(at) as usize;
        chunks.push((bytes[at + 4..at + 8].to_vec(), at + 8, len));
        at += 12 + len;
    }
    assert_eq!(
        at,
        bytes.len(),
        "{}: chunks do not end the file",
        path.display()
    );
    let (kind, data, len) = &chunks[0];
    assert_eq!(kind, b"IHDR");
    assert_eq!(*len, 13);
    assert_eq!(bytes[data + 8], 8, "bit depth");
    assert_eq!(bytes[data + 9], 2, "colour type RGB");
    assert!(chunks.iter().any(|c| c.0 == b"IDAT"), "no IDAT");
    assert_eq!(chunks.last().unwrap().0, b"IEND");
    (be(*data), be(data + 4))
}

#[test]
fn solve_writes_every_plot_as_svg_and_png() {
    let d = scratch("solve");
    let plots = d.join("plots");
    let out = spanrod(&[
        "solve",
        &example("landing_string"),
        "--plots",
        plots.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for (stem, size) in [
        ("shape", (1200, 480)),
        ("lateral", (800, 480)),
        ("forces", (1000, 480)),
        ("moments", (1000, 480)),
        ("stress", (800, 480)),
    ] {
        let svg = std::fs::read_to_string(plots.join(format!("{stem}.svg"))).unwrap();
        assert!(svg.contains("<svg"), "{stem}.svg");
        assert!(
            svg.contains(&format!("width=\"{}\"", size.0)),
            "{stem}.svg width"
        );
        assert_eq!(
            png_size(&plots.join(format!("{stem}.png"))),
            size,
            "{stem}.png"
        );
    }
    // Nothing else: no temporary file left behind.
    let mut names: Vec<String> = std::fs::read_dir(&plots)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names.len(), 10, "{names:?}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn sweep_plot_format_follows_the_extension() {
    let d = scratch("sweep");
    let scene = example("landing_string");
    for (vary, file, size) in [
        (&["effects.1.direction=0:90:90"][..], "line.png", (800, 500)),
        (&["effects.1.direction=0:90:90"][..], "line.svg", (800, 500)),
        (
            &["ends.p0.position.0=0:5:5", "ends.p0.position.1=0:5:5"][..],
            "heat.PNG",
            (860, 720),
        ),
    ] {
        let path = d.join(file);
        let mut args = vec!["sweep", scene.as_str()];
        for v in vary {
            args.extend(["--vary", v]);
        }
        args.extend(["--plot", path.to_str().unwrap()]);
        let out = spanrod(&args);
        assert!(
            out.status.success(),
            "{file}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        if file.ends_with(".svg") {
            let svg = std::fs::read_to_string(&path).unwrap();
            assert!(svg.starts_with("<svg") && svg.contains("max "), "{file}");
            assert!(!svg.starts_with("\u{89}PNG"));
        } else {
            assert_eq!(png_size(&path), size, "{file}");
        }
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_bad_plot_extension_fails_before_solving_and_writes_nothing() {
    let d = scratch("bad");
    let csv = d.join("grid.csv");
    for file in ["grid.jpg", "grid", "grid.svg.txt"] {
        let plot = d.join(file);
        let out = spanrod(&[
            "sweep",
            &example("landing_string"),
            "--vary",
            "effects.1.direction=0:90:90",
            "--csv",
            csv.to_str().unwrap(),
            "--plot",
            plot.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(1), "{file}");
        assert_eq!(
            String::from_utf8_lossy(&out.stderr),
            format!(
                "spanrod sweep: --plot {}: the extension must be .png or .svg (the plot format follows it)\n",
                plot.display()
            )
        );
        // Nothing solved, nothing written.
        assert!(
            out.stdout.is_empty(),
            "{}",
            String::from_utf8_lossy(&out.stdout)
        );
        assert!(!plot.exists() && !csv.exists(), "{file}");
    }
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 0);
    // Checked before the scene is even read.
    let out = spanrod(&[
        "sweep",
        "/nonexistent/scene.toml",
        "--vary",
        "effects.1.direction=0:90:90",
        "--plot",
        "x.gif",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&out.stderr)
            .starts_with("spanrod sweep: --plot x.gif: the extension"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_picture_that_cannot_be_written_is_an_error_not_a_panic() {
    let d = scratch("unwritable");
    let missing = d.join("no such dir");
    for file in ["p.png", "p.svg"] {
        let plot = missing.join(file);
        let out = spanrod(&[
            "sweep",
            &example("landing_string"),
            "--vary",
            "effects.1.direction=0:90:90",
            "--plot",
            plot.to_str().unwrap(),
        ]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{file}: {stderr}");
        assert!(
            stderr.starts_with(&format!("spanrod sweep: --plot {}: ", plot.display())),
            "{stderr}"
        );
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
    assert!(!missing.exists());
    // A plot directory that is a file fails before the solve, with nothing written.
    let file = d.join("plots");
    std::fs::write(&file, "not a directory").unwrap();
    let json = d.join("ls.json");
    let out = spanrod(&[
        "solve",
        &example("landing_string"),
        "--json",
        json.to_str().unwrap(),
        "--plots",
        file.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(
        String::from_utf8_lossy(&out.stderr),
        format!(
            "spanrod solve: --plots {}: exists and is not a directory\n",
            file.display()
        )
    );
    assert!(out.stdout.is_empty() && !json.exists());
    let _ = std::fs::remove_dir_all(&d);
}
