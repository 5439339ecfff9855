//! The term tables: `rodcore`'s `ElementTerm` and `EndRow` enums, each
//! kernel's name, parameters (names and units) and schemes, written from the
//! same declarations as the kernels.
//!
//! The file is written as text in the layout `rustfmt` gives it (it is a
//! module of `rodcore`, so `cargo fmt --check` reads it): arrays go on one
//! line where they fit, else one item per line.

use crate::kernel::{Family, Kernel, Param, Ramp, Rule};
use std::fmt::Write;
use std::io::Write as _;
use std::process::{Command, Stdio};

/// `rustfmt`'s line width and the width up to which it keeps an array of
/// long items on one line.
const MAX_WIDTH: usize = 100;
const ARRAY_WIDTH: usize = 60;

/// `hydro_current` -> `HydroCurrent`, `q_dot_dq` -> `QDotDq`.
pub fn camel(name: &str) -> String {
    name.split('_')
        .map(|w| {
            let mut c = w.chars();
            match c.next() {
                Some(f) => f.to_uppercase().chain(c).collect::<String>(),
                None => String::new(),
            }
        })
        .collect()
}

/// `text` as `///` lines at `indent`, words wrapped at 90 columns.
fn doc(out: &mut String, indent: usize, text: &str) {
    let pad = " ".repeat(indent);
    let mut line = String::new();
    for word in text.split_whitespace() {
        let width = indent + 4 + line.chars().count() + 1 + word.chars().count();
        if !line.is_empty() && width > 90 {
            writeln!(out, "{pad}/// {line}").unwrap();
            line.clear();
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    writeln!(out, "{pad}/// {line}").unwrap();
}

/// `{lead}[items]{tail}` at `indent`, as rustfmt lays out an array of items
/// longer than its short-item threshold: on one line if it fits, else one
/// item per line.
fn array(out: &mut String, indent: usize, lead: &str, items: &[String], tail: &str) {
    let pad = " ".repeat(indent);
    let one = format!("[{}]", items.join(", "));
    assert!(
        items.iter().all(|i| i.len() > 10),
        "short array items are packed by rustfmt; this writer does not"
    );
    if items.is_empty()
        || (one.len() <= ARRAY_WIDTH && indent + lead.len() + one.len() + tail.len() <= MAX_WIDTH)
    {
        writeln!(out, "{pad}{lead}{one}{tail}").unwrap();
    } else {
        writeln!(out, "{pad}{lead}[").unwrap();
        for i in items {
            writeln!(out, "{pad}    {i},").unwrap();
        }
        writeln!(out, "{pad}]{tail}").unwrap();
    }
}

/// One distinct parameter list of a family, emitted as one constant.
struct ParamList<'a> {
    /// The constant's stem: its first kernel's name, upper case.
    stem: String,
    /// The kernels that read it.
    users: Vec<&'a str>,
    params: &'a [Param],
}

/// One family's parameter lists, each distinct list once: the stem of its
/// list for every kernel, and the lists in order.
fn param_lists<'a>(kernels: &[&'a Kernel]) -> (Vec<String>, Vec<ParamList<'a>>) {
    let mut lists: Vec<ParamList> = Vec::new();
    let stems = kernels
        .iter()
        .map(|k| {
            if let Some(l) = lists.iter_mut().find(|l| l.params == k.params.as_slice()) {
                l.users.push(k.name);
                return l.stem.clone();
            }
            let stem = k.name.to_uppercase();
            lists.push(ParamList {
                stem: stem.clone(),
                users: vec![k.name],
                params: &k.params,
            });
            stem
        })
        .collect();
    (stems, lists)
}

/// A `pub const fn NAME(self) -> RET` matching every variant to its value.
fn match_fn(
    out: &mut String,
    docs: &str,
    sig: &str,
    ty: &str,
    kernels: &[&Kernel],
    value: impl Fn(usize, &Kernel) -> Vec<String>,
) {
    doc(out, 4, docs);
    writeln!(out, "    pub const fn {sig} {{").unwrap();
    writeln!(out, "        match self {{").unwrap();
    for (i, k) in kernels.iter().enumerate() {
        let lead = format!("{ty}::{} => ", camel(k.name));
        let v = value(i, k);
        match v.as_slice() {
            [one] => writeln!(out, "            {lead}{one},").unwrap(),
            _ => array(out, 12, &format!("{lead}&"), &v, ","),
        }
    }
    writeln!(out, "        }}").unwrap();
    writeln!(out, "    }}").unwrap();
}

/// The enum of one family, its `impl` and its parameter constants.
fn family(out: &mut String, ty: &str, enum_doc: &str, kernels: &[&Kernel]) -> String {
    let (stems, lists) = param_lists(kernels);
    doc(out, 0, enum_doc);
    writeln!(
        out,
        "#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]"
    )
    .unwrap();
    writeln!(out, "pub enum {ty} {{").unwrap();
    for k in kernels {
        doc(out, 4, k.doc);
        writeln!(out, "    {},", camel(k.name)).unwrap();
    }
    writeln!(out, "}}\n").unwrap();
    writeln!(out, "impl {ty} {{").unwrap();
    doc(
        out,
        4,
        "Every variant, in the order of the kernel tables (`self as usize` is the index).",
    );
    let all: Vec<String> = kernels
        .iter()
        .map(|k| format!("{ty}::{}", camel(k.name)))
        .collect();
    array(
        out,
        4,
        &format!("pub const ALL: [{ty}; {}] = ", kernels.len()),
        &all,
        ";",
    );
    writeln!(out).unwrap();
    match_fn(
        out,
        "The kernel's name, as in `docs/discretisation.md` and the generated code.",
        "name(self) -> &'static str",
        ty,
        kernels,
        |_, k| vec![format!("{:?}", k.name)],
    );
    writeln!(out).unwrap();
    match_fn(
        out,
        "The parameters the kernel reads, in order, with their SI units.",
        "params(self) -> &'static [Param]",
        ty,
        kernels,
        |i, _| vec![format!("&{}_PARAMS", stems[i])],
    );
    writeln!(out).unwrap();
    match_fn(
        out,
        "The names of [`params`](Self::params).",
        "param_names(self) -> &'static [&'static str]",
        ty,
        kernels,
        |i, _| vec![format!("&{}_NAMES", stems[i])],
    );
    writeln!(out).unwrap();
    doc(out, 4, "Number of parameters the kernel reads.");
    writeln!(out, "    pub const fn param_count(self) -> usize {{").unwrap();
    writeln!(out, "        self.params().len()").unwrap();
    writeln!(out, "    }}").unwrap();
    if kernels.iter().all(|k| k.family == Family::Element) {
        writeln!(out).unwrap();
        match_fn(
            out,
            "The discretisation schemes whose elements run this term.",
            "schemes(self) -> &'static [Scheme]",
            ty,
            kernels,
            |_, k| {
                let s: Vec<String> = k
                    .schemes
                    .iter()
                    .map(|s| format!("Scheme::{}", camel(s)))
                    .collect();
                if s.len() == 1 {
                    vec![format!("&[{}]", s[0])]
                } else {
                    s
                }
            },
        );
        writeln!(out).unwrap();
        match_fn(
            out,
            "Whether the term's force and moment rows are loads applied to the rod (the global balance sums them), not internal or constitutive terms.",
            "applies_loads(self) -> bool",
            ty,
            kernels,
            |_, k| vec![k.applies_loads.to_string()],
        );
        writeln!(out).unwrap();
        match_fn(
            out,
            "The effect a scene names to get this term, for a term declared as one (`docs/extending.md`); rodcore builds, checks and scales it from this declaration.",
            "effect(self) -> Option<&'static EffectSpec>",
            ty,
            kernels,
            |_, k| match &k.effect {
                Some(_) => vec![format!("Some(&{}_EFFECT)", k.name.to_uppercase())],
                None => vec!["None".to_string()],
            },
        );
    }
    writeln!(out, "}}").unwrap();
    let mut consts = String::new();
    for ParamList {
        stem,
        users,
        params,
    } in &lists
    {
        let users: Vec<String> = users.iter().map(|u| format!("`{u}`")).collect();
        let users = match users.as_slice() {
            [one] => one.clone(),
            [init @ .., last] => format!("{} and {last}", init.join(", ")),
            [] => unreachable!(),
        };
        writeln!(consts).unwrap();
        doc(&mut consts, 0, &format!("The parameters of {users}."));
        let items: Vec<String> = params
            .iter()
            .map(|p| format!("Param::new({:?}, {:?})", p.name, p.unit))
            .collect();
        array(
            &mut consts,
            0,
            &format!("const {stem}_PARAMS: [Param; {}] = ", params.len()),
            &items,
            ";",
        );
        writeln!(
            consts,
            "const {stem}_NAMES: [&str; {}] = param_names(&{stem}_PARAMS);",
            params.len()
        )
        .unwrap();
    }
    for k in kernels {
        let Some(e) = &k.effect else { continue };
        let stem = k.name.to_uppercase();
        writeln!(consts).unwrap();
        doc(
            &mut consts,
            0,
            &format!("The keys of the `{}` effect.", e.kind),
        );
        writeln!(
            consts,
            "const {stem}_KEYS: [EffectKey; {}] = [",
            e.keys.len()
        )
        .unwrap();
        for key in &e.keys {
            let rule = match key.rule {
                Rule::Finite => "Finite",
                Rule::Positive => "Positive",
                Rule::NonNegative => "NonNegative",
                Rule::UnitVector => "UnitVector",
            };
            let ramp = match key.ramp {
                Ramp::Fixed => "Fixed",
                Ramp::Load => "Load",
            };
            writeln!(
                consts,
                "EffectKey {{ name: {:?}, unit: {:?}, label: {:?}, len: {}, rule: KeyRule::{rule}, ramp: Ramp::{ramp}, sample: [{:?}, {:?}] }},",
                key.name,
                key.unit,
                format!("{} ({})", key.name, key.unit),
                key.params.len(),
                key.sample.0,
                key.sample.1,
            )
            .unwrap();
        }
        writeln!(consts, "];").unwrap();
        let fills: Vec<String> = k
            .params
            .iter()
            .map(|p| {
                if e.length == Some(p.name) {
                    return "Fill::Length".to_string();
                }
                let (key, component) = e
                    .keys
                    .iter()
                    .enumerate()
                    .find_map(|(i, key)| {
                        key.params.iter().position(|q| *q == p.name).map(|c| (i, c))
                    })
                    .expect("as_effect checked that every parameter is filled");
                format!("Fill::Key {{ key: {key}, component: {component} }}")
            })
            .collect();
        doc(
            &mut consts,
            0,
            &format!("The `{}` effect, as declared with its kernel.", e.kind),
        );
        writeln!(
            consts,
            "const {stem}_EFFECT: EffectSpec = EffectSpec {{ kind: {:?}, keys: &{stem}_KEYS, fills: &[{}], keeps_roll_gauge: {}, restrains_spin: {} }};",
            e.kind,
            fills.join(", "),
            e.keeps_roll_gauge,
            e.restrains_spin
        )
        .unwrap();
    }
    consts
}

/// `text` in rustfmt's layout (edition 2024, the workspace's settings). The
/// term tables are a module of rodcore, so `cargo fmt --check` reads them.
fn rustfmt(text: &str) -> String {
    let mut child = Command::new("rustfmt")
        .args(["--edition", "2024", "--emit", "stdout"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("rustfmt (the toolchain's rustfmt component) formats the term tables");
    child
        .stdin
        .take()
        .expect("piped")
        .write_all(text.as_bytes())
        .expect("rustfmt reads the tables");
    let out = child.wait_with_output().expect("rustfmt runs");
    assert!(
        out.status.success(),
        "rustfmt refused the generated term tables"
    );
    String::from_utf8(out.stdout).expect("rustfmt writes UTF-8")
}

/// `macro_rules! NAME` calling its argument macro with the indices `0 .. n`.
fn indices(out: &mut String, name: &str, ty: &str, n: usize) {
    let list: Vec<String> = (0..n).map(|i| i.to_string()).collect();
    doc(
        out,
        0,
        &format!(
            "Calls the macro `$m` with the index of every [`{ty}`] in [`{ty}::ALL`] (`0 1 2 ...`): tables stamped per term follow the declarations without a hand-kept list."
        ),
    );
    // The kernel sets that stamp tables per term may sit behind features.
    writeln!(out, "#[allow(unused_macros)]").unwrap();
    writeln!(out, "macro_rules! {name} {{").unwrap();
    writeln!(out, "($m:ident) => {{ $m! {{ {} }} }};", list.join(" ")).unwrap();
    writeln!(out, "}}").unwrap();
    writeln!(out, "#[allow(unused_imports)]").unwrap();
    writeln!(out, "pub(crate) use {name};").unwrap();
}

/// The whole term-table file.
pub fn file(kernels: &[Kernel], regenerate: &str) -> String {
    let elements: Vec<&Kernel> = kernels
        .iter()
        .filter(|k| k.family == Family::Element)
        .collect();
    let ends: Vec<&Kernel> = kernels.iter().filter(|k| k.family == Family::End).collect();
    let mut out = String::new();
    writeln!(
        out,
        "// @generated by rodgen from rodgen/src/model. Do not edit."
    )
    .unwrap();
    writeln!(out, "// Regenerate with `{regenerate}`.").unwrap();
    writeln!(out).unwrap();
    for line in [
        "//! The element terms and end rows, as declared once in `rodgen/src/model`:",
        "//! each kernel's name, parameters (names and SI units) and, for element",
        "//! terms, the schemes that run it, in the order of the kernel tables.",
        "",
    ] {
        writeln!(out, "{line}").unwrap();
    }
    writeln!(
        out,
        "use super::{{EffectKey, EffectSpec, Fill, KeyRule, Param, Ramp, param_names}};"
    )
    .unwrap();
    writeln!(out, "use crate::scheme::Scheme;").unwrap();
    writeln!(out).unwrap();
    let mut consts = family(
        &mut out,
        "ElementTerm",
        "Element terms: the bare rod, each distributed effect, the Hermite elements and the joint (the element kernels).",
        &elements,
    );
    writeln!(out).unwrap();
    let max = elements.iter().map(|k| k.params.len()).max().unwrap_or(0);
    doc(
        &mut out,
        0,
        "The most parameters an element term reads ([`ElementTerm::param_count`]): the assembly fills them into a buffer of this size on its stack.",
    );
    writeln!(out, "pub const MAX_ELEMENT_PARAMS: usize = {max};").unwrap();
    writeln!(out).unwrap();
    consts.push_str(&family(
        &mut out,
        "EndRow",
        "End-row kinds of `docs/theory.md` section 5, and the additive contributions to them (the end-row kernels).",
        &ends,
    ));
    out.push_str(&consts);
    writeln!(out).unwrap();
    indices(
        &mut out,
        "element_term_indices",
        "ElementTerm",
        elements.len(),
    );
    writeln!(out).unwrap();
    indices(&mut out, "end_row_indices", "EndRow", ends.len());
    rustfmt(&out)
}

#[cfg(test)]
mod tests {
    use super::camel;

    #[test]
    fn variant_names_are_the_kernel_names_in_camel_case() {
        assert_eq!(camel("base"), "Base");
        assert_eq!(camel("hydro_current"), "HydroCurrent");
        assert_eq!(camel("q_dot_dq"), "QDotDq");
        assert_eq!(camel("moment_body_w0"), "MomentBodyW0");
        assert_eq!(camel("hermite4"), "Hermite4");
    }

    /// Every unit is a product of SI symbols with integer powers, optionally
    /// over another (`"N m^2"`, `"kg/m^3"`, `"N m/rad"`), or `"1"`.
    #[test]
    fn every_parameter_has_an_si_unit() {
        const SYMBOLS: [&str; 5] = ["m", "N", "kg", "s", "rad"];
        let factor = |f: &str| {
            let (sym, pow) = f.split_once('^').unwrap_or((f, "1"));
            SYMBOLS.contains(&sym) && pow.parse::<u8>().is_ok_and(|p| p >= 1)
        };
        let product = |p: &str| p == "1" || p.split(' ').all(factor);
        for k in crate::model::all_kernels() {
            for p in &k.params {
                let (num, den) = p.unit.split_once('/').unwrap_or((p.unit, "1"));
                assert!(
                    product(num) && (den == "1" || den.split(' ').all(factor)),
                    "{}: parameter {} has unit {:?}",
                    k.name,
                    p.name,
                    p.unit
                );
            }
        }
    }
}
