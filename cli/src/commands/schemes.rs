//! `spanrod schemes`: the discretisation schemes a scene can name, one per line,
//! the name first and the default (midpoint) on the first line.

use rodcore::scheme::Scheme;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {}

/// One line per scheme: name, design order, the effects it implements, and what it is.
pub fn lines() -> Vec<String> {
    Scheme::ALL
        .iter()
        .map(|s| {
            let default = if *s == Scheme::default() {
                " (default)"
            } else {
                ""
            };
            format!(
                "{:<9} order {}  effects: {:<40}  {}{default}",
                s.name(),
                s.order(),
                s.effects().join(","),
                s.description()
            )
        })
        .collect()
}

pub fn run(_args: &Args) -> ExitCode {
    for l in lines() {
        outln!("{l}");
    }
    ExitCode::SUCCESS
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_line_per_scheme_name_first_default_first() {
        let l = lines();
        assert_eq!(l.len(), Scheme::ALL.len());
        assert!(l[0].starts_with("midpoint ") && l[0].ends_with("(default)"));
        for (line, s) in l.iter().zip(Scheme::ALL) {
            assert_eq!(line.split_whitespace().next(), Some(s.name()));
        }
    }
}
