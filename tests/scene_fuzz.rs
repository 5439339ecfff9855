//! Property tests over scene parsing and validation (the in-CI version of the
//! `fuzz/` target): mutated example scenes and arbitrary bytes either parse
//! into a model or give an error with a key and a message. Never a panic, and
//! the same input always gives the same answer.

use proptest::prelude::*;
use spanrod::scene::Scene;

const EXAMPLES: [&str; 5] = [
    include_str!("../examples/circle.toml"),
    include_str!("../examples/helix.toml"),
    include_str!("../examples/cantilever.toml"),
    include_str!("../examples/catenary.toml"),
    include_str!("../examples/landing_string.toml"),
];

/// Parses, validates and builds the model; the outcome as text.
fn outcome(text: &str) -> String {
    match Scene::from_toml_str(text).and_then(|s| s.model().map(|m| (s, m))) {
        Ok((_, m)) => format!("ok {} elements", m.rod().elements()),
        Err(e) => {
            let msg = e.to_string();
            assert!(!msg.is_empty(), "an error without a message");
            format!("error {msg}")
        }
    }
}

/// Replacement values for a number: the awkward ones users type.
fn awkward() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("0".to_string()),
        Just("-0.0".to_string()),
        Just("-1".to_string()),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("1e308".to_string()),
        Just("1e-320".to_string()),
        Just("\"text\"".to_string()),
        Just("[]".to_string()),
        Just("[1.0]".to_string()),
        Just("{}".to_string()),
        Just("true".to_string()),
        (-1e6f64..1e6).prop_map(|v| format!("{v:e}")),
        (0i64..100000).prop_map(|v| v.to_string()),
    ]
}

/// Replaces the `k`-th number-looking token of `text` by `by`.
fn replace_number(text: &str, k: usize, by: &str) -> String {
    let bytes: Vec<char> = text.chars().collect();
    let mut spans = vec![];
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        let starts = c.is_ascii_digit()
            || (c == '-' && i + 1 < bytes.len() && bytes[i + 1].is_ascii_digit());
        if starts && (i == 0 || !(bytes[i - 1].is_alphanumeric() || bytes[i - 1] == '_')) {
            let j0 = i;
            i += 1;
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || ".+-".contains(bytes[i]))
            {
                i += 1;
            }
            spans.push((j0, i));
        } else {
            i += 1;
        }
    }
    if spans.is_empty() {
        return text.to_string();
    }
    let (a, b) = spans[k % spans.len()];
    let mut out: String = bytes[..a].iter().collect();
    out.push_str(by);
    out.extend(&bytes[b..]);
    out
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn mutated_numbers_never_panic(which in 0usize..5, k in 0usize..200, by in awkward()) {
        let text = replace_number(EXAMPLES[which], k, &by);
        let first = outcome(&text);
        prop_assert_eq!(first, outcome(&text));
    }

    #[test]
    fn dropped_and_duplicated_lines_never_panic(which in 0usize..5, k in 0usize..200, dup in any::<bool>()) {
        let lines: Vec<&str> = EXAMPLES[which].lines().collect();
        let k = k % lines.len();
        let mut out: Vec<&str> = vec![];
        for (i, l) in lines.iter().enumerate() {
            if i == k && !dup {
                continue;
            }
            out.push(l);
            if i == k && dup {
                out.push(l);
            }
        }
        let _ = outcome(&out.join("\n"));
    }

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let text = String::from_utf8_lossy(&bytes);
        let _ = outcome(&text);
    }

    #[test]
    fn truncated_scenes_never_panic(which in 0usize..5, cut in 0usize..4000) {
        let text = EXAMPLES[which];
        let cut = cut.min(text.len());
        let cut = (0..=cut).rev().find(|&c| text.is_char_boundary(c)).unwrap_or(0);
        let _ = outcome(&text[..cut]);
    }
}

#[test]
fn a_huge_length_is_an_error_not_an_abort() {
    // Found by `mutated_numbers_never_panic`: the landing string's length set to
    // 1e308 asked for ~1e305 elements and aborted on allocation. The string is
    // built of segments: its length is their sum, so the pipe segment is set.
    let text = EXAMPLES[4].replace("length = 1455.0", "length = 1e308");
    assert_ne!(
        text, EXAMPLES[4],
        "the pipe segment's length is no longer in the example"
    );
    let e = Scene::from_toml_str(&text)
        .and_then(|s| s.model())
        .expect_err("too many elements");
    assert!(
        e.to_string()
            .contains("elements over the rod's 1e308 m: at most 1000000"),
        "{e}"
    );
}
